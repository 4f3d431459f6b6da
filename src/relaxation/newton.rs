//! Damped Newton iteration on the collocation equations.
//!
//! Each step solves the block-banded linear system exactly and backtracks
//! (Armijo, on φ = ½‖r‖²) until the residual decreases, so that a poor start
//! (large boundary velocities, the long branch) still converges. It stops
//! when ‖r‖∞ ≤ tolerance after a small correction.

use super::block_banded::BlockBandedSolver;
use super::collocation::Collocation;
use super::dense::DenseSolver;
use super::ode::Ode;

/// Which linear solver a Newton step uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinearSolver {
    /// O(M·N³) block elimination (always, except the benchmark's reference).
    BlockBanded,
    /// O((MN)³) dense Gaussian elimination, the paper's section 6.
    Dense,
}

/// How Newton ended without converging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FailureReason {
    /// The iteration limit was reached.
    MaxIterations,
    /// The line search found no decrease, or the linear system was singular.
    Stalled,
    /// The iterate left the chart of (7) and could not be pulled back.
    Chart,
}

/// Outcome figures of one Newton solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NewtonReport {
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
    /// `None` on success.
    pub(crate) failure: Option<FailureReason>,
}

/// A correction below this (max-norm) counts as small.
const SMALL_CORRECTION: f64 = 1e-4;
/// Smallest line-search step before the iteration counts as stalled.
const MIN_STEP: f64 = 1.0 / 4096.0;

/// Runs damped Newton from `y` (M × N, boundary components already set),
/// leaving the last accepted iterate in `y` and its residual state in `colloc`.
pub(crate) fn newton(
    ode: &Ode,
    colloc: &mut Collocation,
    solver: LinearSolver,
    y: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> NewtonReport {
    let n = colloc.n;
    let m = colloc.mesh_len();
    let mut banded = None;
    let mut dense = None;
    match solver {
        LinearSolver::BlockBanded => banded = Some(BlockBandedSolver::new(n, m)),
        LinearSolver::Dense => dense = Some(DenseSolver::new(n, m)),
    }
    let mut dy = vec![0.0; y.len()];
    let mut trial = vec![0.0; y.len()];
    let Some(mut norms) = colloc.evaluate(ode, y, true, banded.as_mut()) else {
        return NewtonReport {
            iterations: 0,
            residual: f64::INFINITY,
            failure: Some(FailureReason::Chart),
        };
    };
    let mut last_correction = f64::INFINITY;
    let mut iterations = 0;
    loop {
        if norms.max <= tolerance && (last_correction <= SMALL_CORRECTION || iterations == 0) {
            return NewtonReport {
                iterations,
                residual: norms.max,
                failure: None,
            };
        }
        if iterations >= max_iterations {
            return NewtonReport {
                iterations,
                residual: norms.max,
                failure: Some(FailureReason::MaxIterations),
            };
        }
        iterations += 1;
        let ok = match (&mut banded, &mut dense) {
            // The forward sweep ran inside `evaluate`.
            (Some(s), _) => s.finish(&mut dy),
            (_, Some(s)) => s.solve(&colloc.a, &colloc.b, &colloc.r, &mut dy),
            _ => false,
        };
        if !ok {
            return NewtonReport {
                iterations,
                residual: norms.max,
                failure: Some(FailureReason::Stalled),
            };
        }
        // As fold(f64::max) (NaN skipped), without the libm call that max is in wasm.
        let correction = dy
            .iter()
            .fold(0.0_f64, |acc, v| if v.abs() > acc { v.abs() } else { acc });
        let phi = 0.5 * norms.sum_sq;
        let mut lambda = 1.0;
        let mut left_chart = false;
        loop {
            for ((t, yi), di) in trial.iter_mut().zip(y.iter()).zip(dy.iter()) {
                *t = yi + lambda * di;
            }
            // Residual only: the Jacobian is needed only if Newton goes on.
            match colloc.evaluate(ode, &trial, false, None) {
                Some(new)
                    if 0.5 * new.sum_sq <= (1.0 - 1e-4 * lambda) * phi || new.max <= tolerance =>
                {
                    norms = new;
                    break;
                }
                Some(_) => {}
                None => left_chart = true,
            }
            lambda *= 0.5;
            if lambda < MIN_STEP {
                // Restore the residual state of the last accepted iterate.
                let _ = colloc.evaluate(ode, y, false, None);
                return NewtonReport {
                    iterations,
                    residual: norms.max,
                    failure: Some(if left_chart {
                        FailureReason::Chart
                    } else {
                        FailureReason::Stalled
                    }),
                };
            }
        }
        y.swap_with_slice(&mut trial);
        last_correction = lambda * correction;
        let done = norms.max <= tolerance && last_correction <= SMALL_CORRECTION;
        if !done && iterations < max_iterations {
            match colloc.evaluate(ode, y, true, banded.as_mut()) {
                Some(n) => norms = n,
                None => {
                    return NewtonReport {
                        iterations,
                        residual: norms.max,
                        failure: Some(FailureReason::Chart),
                    }
                }
            }
        }
    }
}
