//! Own generalized-α integrator (Chung & Hulbert 1993) on the second-order layout
//! `y = [q (n2), v (n2), w (rest)]`, with HHT-α and Newmark as special cases.
//!
//! # Algorithm
//! The acceleration is the v-block of the right-hand side, `q̈ = A(t, y)`, and the extra
//! first-order states obey `ẇ = g(t, y)` (the w-block); the q-block of the rhs (`q' = v`) is
//! not used, the scheme itself ties q to v. One step from `t_n` to `t_{n+1} = t_n + h` reads,
//! in the form of Arnold & Brüls (2007), "Convergence of the generalized-α scheme for
//! constrained mechanical systems", Multibody Syst. Dyn. 18, 185–202, eqs. (6)–(7), where the
//! equations of motion hold at `t_{n+1}` and an acceleration-like variable `a` carries the
//! α-averaging:
//!
//! ```text
//! q_{n+1} = q_n + h v_n + h² (½ − β) a_n + h² β a_{n+1}
//! v_{n+1} = v_n + h (1 − γ) a_n + h γ a_{n+1}
//! (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) q̈_{n+1} + α_f q̈_n,    q̈_{n+1} = A(t_{n+1}, y_{n+1})
//! ```
//!
//! For linear systems this is exactly Chung & Hulbert's scheme (their equilibrium at
//! `t_{n+1−α_f}` is the same weighted sum). The w-block uses the first-order generalized-α of
//! Jansen, Whiting & Hulbert (2000), Comput. Methods Appl. Mech. Engrg. 190, 305–319, written in
//! the same form (rate-like variable `b`):
//!
//! ```text
//! w_{n+1} = w_n + h (1 − γ₁) b_n + h γ₁ b_{n+1}
//! (1 − α_m₁) b_{n+1} + α_m₁ b_n = (1 − α_f₁) ẇ_{n+1} + α_f₁ ẇ_n,    ẇ_{n+1} = g(t_{n+1}, y_{n+1})
//! ```
//!
//! Parameters from the spectral radius at infinity ρ∞ (see [`GenAlphaParams`]): Chung &
//! Hulbert (1993), J. Appl. Mech. 60, 371–375, eqs. (25) and (17); JWH (2000) eq. (24),
//! converted to weights on the old values (α ↦ 1 − α). Starting values `a_0 = q̈_0`,
//! `b_0 = ẇ_0`.
//!
//! The unknowns of a step are `x = q̈_{n+1}` and `z = ẇ_{n+1}`; Newton's method on
//! `x − A(y_{n+1}(x, z)) = 0`, `z − g(y_{n+1}(x, z)) = 0` uses the iteration matrix
//!
//! ```text
//! S = I − [ ∂A/∂q·h²β c_a + ∂A/∂v·hγ c_a    ∂A/∂w·hγ₁ c_b ]
//!         [ ∂g/∂q·h²β c_a + ∂g/∂v·hγ c_a    ∂g/∂w·hγ₁ c_b ],  c_a = (1−α_f)/(1−α_m), c_b = (1−α_f₁)/(1−α_m₁)
//! ```
//!
//! built from the Jacobian blocks of the system into a fixed sparse pattern. faer's symbolic LU
//! of that pattern is computed once; numeric refactorisations happen only when the step size
//! changes by more than 20 % or after a Newton failure (with a fresh Jacobian); otherwise the
//! factorisation (and the Jacobian) is reused from step to step while Newton converges.
//!
//! # Step size
//! With [`Settings::fixed_step`] the step is fixed (last step shortened to land on the end
//! time). Otherwise an estimate of the local truncation error controls it (accept when the
//! weighted RMS norm is ≤ 1, new step `h·clamp(0.9·err^(−1/3), 0.2, 2)`, the exponent
//! −1/(p+1) of a local error O(h³); kept when the factor is in [1, 1.2]). The estimate is the
//! leading term of the local error of this scheme (derived here, see [`ErrorCoefficients`]):
//! with `δ = α_m − α_f` the averaged variable behaves as `a_n = q̈_n + δh q⃛_n + κh² q⁗_n +
//! O(h³)` (the O(h) part is Arnold & Brüls 2007's `a_n = q̈(t_n + Δ_α h) + O(h²)`), and one
//! step from exact values commits
//! - q: `C_q h³ q⃛`, `C_q = β − 1/6 + δ/2`, estimated as `C_q h² (q̈_{n+1} − q̈_n)`; for
//!   Newmark (δ = 0) this is Zienkiewicz & Xie (1991), Earthquake Eng. Struct. Dyn. 20,
//!   871–887, `h² (β − 1/6) Δq̈`, which overestimates the generalized-α error (by 1.64× at
//!   ρ∞ = 0.8, where `C_q = 0.0864` against `β − 1/6 = 0.142`);
//! - v: `v2 h² q⃛ + C_v h³ q⁗`, `v2 = γ + δ − ½` (zero under Chung & Hulbert's second-order
//!   condition, non-zero only for Newmark with γ ≠ ½), `C_v = κ + γ(δ + ½) − 1/6`
//!   (1/12 for the trapezoidal rule), estimated with `h Δq̈` and with
//!   `h² q⁗ ≈ 2h/(h + h_{n−1}) (Δq̈_{n+1} − (h/h_{n−1}) Δq̈_n)` (needs a previous step);
//! - w: the same as v with the first-order parameters (α_m₁, α_f₁, γ₁) and ẇ for q̈.
//!
//! The module tests check these coefficients against the measured error of one step.
//!
//! Outputs inside a step use cubic Hermite interpolation of each block with its rate at both
//! ends.

use crate::driver::{self, NonFiniteRecord, Outputs};
use crate::sparse_lu::SparseLu;
use crate::{Control, Failure, FailureKind, OdeSystem, Settings, SparsityPattern, Stats};

/// Parameters of the generalized-α family, as weights on the *old* values (α = 0 for both
/// gives Newmark).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenAlphaParams {
    /// Second-order block: acceleration averaging weight.
    pub alpha_m: f64,
    /// Second-order block: force averaging weight.
    pub alpha_f: f64,
    pub beta: f64,
    pub gamma: f64,
    /// First-order block (w): rate averaging weight.
    pub alpha_m1: f64,
    /// First-order block (w): right-hand-side averaging weight.
    pub alpha_f1: f64,
    pub gamma1: f64,
}

impl GenAlphaParams {
    /// Chung & Hulbert (1993), eqs. (25), (17): α_m = (2ρ∞ − 1)/(ρ∞ + 1),
    /// α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f, β = ¼ (1 − α_m + α_f)². First-order block from
    /// Jansen, Whiting & Hulbert (2000), eq. (24), in old-value weights:
    /// α_m₁ = (3ρ∞ − 1)/(2(1 + ρ∞)), α_f₁ = ρ∞/(1 + ρ∞), γ₁ = ½ − α_m₁ + α_f₁.
    /// ρ∞ = 1 is the (energy-conserving, non-dissipative) trapezoidal rule; ρ∞ < 1 damps
    /// high frequencies while staying second-order accurate.
    pub fn chung_hulbert(rho_inf: f64) -> Self {
        let r = rho_inf;
        let alpha_m = (2.0 * r - 1.0) / (r + 1.0);
        let alpha_f = r / (r + 1.0);
        let alpha_m1 = (3.0 * r - 1.0) / (2.0 * (1.0 + r));
        let alpha_f1 = r / (1.0 + r);
        Self {
            alpha_m,
            alpha_f,
            gamma: 0.5 - alpha_m + alpha_f,
            beta: 0.25 * (1.0 - alpha_m + alpha_f).powi(2),
            alpha_m1,
            alpha_f1,
            gamma1: 0.5 - alpha_m1 + alpha_f1,
        }
    }

    /// HHT-α (Hilber, Hughes & Taylor 1977, Earthquake Eng. Struct. Dyn. 5, 283–292) as the
    /// generalized-α case α_m = 0: α_f = (1 − ρ∞)/(1 + ρ∞) ∈ [0, 1/3] for ρ∞ ∈ [1/2, 1],
    /// γ = ½ + α_f, β = ¼ (1 + α_f)² (Chung & Hulbert 1993, §3). The w-block uses the same
    /// α's (α_m₁ = 0, α_f₁ = α_f, γ₁ = ½ + α_f).
    pub fn hht(rho_inf: f64) -> Self {
        let alpha_f = (1.0 - rho_inf) / (1.0 + rho_inf);
        Self {
            alpha_m: 0.0,
            alpha_f,
            gamma: 0.5 + alpha_f,
            beta: 0.25 * (1.0 + alpha_f).powi(2),
            alpha_m1: 0.0,
            alpha_f1: alpha_f,
            gamma1: 0.5 + alpha_f,
        }
    }

    /// Newmark (1959) with β, γ (α_m = α_f = 0); the w-block is the generalized trapezoidal
    /// rule with weight γ.
    pub fn newmark(beta: f64, gamma: f64) -> Self {
        Self {
            alpha_m: 0.0,
            alpha_f: 0.0,
            beta,
            gamma,
            alpha_m1: 0.0,
            alpha_f1: 0.0,
            gamma1: gamma,
        }
    }

    /// Newmark parameters this implementation accepts: 0 ≤ β ≤ ½, ½ ≤ γ ≤ 1 (γ < ½ is
    /// unstable; unconditional stability needs 2β ≥ γ as well).
    pub(crate) fn check_newmark(beta: f64, gamma: f64) -> Result<(), String> {
        if (0.0..=0.5).contains(&beta) && (0.5..=1.0).contains(&gamma) {
            Ok(())
        } else {
            Err(format!(
                "Newmark needs 0 ≤ β ≤ 1/2 and 1/2 ≤ γ ≤ 1, got β = {beta}, γ = {gamma}"
            ))
        }
    }
}

/// Which state block a Jacobian column belongs to (sets its coefficient in S).
#[derive(Clone, Copy)]
enum Block {
    Q,
    V,
    W,
}

/// The iteration matrix S on its fixed pattern, with the map from Jacobian entries into it.
struct IterationMatrix {
    lu: SparseLu,
    diag: Vec<usize>,
    /// (Jacobian value index, S value index, column block) for rows of the v and w blocks.
    map: Vec<(usize, usize, Block)>,
}

impl IterationMatrix {
    fn new(jp: &SparsityPattern, n2: usize) -> Result<Self, String> {
        let n = jp.n;
        let m = n - n2;
        let col_of = |c: usize| {
            if c < n2 {
                (c, Block::Q)
            } else if c < 2 * n2 {
                (c - n2, Block::V)
            } else {
                (c - n2, Block::W)
            }
        };
        let mut entries: Vec<(usize, usize)> = (0..m).map(|i| (i, i)).collect();
        for c in 0..n {
            for k in jp.col_ptr[c]..jp.col_ptr[c + 1] {
                let r = jp.row_idx[k];
                if r >= n2 {
                    entries.push((r - n2, col_of(c).0));
                }
            }
        }
        let sp = SparsityPattern::from_entries(m, &entries);
        let diag = (0..m)
            .map(|i| sp.index_of(i, i).expect("diagonal"))
            .collect();
        let mut map = Vec::new();
        for c in 0..n {
            for k in jp.col_ptr[c]..jp.col_ptr[c + 1] {
                let r = jp.row_idx[k];
                if r >= n2 {
                    let (sc, block) = col_of(c);
                    map.push((k, sp.index_of(r - n2, sc).expect("in pattern"), block));
                }
            }
        }
        Ok(Self {
            lu: SparseLu::new(&sp)?,
            diag,
            map,
        })
    }

    /// Fill S from the Jacobian values for step h and factorise.
    fn factor(&mut self, jac: &[f64], coef: [f64; 3]) -> Result<(), String> {
        let vals = self.lu.values_mut();
        vals.fill(0.0);
        for &d in &self.diag {
            vals[d] = 1.0;
        }
        for &(k, pos, block) in &self.map {
            let c = match block {
                Block::Q => coef[0],
                Block::V => coef[1],
                Block::W => coef[2],
            };
            vals[pos] -= c * jac[k];
        }
        self.lu.factor()
    }
}

/// The step-invariant state of the scheme at `t_n`.
#[derive(Clone)]
struct Point {
    t: f64,
    /// Full state [q, v, w].
    y: Vec<f64>,
    /// True rates: q̈ (n2) followed by ẇ (nw).
    rate: Vec<f64>,
    /// α-averaged variables: a (n2) followed by b (nw).
    avg: Vec<f64>,
}

struct Scheme {
    p: GenAlphaParams,
    n2: usize,
}

impl Scheme {
    /// c_a and c_b: ∂a_{n+1}/∂x and ∂b_{n+1}/∂z.
    fn c(&self) -> (f64, f64) {
        let p = &self.p;
        (
            (1.0 - p.alpha_f) / (1.0 - p.alpha_m),
            (1.0 - p.alpha_f1) / (1.0 - p.alpha_m1),
        )
    }

    /// Coefficients of the q, v, w columns of the Jacobian in S.
    fn coef(&self, h: f64) -> [f64; 3] {
        let (ca, cb) = self.c();
        [
            h * h * self.p.beta * ca,
            h * self.p.gamma * ca,
            h * self.p.gamma1 * cb,
        ]
    }

    /// State and averaged variables at t_n + h for unknown rates `xz` = [x, z].
    fn update(&self, pt: &Point, h: f64, xz: &[f64], y1: &mut [f64], avg1: &mut [f64]) {
        let (p, n2) = (&self.p, self.n2);
        for i in 0..n2 {
            let a0 = pt.avg[i];
            let a1 = (p.alpha_f * pt.rate[i] - p.alpha_m * a0 + (1.0 - p.alpha_f) * xz[i])
                / (1.0 - p.alpha_m);
            avg1[i] = a1;
            let (q0, v0) = (pt.y[i], pt.y[n2 + i]);
            y1[i] = q0 + h * v0 + h * h * ((0.5 - p.beta) * a0 + p.beta * a1);
            y1[n2 + i] = v0 + h * ((1.0 - p.gamma) * a0 + p.gamma * a1);
        }
        for j in n2..xz.len() {
            let b0 = pt.avg[j];
            let b1 = (p.alpha_f1 * pt.rate[j] - p.alpha_m1 * b0 + (1.0 - p.alpha_f1) * xz[j])
                / (1.0 - p.alpha_m1);
            avg1[j] = b1;
            let wi = n2 + j;
            y1[wi] = pt.y[wi] + h * ((1.0 - p.gamma1) * b0 + p.gamma1 * b1);
        }
    }
}

/// Leading coefficients of the local truncation error of one step, per block (see the module
/// documentation, "Step size"): q error `C_q h³ q⃛`, v error `v2 h² q⃛ + C_v h³ q⁗`, w error
/// `w2 h² ẅ + C_w h³ w⃛`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ErrorCoefficients {
    pub(crate) q3: f64,
    pub(crate) v2: f64,
    pub(crate) v3: f64,
    pub(crate) w2: f64,
    pub(crate) w3: f64,
}

impl ErrorCoefficients {
    /// From the parameters: with δ = α_m − α_f the averaged variable is
    /// `a_n = q̈_n + δh q⃛_n + κh² q⁗_n + O(h³)`, `κ = (1 − α_f)/2 − (1 − α_m)(δ + ½)` (from
    /// its defining relation, expanded to O(h²)), and
    /// inserting that into the q and v updates and expanding the exact solution gives
    /// `C_q = β − 1/6 + δ/2`, `v2 = γ + δ − ½`, `C_v = κ + γ (δ + ½) − 1/6`; the w block the
    /// same with (α_m₁, α_f₁, γ₁). For Newmark (δ = κ = 0) these are Zienkiewicz & Xie's
    /// `β − 1/6` and the trapezoidal rule's `1/12` (γ = ½).
    pub(crate) fn of(p: &GenAlphaParams) -> Self {
        let rate = |alpha_m: f64, alpha_f: f64, gamma: f64| {
            let delta = alpha_m - alpha_f;
            let kappa = 0.5 * (1.0 - alpha_f) - (1.0 - alpha_m) * (delta + 0.5);
            (
                gamma + delta - 0.5,
                kappa + gamma * (delta + 0.5) - 1.0 / 6.0,
            )
        };
        let (v2, v3) = rate(p.alpha_m, p.alpha_f, p.gamma);
        let (w2, w3) = rate(p.alpha_m1, p.alpha_f1, p.gamma1);
        Self {
            q3: p.beta - 1.0 / 6.0 + 0.5 * (p.alpha_m - p.alpha_f),
            v2,
            v3,
            w2,
            w3,
        }
    }
}

struct Work<'s, S: ?Sized> {
    sys: &'s mut S,
    stats: Stats,
    nonfinite: NonFiniteRecord,
    f: Vec<f64>,
}

impl<S: OdeSystem + ?Sized> Work<'_, S> {
    fn rhs(&mut self, t: f64, y: &[f64]) -> bool {
        self.sys.rhs(t, y, &mut self.f);
        self.stats.rhs_evaluations += 1;
        self.nonfinite.check(t, y, &self.f)
    }

    /// Rates [A; g] from the last rhs evaluation.
    fn rates_into(&self, n2: usize, out: &mut [f64]) {
        out.copy_from_slice(&self.f[n2..]);
    }
}

/// Outcome of one Newton solve.
enum Newton {
    Converged { iterations: usize },
    Failed,
}

pub(crate) fn integrate<S: OdeSystem + ?Sized>(
    sys: &mut S,
    params: GenAlphaParams,
    t0: f64,
    y0: &[f64],
    out: &mut Outputs<'_>,
    settings: &Settings,
) -> Result<Stats, Failure> {
    let n = y0.len();
    let n2 = sys.second_order_dim();
    let m = n - n2;
    let t_end = out.t_end();
    let jp = sys.jacobian_pattern().clone();
    let scheme = Scheme { p: params, n2 };
    let ec = ErrorCoefficients::of(&params);
    let mut w = Work {
        sys,
        stats: Stats::default(),
        nonfinite: NonFiniteRecord::default(),
        f: vec![0.0; n],
    };
    let fail = |w: &mut Work<'_, S>, pt: &Point, kind: FailureKind| {
        let seen = w.nonfinite.seen.take();
        driver::failure(pt.t, &pt.y, kind, w.stats.clone(), seen)
    };

    let mut pt = Point {
        t: t0,
        y: y0.to_vec(),
        rate: vec![0.0; m],
        avg: vec![0.0; m],
    };
    if let Err(reason) = out.deliver(t0, y0, |_, _| unreachable!("only t0 itself")) {
        return Err(fail(&mut w, &pt, FailureKind::Stopped(reason)));
    }
    if out.all_delivered() {
        return Ok(w.stats);
    }
    let mut iter = match IterationMatrix::new(&jp, n2) {
        Ok(it) => it,
        Err(e) => return Err(fail(&mut w, &pt, FailureKind::Solver(e))),
    };
    // Starting values: true rates at t0, a_0 = q̈_0, b_0 = ẇ_0.
    if !w.rhs(t0, y0) {
        return Err(fail(&mut w, &pt, FailureKind::NonFinite));
    }
    w.rates_into(n2, &mut pt.rate);
    pt.avg.clone_from(&pt.rate);
    let f0 = w.f.clone();

    let fixed = settings.fixed_step;
    let max_step = settings.max_step.unwrap_or(f64::INFINITY);
    let mut h = if let Some(hf) = fixed {
        hf
    } else if let Some(h0) = settings.initial_step {
        h0
    } else {
        driver::starting_step(
            &mut |t, y, o| {
                w.sys.rhs(t, y, o);
                w.stats.rhs_evaluations += 1;
                o.iter().all(|v| v.is_finite())
            },
            t0,
            y0,
            &f0,
            2.0,
            settings,
            t_end - t0,
        )
    };
    h = h.min(max_step);

    let mut jac = vec![0.0; jp.nnz()];
    let mut jac_fresh;
    w.sys.jacobian(t0, y0, &mut jac);
    w.stats.jacobian_evaluations += 1;
    w.nonfinite.check_jacobian(t0, &jp, &jac);
    jac_fresh = true;
    let mut h_fact = f64::NAN;

    let mut xz = vec![0.0; m];
    let mut dxz = vec![0.0; m];
    let mut y1 = vec![0.0; n];
    let mut avg1 = vec![0.0; m];
    let mut dy = vec![0.0; n];
    let mut err_vec = vec![0.0; n];
    // Previous step's rate change (for the second-difference error term).
    let mut prev_delta: Option<(f64, Vec<f64>)> = None;
    let mut i_fixed = 0usize;
    let newton_tol = 0.01;
    let max_iter = 10;
    // Newton contraction estimate θ/(1 − θ) from the last iteration that measured it
    // (Hairer & Wanner, Solving ODEs II, §IV.8, eq. (8.10)–(8.11)); it grows back towards 1
    // from step to step (η ← η^0.8) so that it is re-measured regularly.
    let mut eta: f64 = 1.0;

    loop {
        if w.stats.steps >= settings.max_steps {
            return Err(fail(&mut w, &pt, FailureKind::TooManySteps));
        }
        // Step size for this attempt, landing exactly on t_end.
        let t_new = if let Some(hf) = fixed {
            let t_grid = t0 + (i_fixed + 1) as f64 * hf;
            if t_grid >= t_end - 1e-9 * hf {
                t_end
            } else {
                t_grid
            }
        } else if pt.t + 1.0001 * h >= t_end {
            t_end
        } else {
            pt.t + h
        };
        let h_step = t_new - pt.t;

        // Refactorise S when h moved by more than 20 % (or never factorised).
        if !(h_fact.is_finite() && (h_step / h_fact - 1.0).abs() <= 0.2) {
            if let Err(e) = iter.factor(&jac, scheme.coef(h_step)) {
                return Err(fail(&mut w, &pt, FailureKind::Solver(e)));
            }
            w.stats.factorisations += 1;
            h_fact = h_step;
        }

        // Newton iterations from the predictor x = q̈_n, z = ẇ_n.
        xz.copy_from_slice(&pt.rate);
        let coef = scheme.coef(h_step);
        let newton = 'newton: {
            let mut prev_norm = f64::INFINITY;
            eta = eta.max(f64::EPSILON).powf(0.8);
            for k in 0..max_iter {
                scheme.update(&pt, h_step, &xz, &mut y1, &mut avg1);
                if !w.rhs(t_new, &y1) {
                    break 'newton Newton::Failed;
                }
                for r in 0..m {
                    dxz[r] = w.f[n2 + r] - xz[r];
                }
                iter.lu.solve_in_place(&mut dxz);
                for r in 0..m {
                    xz[r] += dxz[r];
                }
                // Size of the state change this increment causes.
                for i in 0..n2 {
                    dy[i] = coef[0] * dxz[i];
                    dy[n2 + i] = coef[1] * dxz[i];
                }
                for j in n2..m {
                    dy[n2 + j] = coef[2] * dxz[j];
                }
                let norm = driver::error_norm(&dy, &pt.y, &y1, settings.rtol, settings.atol);
                if !norm.is_finite() {
                    break 'newton Newton::Failed;
                }
                let rate = norm / prev_norm;
                if k > 0 && rate < 1.0 {
                    eta = rate / (1.0 - rate);
                }
                // Converged when the estimated remaining error η‖Δ‖ is small; after a single
                // iteration only if the correction itself is within the tolerance, so a stale
                // η cannot accept a large first correction.
                let first_ok = k == 0 && norm <= 1.0 && eta * norm <= newton_tol;
                if norm <= newton_tol
                    || first_ok
                    || (k > 0 && rate < 1.0 && eta * norm <= newton_tol)
                {
                    break 'newton Newton::Converged { iterations: k + 1 };
                }
                if k > 0 && rate > 0.9 {
                    break 'newton Newton::Failed;
                }
                prev_norm = norm;
            }
            Newton::Failed
        };

        let iterations = match newton {
            Newton::Converged { iterations } => iterations,
            Newton::Failed => {
                w.stats.rejected_steps += 1;
                if jac_fresh && h_fact == h_step {
                    // Fresh Jacobian and matching h did not help: shorter step.
                    if fixed.is_some() {
                        let kind = if w.nonfinite.seen.is_some() {
                            FailureKind::NonFinite
                        } else {
                            FailureKind::Solver(format!(
                                "Newton iteration did not converge with the fixed step {h_step}"
                            ))
                        };
                        return Err(fail(&mut w, &pt, kind));
                    }
                    h = h_step * 0.25;
                    if h < driver::min_step_at(settings, pt.t) || pt.t + h == pt.t {
                        let h_min = driver::min_step_at(settings, pt.t);
                        if w.nonfinite.seen.is_some() {
                            return Err(fail(&mut w, &pt, FailureKind::NonFinite));
                        }
                        let why = "Newton iteration did not converge";
                        let stats = w.stats.clone();
                        return Err(driver::collapse(pt.t, &pt.y, stats, why, h, h_min, None));
                    }
                } else {
                    // Fresh Jacobian at t_n, refactorise, retry the same step.
                    w.sys.jacobian(pt.t, &pt.y, &mut jac);
                    w.stats.jacobian_evaluations += 1;
                    w.nonfinite.check_jacobian(pt.t, &jp, &jac);
                    jac_fresh = true;
                    eta = 1.0;
                    h_fact = f64::NAN;
                }
                continue;
            }
        };
        // Final state of the step with the converged rates.
        scheme.update(&pt, h_step, &xz, &mut y1, &mut avg1);

        // Local error estimate (adaptive mode).
        let mut accept = true;
        let mut factor = 1.0;
        if fixed.is_none() {
            for r in 0..m {
                let delta = xz[r] - pt.rate[r];
                // h² times the second derivative of the rate, from two successive changes
                // over steps h_prev and h (Taylor expansion about t_n; exact for equal steps
                // up to O(h³)).
                let second = match &prev_delta {
                    Some((h_prev, d_prev)) => {
                        2.0 * h_step / (h_step + h_prev) * (delta - h_step / h_prev * d_prev[r])
                    }
                    None => 0.0,
                };
                if r < n2 {
                    err_vec[r] = h_step * h_step * ec.q3 * delta;
                    err_vec[n2 + r] = h_step * (ec.v2 * delta + ec.v3 * second);
                } else {
                    err_vec[n2 + r] = h_step * (ec.w2 * delta + ec.w3 * second);
                }
            }
            let err = driver::error_norm(&err_vec, &pt.y, &y1, settings.rtol, settings.atol);
            factor = if err.is_nan() {
                0.2
            } else if err > 0.0 {
                (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 2.0)
            } else {
                2.0
            };
            accept = err <= 1.0;
        }
        if !accept {
            w.stats.rejected_steps += 1;
            h = h_step * factor;
            if h < driver::min_step_at(settings, pt.t) || pt.t + h == pt.t {
                let h_min = driver::min_step_at(settings, pt.t);
                let worst =
                    driver::worst_component(&err_vec, &pt.y, &y1, settings.rtol, settings.atol);
                let why = "error test failed";
                let stats = w.stats.clone();
                return Err(driver::collapse(pt.t, &pt.y, stats, why, h, h_min, worst));
            }
            continue;
        }

        // Accepted: outputs by cubic Hermite interpolation, then the event check.
        w.stats.steps += 1;
        i_fixed += 1;
        // Rates at both ends: q̇ = v, q̈ = x, ẇ = z (the converged iterate at t_{n+1}).
        let delivered = {
            let (pt_ref, y1_ref, xz_ref) = (&pt, &y1, &xz);
            out.deliver(t_new, &y1, |ti, buf| {
                let s = (ti - pt_ref.t) / h_step;
                let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
                let h10 = s * (1.0 - s) * (1.0 - s);
                let h01 = s * s * (3.0 - 2.0 * s);
                let h11 = s * s * (s - 1.0);
                let herm = |y0: f64, d0: f64, y1: f64, d1: f64| {
                    h00 * y0 + h_step * h10 * d0 + h01 * y1 + h_step * h11 * d1
                };
                for i in 0..n2 {
                    buf[i] = herm(pt_ref.y[i], pt_ref.y[n2 + i], y1_ref[i], y1_ref[n2 + i]);
                    buf[n2 + i] = herm(pt_ref.y[n2 + i], pt_ref.rate[i], y1_ref[n2 + i], xz_ref[i]);
                }
                for j in n2..xz_ref.len() {
                    buf[n2 + j] = herm(pt_ref.y[n2 + j], pt_ref.rate[j], y1_ref[n2 + j], xz_ref[j]);
                }
            })
        };
        if fixed.is_none() {
            let (h_prev, d_prev) = prev_delta.get_or_insert_with(|| (0.0, vec![0.0; m]));
            *h_prev = h_step;
            for r in 0..m {
                d_prev[r] = xz[r] - pt.rate[r];
            }
        }
        pt.t = t_new;
        pt.y.copy_from_slice(&y1);
        pt.rate.copy_from_slice(&xz);
        pt.avg.copy_from_slice(&avg1);
        w.nonfinite.clear();
        jac_fresh = false;
        if let Err(reason) = delivered {
            return Err(fail(&mut w, &pt, FailureKind::Stopped(reason)));
        }
        if let Control::Stop(reason) = w.sys.check_step(pt.t, &pt.y) {
            return Err(fail(&mut w, &pt, FailureKind::Stopped(reason)));
        }
        if out.all_delivered() {
            return Ok(w.stats);
        }
        if fixed.is_none() {
            // Keep h (and the factorisation) for small increases; a slow Newton asks for a
            // fresh Jacobian on the next step.
            if (1.0..=1.2).contains(&factor) {
                h = h.max(h_step);
            } else {
                h = h_step * factor;
            }
            h = h.min(max_step);
        }
        if iterations > 4 {
            w.sys.jacobian(pt.t, &pt.y, &mut jac);
            w.stats.jacobian_evaluations += 1;
            w.nonfinite.check_jacobian(pt.t, &jp, &jac);
            jac_fresh = true;
            h_fact = f64::NAN;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Chung & Hulbert (1993): ρ∞ = 1 gives the trapezoidal rule (α_m = α_f = ½, β = ¼,
    /// γ = ½); ρ∞ = 0 gives α_m = −1, α_f = 0, γ = 3/2, β = 1.
    #[test]
    fn chung_hulbert_1993_parameter_limits() {
        let p = GenAlphaParams::chung_hulbert(1.0);
        assert!((p.alpha_m - 0.5).abs() < 1e-15 && (p.alpha_f - 0.5).abs() < 1e-15);
        assert!((p.beta - 0.25).abs() < 1e-15 && (p.gamma - 0.5).abs() < 1e-15);
        assert!((p.gamma1 - 0.5).abs() < 1e-15);
        let p = GenAlphaParams::chung_hulbert(0.0);
        assert!((p.alpha_m + 1.0).abs() < 1e-15 && p.alpha_f.abs() < 1e-15);
        assert!((p.gamma - 1.5).abs() < 1e-15 && (p.beta - 1.0).abs() < 1e-15);
    }

    /// The error coefficients are the leading local error of one step: start from the exact
    /// solution of q̈ = −q (and ẇ = −w for the first-order block) with the averaged variable on
    /// its smooth expansion, take one step of h = 1e-3 and compare with the exact values.
    #[test]
    fn error_coefficients_are_the_local_error_of_one_step() {
        let cases = [
            GenAlphaParams::chung_hulbert(0.0),
            GenAlphaParams::chung_hulbert(0.5),
            GenAlphaParams::chung_hulbert(0.8),
            GenAlphaParams::chung_hulbert(1.0),
            GenAlphaParams::hht(0.7),
            GenAlphaParams::newmark(0.25, 0.5),
            GenAlphaParams::newmark(0.3025, 0.6),
        ];
        let (t0, h) = (0.3_f64, 1e-3_f64);
        for p in cases {
            let ec = ErrorCoefficients::of(&p);
            let kappa = |am: f64, af: f64| 0.5 * (1.0 - af) - (1.0 - am) * (am - af + 0.5);
            // second-order block: q = cos t, with one scalar q and no w
            let scheme = Scheme { p, n2: 1 };
            let (q, v, qdd, q3, q4) = (t0.cos(), -t0.sin(), -t0.cos(), t0.sin(), t0.cos());
            let d = p.alpha_m - p.alpha_f;
            let a0 = qdd + d * h * q3 + kappa(p.alpha_m, p.alpha_f) * h * h * q4;
            let pt = Point {
                t: t0,
                y: vec![q, v],
                rate: vec![qdd],
                avg: vec![a0],
            };
            let (mut y1, mut avg1) = (vec![0.0; 2], vec![0.0; 1]);
            // q_{n+1} is affine in x = q̈_{n+1}; solve x = −q_{n+1}(x)
            scheme.update(&pt, h, &[0.0], &mut y1, &mut avg1);
            let q_at0 = y1[0];
            scheme.update(&pt, h, &[1.0], &mut y1, &mut avg1);
            let x = -q_at0 / (1.0 + (y1[0] - q_at0));
            scheme.update(&pt, h, &[x], &mut y1, &mut avg1);
            let t1 = t0 + h;
            let (eq, ev) = (y1[0] - t1.cos(), y1[1] + t1.sin());
            let (pq, pv) = (
                ec.q3 * h.powi(3) * q3,
                ec.v2 * h * h * q3 + ec.v3 * h.powi(3) * q4,
            );
            // the next terms are O(h) smaller
            assert!(
                (eq - pq).abs() <= 2e-2 * pq.abs() + 1e-2 * h.powi(3),
                "{p:?}: q error {eq:e}, predicted {pq:e}"
            );
            assert!(
                (ev - pv).abs() <= 2e-2 * pv.abs() + 1e-2 * h.powi(3),
                "{p:?}: v error {ev:e}, predicted {pv:e}"
            );

            // first-order block: w = e^(−t), ẇ = −w, with n2 = 0
            let scheme = Scheme { p, n2: 0 };
            let w0 = (-t0).exp();
            let (wd, w2d, w3d) = (-w0, w0, -w0);
            let d1 = p.alpha_m1 - p.alpha_f1;
            let b0 = wd + d1 * h * w2d + kappa(p.alpha_m1, p.alpha_f1) * h * h * w3d;
            let pt = Point {
                t: t0,
                y: vec![w0],
                rate: vec![wd],
                avg: vec![b0],
            };
            let (mut y1, mut avg1) = (vec![0.0; 1], vec![0.0; 1]);
            scheme.update(&pt, h, &[0.0], &mut y1, &mut avg1);
            let w_at0 = y1[0];
            scheme.update(&pt, h, &[1.0], &mut y1, &mut avg1);
            let z = -w_at0 / (1.0 + (y1[0] - w_at0));
            scheme.update(&pt, h, &[z], &mut y1, &mut avg1);
            let ew = y1[0] - (-(t0 + h)).exp();
            let pw = ec.w2 * h * h * w2d + ec.w3 * h.powi(3) * w3d;
            assert!(
                (ew - pw).abs() <= 2e-2 * pw.abs() + 1e-2 * h.powi(3),
                "{p:?}: w error {ew:e}, predicted {pw:e}"
            );
        }
        // ρ∞ = 0.8: the generalized-α q coefficient is 1/12 + δ²/4, not Zienkiewicz–Xie's β − 1/6
        let p = GenAlphaParams::chung_hulbert(0.8);
        let ec = ErrorCoefficients::of(&p);
        let d = p.alpha_m - p.alpha_f;
        assert!((ec.q3 - (1.0 / 12.0 + d * d / 4.0)).abs() < 1e-15);
        assert!((p.beta - 1.0 / 6.0 - ec.q3) > 0.05);
    }

    /// The amplification matrix of one step on q̈ = −ω² q has spectral radius ρ∞ as ωh → ∞
    /// (the defining property in Chung & Hulbert 1993, §2), here at ωh = 1e6 (a triple eigenvalue at ρ∞ = 0 moves by (ωh)^(−2/3) ≈ 1e-4).
    #[test]
    fn chung_hulbert_1993_spectral_radius_at_infinity() {
        for &rho in &[0.0, 0.3, 0.6, 0.8, 1.0] {
            let p = GenAlphaParams::chung_hulbert(rho);
            let omega_h: f64 = 1e6;
            // One step with h = 1, ω = ωh, applied to the three basis vectors of (q, v, a):
            // the columns of the amplification matrix, from the update formulas solved
            // exactly for the linear case x = −ω² q_{n+1}.
            let w2 = omega_h * omega_h;
            let step = |q: f64, v: f64, a: f64| {
                let qdd = -w2 * q;
                // q1 = Q + β c_a x, x = −ω² q1, with Q the explicit part.
                let ca = (1.0 - p.alpha_f) / (1.0 - p.alpha_m);
                let a_expl = (p.alpha_f * qdd - p.alpha_m * a) / (1.0 - p.alpha_m);
                let q_expl = q + v + (0.5 - p.beta) * a + p.beta * a_expl;
                let x = -w2 * q_expl / (1.0 + w2 * p.beta * ca);
                let a1 = a_expl + ca * x;
                let q1 = q_expl + p.beta * ca * x;
                let v1 = v + (1.0 - p.gamma) * a + p.gamma * a1;
                (q1, v1, a1)
            };
            let cols = [
                step(1.0, 0.0, 0.0),
                step(0.0, 1.0, 0.0),
                step(0.0, 0.0, 1.0),
            ];
            let a = nalgebra::Matrix3::new(
                cols[0].0, cols[1].0, cols[2].0, cols[0].1, cols[1].1, cols[2].1, cols[0].2,
                cols[1].2, cols[2].2,
            );
            // The q̈_n = −ω² q_n coupling is exact only for consistent states, so use the
            // eigenvalues of the map restricted as built (q, v, a independent).
            let eig = a.complex_eigenvalues();
            let radius = eig.iter().map(|z| z.norm()).fold(0.0, f64::max);
            assert!(
                (radius - rho).abs() < 1e-3,
                "ρ∞ = {rho}: spectral radius {radius}"
            );
        }
    }
}
