fn main() { print!("{}", dryfilm_io::SceneFile::paper_bilayer().to_toml_string().unwrap()); }
