//! Compiles the C reference step with the flags a C user would pick (-O2, no fast-math).
fn main() {
    println!("cargo:rerun-if-changed=c/plant_rk4.c");
    cc::Build::new()
        .file("c/plant_rk4.c")
        .opt_level(2)
        .warnings(true)
        .extra_warnings(true)
        .compile("plant_rk4");
}
