//! Fourth-order Lobatto IIIA collocation (Hermite–Simpson), the scheme of
//! scipy's `solve_bvp`, applied to (22) on a mesh t₀ = 0 < … < t_{M−1} = 1.
//!
//! Per interval k, with h = t_{k+1} − t_k and f_k = f(y_k):
//!
//! y_m = (y_k + y_{k+1})/2 + h/8 (f_k − f_{k+1}),
//! r_k = y_{k+1} − y_k − h/6 (f_k + 4 f(y_m) + f_{k+1}) = 0.
//!
//! The exact Jacobian blocks follow by the chain rule through y_m:
//! ∂r_k/∂y_k = −I − h/6 J_k − h/3 J_m − h²/12 J_m J_k,
//! ∂r_k/∂y_{k+1} = I − h/6 J_{k+1} − h/3 J_m + h²/12 J_m J_{k+1}.

use super::block_banded::BlockBandedSolver;
use super::ode::Ode;

/// Workspace of one mesh: node derivatives, midpoint stages, residuals and
/// Jacobian blocks, allocated once per mesh and reused by every Newton iteration.
#[derive(Debug, Clone)]
pub(crate) struct Collocation {
    pub(crate) n: usize,
    pub(crate) t: Vec<f64>,
    /// f(y_k), M × N.
    pub(crate) f: Vec<f64>,
    /// J(y_k) and J(y_{k+1}) of the interval being assembled (N × N each):
    /// the sweep keeps only these, so memory stays O(M·N²) in a, b alone.
    jac: Vec<f64>,
    jac_next: Vec<f64>,
    /// Midpoint stages y_m, (M − 1) × N.
    pub(crate) ym: Vec<f64>,
    fm: Vec<f64>,
    /// J(y_m) of the interval being assembled.
    jm: Vec<f64>,
    /// Residuals r_k, (M − 1) × N.
    pub(crate) r: Vec<f64>,
    /// ∂r_k/∂y_k, (M − 1) × N × N, row-major, when the blocks are stored
    /// (dense reference solver); otherwise one N × N block, handed to the
    /// block-banded solver as soon as it is assembled.
    pub(crate) a: Vec<f64>,
    /// ∂r_k/∂y_{k+1}, laid out as `a`.
    pub(crate) b: Vec<f64>,
    store_blocks: bool,
}

/// Norms of the residual vector.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ResidualNorms {
    pub(crate) max: f64,
    pub(crate) sum_sq: f64,
}

impl Collocation {
    /// Workspace for the mesh `t`; `store_blocks` keeps every Jacobian block
    /// (for the dense solver) instead of streaming them to the banded one.
    pub(crate) fn new(n: usize, t: Vec<f64>, store_blocks: bool) -> Self {
        let m = t.len();
        let intervals = m.saturating_sub(1);
        let blocks = if store_blocks { intervals } else { 1 };
        Collocation {
            n,
            t,
            f: vec![0.0; m * n],
            jac: vec![0.0; n * n],
            jac_next: vec![0.0; n * n],
            ym: vec![0.0; intervals * n],
            fm: vec![0.0; intervals * n],
            jm: vec![0.0; n * n],
            r: vec![0.0; intervals * n],
            a: vec![0.0; blocks * n * n],
            b: vec![0.0; blocks * n * n],
            store_blocks,
        }
    }

    pub(crate) fn mesh_len(&self) -> usize {
        self.t.len()
    }

    /// Residuals at `y` (M × N); with `jacobian`, also the blocks a, b,
    /// stored or, with `solver`, eliminated interval by interval as they are
    /// assembled (then `solver.finish` gives the Newton step).
    /// `None` when some node or stage leaves the chart.
    pub(crate) fn evaluate(
        &mut self,
        ode: &Ode,
        y: &[f64],
        jacobian: bool,
        solver: Option<&mut BlockBandedSolver>,
    ) -> Option<ResidualNorms> {
        match self.n {
            6 => self.evaluate_n::<6>(ode, y, jacobian, solver),
            12 => self.evaluate_n::<12>(ode, y, jacobian, solver),
            _ => None,
        }
    }

    /// [`Self::evaluate`] for a compile-time N, so the small dense loops unroll.
    fn evaluate_n<const N: usize>(
        &mut self,
        ode: &Ode,
        y: &[f64],
        jacobian: bool,
        mut solver: Option<&mut BlockBandedSolver>,
    ) -> Option<ResidualNorms> {
        let n = N;
        let m = self.t.len();
        let nn = N * N;
        if m < 2 {
            return None;
        }
        if let Some(s) = solver.as_deref_mut() {
            s.begin();
        }
        if !ode.eval(
            &y[..n],
            &mut self.f[..n],
            jacobian.then_some(&mut self.jac[..]),
        ) {
            return None;
        }
        let mut norms = ResidualNorms {
            max: 0.0,
            sum_sq: 0.0,
        };
        for k in 0..m - 1 {
            // Node k + 1 first: y_m needs f_{k+1}.
            let (f_done, f_rest) = self.f.split_at_mut((k + 1) * n);
            if !ode.eval(
                &y[(k + 1) * n..(k + 2) * n],
                &mut f_rest[..n],
                jacobian.then_some(&mut self.jac_next[..]),
            ) {
                return None;
            }
            let h = self.t[k + 1] - self.t[k];
            let (y0, y1) = (&y[k * n..(k + 1) * n], &y[(k + 1) * n..(k + 2) * n]);
            let (f0, f1) = (&f_done[k * n..(k + 1) * n], &f_rest[..n]);
            let ym = &mut self.ym[k * n..(k + 1) * n];
            for i in 0..N {
                ym[i] = 0.5 * (y0[i] + y1[i]) + 0.125 * h * (f0[i] - f1[i]);
            }
            let fm = &mut self.fm[k * n..(k + 1) * n];
            if !ode.eval(ym, fm, jacobian.then_some(&mut self.jm[..])) {
                return None;
            }
            let r = &mut self.r[k * n..(k + 1) * n];
            for i in 0..N {
                let v = y1[i] - y0[i] - h / 6.0 * (f0[i] + 4.0 * fm[i] + f1[i]);
                r[i] = v;
                // Not f64::max, which is a libm call in wasm; the same result
                // here (a NaN is skipped, as by max, and caught by sum_sq).
                if v.abs() > norms.max {
                    norms.max = v.abs();
                }
                norms.sum_sq += v * v;
            }
            if jacobian {
                let jk = &self.jac[..nn];
                let jk1 = &self.jac_next[..nn];
                let jmk = &self.jm[..nn];
                let base = if self.store_blocks { k * nn } else { 0 };
                let a = &mut self.a[base..base + nn];
                let b = &mut self.b[base..base + nn];
                let c1 = h / 6.0;
                let c2 = h / 3.0;
                let c3 = h * h / 12.0;
                for i in 0..N {
                    // Row i of J_m J_k and J_m J_{k+1}; J is sparse (Euler's
                    // equation and the chain ω → ω̇ → ω̈ have zero blocks), so
                    // skip its zero entries.
                    let mut pa = [0.0; N];
                    let mut pb = [0.0; N];
                    for l in 0..N {
                        let jml = jmk[i * N + l];
                        if jml != 0.0 {
                            let (rk, rk1) = (&jk[l * N..l * N + N], &jk1[l * N..l * N + N]);
                            for j in 0..N {
                                pa[j] += jml * rk[j];
                                pb[j] += jml * rk1[j];
                            }
                        }
                    }
                    for j in 0..N {
                        let idx = i * N + j;
                        let eye = if i == j { 1.0 } else { 0.0 };
                        a[idx] = -eye - c1 * jk[idx] - c2 * jmk[idx] - c3 * pa[j];
                        b[idx] = eye - c1 * jk1[idx] - c2 * jmk[idx] + c3 * pb[j];
                    }
                }
                if let Some(s) = solver.as_deref_mut() {
                    s.eliminate(k, a, b, r);
                }
                std::mem::swap(&mut self.jac, &mut self.jac_next);
            }
        }
        if norms.max.is_finite() {
            Some(norms)
        } else {
            None
        }
    }
}
