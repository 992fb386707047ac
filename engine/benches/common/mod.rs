//! Shared set-up of the benchmarks.

/// Times that differ on every call (alternating `base` and `base + 1 µs`): each evaluation of
/// a model then computes its track inputs, which a run reuses between evaluations at one time.
pub fn new_time_each_call(base: f64) -> impl FnMut() -> f64 {
    let mut k = 0u32;
    move || {
        k = k.wrapping_add(1);
        base + 1e-6 * f64::from(k & 1)
    }
}
