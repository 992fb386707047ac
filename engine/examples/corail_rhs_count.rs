//! The Corail's right-hand side evaluated N times, as `core_eval`'s "corail rhs" does (a state
//! off the equilibrium, a new time at every call), for a load-independent cost figure:
//!
//!   valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!       target/release/examples/corail_rhs_count exact 20000
//!
//! against the same with `linear` (first-order rotations) and with N = 10000; the difference
//! of the two counts over 10 000 evaluations is the instructions per right-hand side,
//! without the compilation and the equilibrium. docs/performance.md records the figures.

use std::hint::black_box;

fn main() {
    let mut args = std::env::args().skip(1);
    let kinematics = match args.next().as_deref() {
        Some("linear") => engine::mechanics::Kinematics::Linear,
        _ => engine::mechanics::Kinematics::Exact,
    };
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut spec = engine::load::load_model(&root.join("models/corail.yaml")).expect("model");
    spec.kinematics = kinematics;
    let m = engine::compile::compile(&spec).expect("compiles");
    let eq = engine::simulate::static_equilibrium(&m).expect("equilibrium");
    let mut y = eq.state.clone();
    for (i, v) in y.iter_mut().enumerate().skip(m.ndof()) {
        *v = 1e-3 * (i as f64).sin();
    }
    let mut data = m.data();
    let mut f = vec![0.0; m.nstates()];
    let mut sum = 0.0;
    for k in 0..n {
        let t = 1.0 + 1e-4 * k as f64;
        m.eval_rhs(&mut data, black_box(t), black_box(&y), &mut f);
        sum += f[0];
    }
    println!(
        "{kinematics:?}: {n} right-hand sides ({sum:e}) of a tape of {} instructions",
        m.rhs_tape.len()
    );
}
