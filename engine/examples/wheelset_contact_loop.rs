//! The wheelset contact kernel of the `contact_mechanics` bench in a loop, for instruction
//! counts, which unlike times do not depend on what else the machine is doing:
//!
//! ```text
//! cargo build --release -p engine --example wheelset_contact_loop
//! valgrind --tool=callgrind target/release/examples/wheelset_contact_loop MODE 20000
//! ```
//!
//! MODE: `value`, `jac` (every row of partials), `rows` (the generalised forces' rows, as a
//! model's Jacobian reads them), or `none` (the set-up alone, to subtract). With a third
//! argument `min`, it times instead: the fastest of 100 batches, per call (on a shared
//! machine the least disturbed figure; `cargo run --release -p engine --example
//! wheelset_contact_loop -- rows 1000000 min`).
use std::hint::black_box;

use engine::contact::wheelset_contact::{input, output};
use engine::expr::ExternalFn;

#[path = "../benches/common/wheelset_contact.rs"]
mod wheelset_kernel;

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let n: usize = std::env::args()
        .nth(2)
        .map_or(100_000, |s| s.parse().unwrap_or(100_000));
    let (f, x) = wheelset_kernel::kernel_and_state();
    let mut out = vec![0.0; output::COUNT];
    let mut jac = vec![0.0; output::COUNT * input::COUNT];
    let rows: Vec<bool> = (0..output::COUNT).map(|k| k < output::WHEEL).collect();
    let timed = std::env::args().nth(3).as_deref() == Some("min");
    let mut s = 0.0;
    let mut run = |count: usize| {
        for _ in 0..count {
            match mode.as_str() {
                "value" => f.eval(black_box(&x), &mut out, None),
                "jac" => f.eval(black_box(&x), &mut out, Some(&mut jac)),
                "rows" => f.eval_rows(black_box(&x), &mut out, &mut jac, &rows),
                _ => {}
            }
            s += out[1] + jac[7];
        }
    };
    if timed {
        // the fastest of 100 batches: the figure least disturbed by the rest of the machine
        let batch = (n / 100).max(1);
        let mut best = f64::INFINITY;
        for _ in 0..100 {
            let t = std::time::Instant::now();
            run(batch);
            best = best.min(t.elapsed().as_secs_f64() / batch as f64);
        }
        println!(
            "{mode}: {:.1} ns per call (fastest of 100 batches of {batch})",
            best * 1e9
        );
    } else {
        run(n);
    }
    println!("{s}");
}
