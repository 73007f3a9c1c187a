//! Empty: cargo resolves this package's build dependencies (Cargo.toml) only because it has a
//! build script.

fn main() {}
