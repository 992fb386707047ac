//! diffsol 0.19 adapter: BDF, ESDIRK34 and TR-BDF2 with faer sparse LU on OUR Jacobian.
//!
//! The [`OdeSystem`] is wrapped in diffsol's operator traits by hand (`OdeEquations`, a
//! `NonLinearOpJacobian` right-hand side): `jacobian_sparsity` returns our CSC pattern and
//! `jacobian_inplace` writes our Jacobian values straight into diffsol's matrix, so diffsol
//! never probes the pattern with NaNs (which misses entries behind branches). The solver is
//! driven with `step()` to a stop time at the last output, and outputs come from
//! `interpolate_inplace` at the requested times; `solve()` (which keeps every step) is never
//! used. diffsol's step limit is raised to [`Settings::max_steps`] and its minimum step set from
//! [`Settings::min_step`].
//!
//! Not done here: [`Settings::max_step`] (diffsol 0.19 has no maximum step size; it is ignored
//! by these three methods), mass matrices, roots.

use std::cell::RefCell;

use diffsol::error::{DiffsolError, OdeSolverError};
use diffsol::{
    ConstantOp, FaerContext, FaerSparseLU, FaerSparseMat, FaerVec, Matrix, NonLinearOp,
    NonLinearOpJacobian, OdeBuilder, OdeEquations, OdeEquationsRef, OdeSolverMethod,
    OdeSolverStopReason, Op, ParameterisedOp, UnitCallable, Vector, VectorCommon,
};
use faer::sparse::SymbolicSparseColMat;

use crate::driver::{self, NonFiniteRecord, Outputs};
use crate::{Failure, FailureKind, Method, OdeSystem, Settings, SparsityPattern, Stats};

type M = FaerSparseMat<f64>;
type V = FaerVec<f64>;
type C = FaerContext;
type LS = FaerSparseLU<f64>;

/// Mutable part of the wrapped system, behind a `RefCell` because diffsol's operators take
/// `&self`.
struct Shared<'s, S: ?Sized> {
    sys: &'s mut S,
    rhs_evaluations: usize,
    jacobian_evaluations: usize,
    /// Scratch Jacobian values (Jacobian–vector products, pattern mismatch fallback).
    jac_values: Vec<f64>,
    nonfinite: NonFiniteRecord,
}

/// An [`OdeSystem`] seen as diffsol `OdeEquations`.
struct Equations<'s, S: ?Sized> {
    shared: RefCell<Shared<'s, S>>,
    pattern: SparsityPattern,
    sparsity: SymbolicSparseColMat<usize>,
    y0: Vec<f64>,
    ctx: C,
}

struct Rhs<'a, 's, S: ?Sized> {
    eqn: &'a Equations<'s, S>,
}

struct Init<'a, 's, S: ?Sized> {
    eqn: &'a Equations<'s, S>,
}

macro_rules! impl_op {
    ($name:ident) => {
        impl<S: OdeSystem + ?Sized> Op for $name<'_, '_, S> {
            type T = f64;
            type V = V;
            type M = M;
            type C = C;
            fn context(&self) -> &C {
                &self.eqn.ctx
            }
            fn nstates(&self) -> usize {
                self.eqn.pattern.n
            }
            fn nout(&self) -> usize {
                self.eqn.pattern.n
            }
            fn nparams(&self) -> usize {
                0
            }
        }
    };
}
impl_op!(Rhs);
impl_op!(Init);

impl<S: OdeSystem + ?Sized> Op for Equations<'_, S> {
    type T = f64;
    type V = V;
    type M = M;
    type C = C;
    fn context(&self) -> &C {
        &self.ctx
    }
    fn nstates(&self) -> usize {
        self.pattern.n
    }
    fn nout(&self) -> usize {
        self.pattern.n
    }
    fn nparams(&self) -> usize {
        0
    }
}

fn as_slice(v: &V) -> &[f64] {
    v.inner().col_as_slice(0)
}

fn as_mut_slice(v: &mut V) -> &mut [f64] {
    v.inner_mut().col_as_slice_mut(0)
}

impl<S: OdeSystem + ?Sized> NonLinearOp for Rhs<'_, '_, S> {
    fn call_inplace(&self, x: &V, t: f64, y: &mut V) {
        let mut sh = self.eqn.shared.borrow_mut();
        let (xs, ys) = (as_slice(x), as_mut_slice(y));
        sh.sys.rhs(t, xs, ys);
        sh.rhs_evaluations += 1;
        sh.nonfinite.check(t, xs, ys);
    }
}

impl<S: OdeSystem + ?Sized> NonLinearOpJacobian for Rhs<'_, '_, S> {
    fn jac_mul_inplace(&self, x: &V, t: f64, v: &V, y: &mut V) {
        let mut guard = self.eqn.shared.borrow_mut();
        let sh = &mut *guard;
        let p = &self.eqn.pattern;
        sh.jac_values.resize(p.nnz(), 0.0);
        sh.sys.jacobian(t, as_slice(x), &mut sh.jac_values);
        sh.jacobian_evaluations += 1;
        let (vs, ys) = (as_slice(v), as_mut_slice(y));
        ys.fill(0.0);
        for (j, &vj) in vs.iter().enumerate() {
            for k in p.col_ptr[j]..p.col_ptr[j + 1] {
                ys[p.row_idx[k]] += sh.jac_values[k] * vj;
            }
        }
    }

    fn jacobian_sparsity(&self) -> Option<SymbolicSparseColMat<usize>> {
        Some(self.eqn.sparsity.clone())
    }

    fn jacobian_inplace(&self, x: &V, t: f64, y: &mut M) {
        let mut guard = self.eqn.shared.borrow_mut();
        let sh = &mut *guard;
        let p = &self.eqn.pattern;
        sh.jacobian_evaluations += 1;
        let same_pattern = y.sparsity().is_some_and(|s| {
            s.col_ptr() == p.col_ptr.as_slice() && s.row_idx() == p.row_idx.as_slice()
        });
        let mat = &mut y.inner_mut()[0];
        if same_pattern {
            // diffsol built this matrix from our pattern: write the values in place.
            sh.sys.jacobian(t, as_slice(x), mat.val_mut());
            sh.nonfinite.check_jacobian(t, p, mat.val());
        } else {
            // Defensive path: scatter into whatever pattern diffsol chose.
            sh.jac_values.resize(p.nnz(), 0.0);
            sh.sys.jacobian(t, as_slice(x), &mut sh.jac_values);
            sh.nonfinite.check_jacobian(t, p, &sh.jac_values);
            let (col_ptr, row_idx) = (
                mat.symbolic().col_ptr().to_vec(),
                mat.symbolic().row_idx().to_vec(),
            );
            let vals = mat.val_mut();
            vals.fill(0.0);
            for j in 0..p.n {
                for k in p.col_ptr[j]..p.col_ptr[j + 1] {
                    let rows = &row_idx[col_ptr[j]..col_ptr[j + 1]];
                    if let Ok(pos) = rows.binary_search(&p.row_idx[k]) {
                        vals[col_ptr[j] + pos] = sh.jac_values[k];
                    }
                }
            }
        }
    }
}

impl<S: OdeSystem + ?Sized> ConstantOp for Init<'_, '_, S> {
    fn call_inplace(&self, _t: f64, y: &mut V) {
        as_mut_slice(y).copy_from_slice(&self.eqn.y0);
    }
}

impl<'a, 's, S: OdeSystem + ?Sized> OdeEquationsRef<'a> for Equations<'s, S> {
    type Mass = ParameterisedOp<'a, UnitCallable<M>>;
    type Rhs = Rhs<'a, 's, S>;
    type Root = ParameterisedOp<'a, UnitCallable<M>>;
    type Init = Init<'a, 's, S>;
    type Out = ParameterisedOp<'a, UnitCallable<M>>;
    type Reset = ParameterisedOp<'a, UnitCallable<M>>;
}

impl<'s, S: OdeSystem + ?Sized> OdeEquations for Equations<'s, S> {
    fn rhs(&self) -> Rhs<'_, 's, S> {
        Rhs { eqn: self }
    }
    fn mass(&self) -> Option<ParameterisedOp<'_, UnitCallable<M>>> {
        None
    }
    fn init(&self) -> Init<'_, 's, S> {
        Init { eqn: self }
    }
    fn set_params(&mut self, _p: &V) {}
    fn get_params(&self, _p: &mut V) {}
}

/// Map a diffsol error to our failure kinds.
fn failure_kind(e: &DiffsolError) -> FailureKind {
    match e {
        DiffsolError::OdeSolverError(OdeSolverError::TooManyTimesteps { .. }) => {
            FailureKind::TooManySteps
        }
        DiffsolError::OdeSolverError(
            OdeSolverError::StepSizeTooSmall { .. }
            | OdeSolverError::TooManyErrorTestFailures { .. }
            | OdeSolverError::TooManyNonlinearSolverFailures { .. },
        ) => FailureKind::StepSizeCollapse,
        other => FailureKind::Solver(other.to_string()),
    }
}

/// Keep diffsol's own message as the detail of a step-size collapse (it says which limit
/// was hit: step too small, error-test failures, Newton failures).
fn with_detail(mut f: Failure, e: &DiffsolError) -> Failure {
    if f.kind == FailureKind::StepSizeCollapse {
        f.detail = Some(format!("diffsol: {e}"));
    }
    f
}

pub(crate) fn integrate<S: OdeSystem + ?Sized>(
    sys: &mut S,
    method: Method,
    t0: f64,
    y0: &[f64],
    out: &mut Outputs<'_>,
    settings: &Settings,
) -> Result<Stats, Failure> {
    let pattern = sys.jacobian_pattern().clone();
    let sparsity = SymbolicSparseColMat::new_checked(
        pattern.n,
        pattern.n,
        pattern.col_ptr.clone(),
        None,
        pattern.row_idx.clone(),
    );
    let eqn = Equations {
        shared: RefCell::new(Shared {
            sys,
            rhs_evaluations: 0,
            jacobian_evaluations: 0,
            jac_values: Vec::new(),
            nonfinite: NonFiniteRecord::default(),
        }),
        pattern,
        sparsity,
        y0: y0.to_vec(),
        ctx: C::default(),
    };
    let fail_early = |e: &DiffsolError| {
        driver::failure(
            t0,
            y0,
            FailureKind::Solver(e.to_string()),
            Stats::default(),
            None,
        )
    };
    let mut builder = OdeBuilder::<M>::new()
        .t0(t0)
        .rtol(settings.rtol)
        .atol([settings.atol]);
    if let Some(h0) = settings.initial_step {
        builder = builder.h0(h0);
    }
    let mut problem = builder.build_from_eqn(eqn).map_err(|e| fail_early(&e))?;
    problem.ode_options.max_number_timesteps = settings.max_steps;
    // diffsol's own minimum step is one absolute number for the whole run; the minimum
    // relative to t (`driver::min_step_at`) is checked on diffsol's next step in `drive`.
    problem.ode_options.min_timestep = settings.min_step.max(f64::EPSILON);

    // Deliver outputs at t0 before any stepping.
    let t_end = out.t_end();
    if let Err(reason) = out.deliver(t0, y0, |_, _| unreachable!("only t0 itself")) {
        return Err(driver::failure(
            t0,
            y0,
            FailureKind::Stopped(reason),
            Stats::default(),
            None,
        ));
    }
    if out.all_delivered() {
        return Ok(Stats::default());
    }
    let start_failure = |problem: &diffsol::OdeSolverProblem<Equations<'_, S>>,
                         e: &DiffsolError| {
        let mut sh = problem.eqn.shared.borrow_mut();
        let kind = if sh.nonfinite.seen.is_some() {
            FailureKind::NonFinite
        } else {
            failure_kind(e)
        };
        let stats = Stats {
            rhs_evaluations: sh.rhs_evaluations,
            jacobian_evaluations: sh.jacobian_evaluations,
            ..Stats::default()
        };
        with_detail(
            driver::failure(t0, y0, kind, stats, sh.nonfinite.seen.take()),
            e,
        )
    };
    match method {
        Method::Bdf => {
            let solver = problem
                .bdf::<LS>()
                .map_err(|e| start_failure(&problem, &e))?;
            drive(solver, t_end, out, settings)
        }
        Method::Esdirk34 => {
            let solver = problem
                .esdirk34::<LS>()
                .map_err(|e| start_failure(&problem, &e))?;
            drive(solver, t_end, out, settings)
        }
        Method::TrBdf2 => {
            let solver = problem
                .tr_bdf2::<LS>()
                .map_err(|e| start_failure(&problem, &e))?;
            drive(solver, t_end, out, settings)
        }
        _ => unreachable!("not a diffsol method"),
    }
}

/// Step a diffsol solver to `t_end`, delivering outputs by interpolation.
fn drive<'a, 's: 'a, S, Sol>(
    mut solver: Sol,
    t_end: f64,
    out: &mut Outputs<'_>,
    settings: &Settings,
) -> Result<Stats, Failure>
where
    S: OdeSystem + ?Sized + 's,
    Sol: OdeSolverMethod<'a, Equations<'s, S>>,
{
    let eqn = &solver.problem().eqn;
    let stats_of = |solver: &Sol| {
        let ds = solver.get_statistics();
        let sh = eqn.shared.borrow();
        Stats {
            steps: ds.number_of_steps,
            rejected_steps: ds.number_of_error_test_failures + ds.number_of_nonlinear_solver_fails,
            rhs_evaluations: sh.rhs_evaluations,
            jacobian_evaluations: sh.jacobian_evaluations,
            factorisations: ds.number_of_linear_solver_setups,
            wall_time_s: 0.0,
        }
    };
    let fail = |solver: &Sol, kind: FailureKind| {
        let st = solver.state();
        let seen = eqn.shared.borrow_mut().nonfinite.seen.take();
        driver::failure(st.t, as_slice(st.y), kind, stats_of(solver), seen)
    };
    if let Err(e) = solver.set_stop_time(t_end) {
        return Err(fail(&solver, FailureKind::Solver(e.to_string())));
    }
    let mut interp = V::zeros(eqn.pattern.n, eqn.ctx);
    let mut y = vec![0.0; eqn.pattern.n];
    loop {
        let reason = match solver.step() {
            Ok(r) => r,
            Err(e) => {
                let kind = if eqn.shared.borrow().nonfinite.seen.is_some() {
                    FailureKind::NonFinite
                } else {
                    failure_kind(&e)
                };
                return Err(with_detail(fail(&solver, kind), &e));
            }
        };
        // At the stop time the state is at t_end; use t_end itself so the last output is
        // delivered even if diffsol's time differs from it in the last bit.
        let t = if matches!(reason, OdeSolverStopReason::TstopReached) {
            t_end
        } else {
            solver.state().t
        };
        y.copy_from_slice(as_slice(solver.state().y));
        if !y.iter().all(|v| v.is_finite()) {
            let mut sh = eqn.shared.borrow_mut();
            if sh.nonfinite.seen.is_none() {
                sh.nonfinite.seen = Some((t, driver::nonfinite_components(&y, &[])));
            }
            drop(sh);
            return Err(fail(&solver, FailureKind::NonFinite));
        }
        eqn.shared.borrow_mut().nonfinite.clear();
        let mut interp_err = None;
        let delivered = out.deliver(t, &y, |ti, buf| {
            match solver.interpolate_inplace(ti, &mut interp) {
                Ok(()) => buf.copy_from_slice(as_slice(&interp)),
                Err(e) => {
                    buf.fill(f64::NAN);
                    interp_err.get_or_insert(e);
                }
            }
        });
        if let Some(e) = interp_err {
            return Err(fail(&solver, FailureKind::Solver(e.to_string())));
        }
        if let Err(reason) = delivered {
            return Err(fail(&solver, FailureKind::Stopped(reason)));
        }
        let control = eqn.shared.borrow_mut().sys.check_step(t, &y);
        if let crate::Control::Stop(reason) = control {
            return Err(fail(&solver, FailureKind::Stopped(reason)));
        }
        if matches!(reason, OdeSolverStopReason::TstopReached) || out.all_delivered() {
            return Ok(stats_of(&solver));
        }
        // The next step diffsol plans, against the minimum relative to t (diffsol's own
        // minimum is absolute, and far from t = 0 a step below the float spacing of t would
        // leave t unchanged).
        let (t_now, h_next) = (solver.state().t, solver.state().h.abs());
        let h_min = driver::min_step_at(settings, t_now);
        if h_next < h_min {
            let stats = stats_of(&solver);
            let st = solver.state();
            let why = "diffsol's next step";
            return Err(driver::collapse(
                st.t,
                as_slice(st.y),
                stats,
                why,
                h_next,
                h_min,
                None,
            ));
        }
    }
}
