//! Measurements on sampled runs that several cases make: zero crossings and the total energy.

use engine::model::Model;

/// Times where `x` changes sign, interpolated linearly between samples.
pub fn zero_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| x[k - 1] * x[k] < 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * x[k - 1] / (x[k - 1] - x[k]))
        .collect()
}

/// The total energy (kinetic plus the elements' and gravity's potential) at each state.
pub fn total_energy(model: &Model, states: &[Vec<f64>]) -> Vec<f64> {
    let mut data = model.data();
    states
        .iter()
        .map(|y| {
            let [t, v, _] = model.eval_energy(&mut data, 0.0, y);
            t + v
        })
        .collect()
}
