//! No code. Cargo compiles a crate once per set of features; without this package the FMU
//! libraries' dependencies (nalgebra, serde, num-traits...) would get other features in
//! `cargo run -p fmu-build` than in `cargo build --bin ballbot`, and be compiled twice.
//! Cargo.toml says which features; BENCHMARKS.md ("Build time") what it saves.
