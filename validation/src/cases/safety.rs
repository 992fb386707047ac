//! Running safety: Nadal's derailment limit.
//!
//! - `safety.nadal`: `engine::analysis::safety::nadal_limit` against the check table of the
//!   values computed from Nadal's formula (`validation/data/safety/nadal_limit.csv`, rounded to
//!   0.01; `docs/sources.md` \[Nadal 1908\]), and against the
//!   force balance at a sliding flange contact of angle β: with the normal force N and the
//!   friction μN opposing the wheel's climb, Q = N(cos β + μ sin β) and Y = N(sin β − μ cos β)
//!   (the classical derivation of Nadal's formula), so
//!   Y/Q = (sin β − μ cos β)/(cos β + μ sin β).
//!
//! Room for the other safety criteria (Prud'homme, ΔQ/Q) and for the comfort indices
//! (Sperling, EN 12299) when reference cases with published numbers are at hand.

use engine::analysis::safety::nadal_limit;
use engine::diag::Error;

use crate::case::{Case, Check, Outcome, Tolerance};
use crate::data::numeric_table;

fn nadal() -> Result<Outcome, Error> {
    let t = numeric_table("safety/nadal_limit.csv")?;
    let beta = t.column_named("flange_angle_deg")?;
    let mu = t.column_named("friction")?;
    let lim = t.column_named("yq_limit")?;
    let rounding = t.column_named("rounding")?;
    let mut checks = Vec::new();
    for i in 0..beta.len() {
        checks.push(Check::new(
            format!("(Y/Q)_lim at β = {}°, μ = {} (table)", beta[i], mu[i]),
            nadal_limit(beta[i].to_radians(), mu[i]),
            lim[i],
            Tolerance::Absolute(0.5 * rounding[i]),
            "-",
        ));
    }
    for (beta_deg, mu) in [
        (60.0_f64, 0.1),
        (65.0, 0.25),
        (70.0, 0.0),
        (72.0, 0.4),
        (75.0, 0.5),
    ] {
        let b = beta_deg.to_radians();
        let (s, c) = b.sin_cos();
        let balance = (s - mu * c) / (c + mu * s);
        checks.push(Check::new(
            format!("(Y/Q)_lim at β = {beta_deg}°, μ = {mu} (force balance)"),
            nadal_limit(b, mu),
            balance,
            Tolerance::Relative(1e-12),
            "-",
        ));
    }
    Ok(checks.into())
}

pub fn cases() -> Vec<Case> {
    vec![Case::new(
        "safety.nadal",
        "Nadal's derailment limit",
        "Nadal (1908), docs/sources.md [Nadal 1908] \
         (validation/data/safety/nadal_limit.csv); flange force balance",
        nadal,
    )]
}
