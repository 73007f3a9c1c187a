//! What the hand-rolled benches (`harness = false`) share: when to run, how many rounds, medians.

/// The number of rounds (`ROUNDS=n`, else `default`), or `None` when the binary was not started
/// by `cargo bench`: that passes `--bench`, while `cargo test --benches` passes nothing and only
/// checks that the bench starts.
pub fn rounds(default: usize) -> Option<usize> {
    if !std::env::args().any(|a| a == "--bench") {
        return None;
    }
    Some(
        std::env::var("ROUNDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default),
    )
}

/// The median of `v` (the upper one of an even count), sorting `v`.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
