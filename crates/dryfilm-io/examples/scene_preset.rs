//! Prints a preset scene file (`monolayer` or `bilayer`) to stdout, e.g.
//! `cargo run -p dryfilm-io --example scene_preset -- bilayer > paper-bilayer.toml`.
fn main() -> dryfilm_core::Result<()> {
    let scene = match std::env::args().nth(1).as_deref() {
        Some("bilayer") => dryfilm_io::SceneFile::paper_bilayer(),
        _ => dryfilm_io::SceneFile::paper_monolayer(),
    };
    print!("{}", scene.to_toml_string()?);
    Ok(())
}
