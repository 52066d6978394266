//! The `dryfilm` command line.
fn main() {}
