//! The Newton system of the collocation, solved by block elimination in
//! O(M·N³) (the staircase of Numerical Recipes' `solvde`).
//!
//! The boundary conditions fix the first p = N/2 components of y at both ends,
//! so the unknowns are the last p components at nodes 0 and M − 1 and all N
//! components in between. Interval k contributes N equations in (Δy_k, Δy_{k+1}).
//! Sweeping k = 0, 1, …: the p equations left over from the previous interval
//! (in Δy_k only) are stacked on the N new ones; Gaussian elimination with
//! partial pivoting over these rows removes Δy_k, leaving N pivot rows (kept
//! for back substitution) and again p rows in Δy_{k+1} only. This is banded
//! Gaussian elimination with partial pivoting, ordered by blocks.

/// Preallocated workspace for one mesh.
#[derive(Debug, Clone)]
pub(crate) struct BlockBandedSolver {
    n: usize,
    p: usize,
    m: usize,
    /// Per interval k, at k·N·(2N + 1): its w_k pivot rows (row stride 2N + 1),
    /// then N − w_k rows that are never read. Appended by each forward sweep in
    /// interval order and cleared by [`BlockBandedSolver::begin`], so that the
    /// allocation (N·(2N + 1) numbers per interval: 24 MB at mesh 10,000) is
    /// never zero-filled: in wasm that fill cost 4% of a mesh-10,000 solve.
    store: Vec<f64>,
    /// The rows being eliminated, (N + p) × (2N + 1).
    work: Vec<f64>,
    carry: Vec<f64>,
    x: Vec<f64>,
    /// A zero pivot met in the current forward sweep.
    singular: bool,
}

/// Unknowns of node k: the p free components at the ends, all N inside.
#[inline]
fn width(n: usize, p: usize, m: usize, k: usize) -> usize {
    if k == 0 || k + 1 == m {
        p
    } else {
        n
    }
}

/// First free component of y_k.
#[inline]
fn offset(p: usize, m: usize, k: usize) -> usize {
    if k == 0 || k + 1 == m {
        p
    } else {
        0
    }
}

/// The row stride of the elimination: N coefficients of Δy_k and of Δy_{k+1}, and the right-hand side.
#[inline]
fn stride_of(n: usize) -> usize {
    2 * n + 1
}

/// A pivot below this (relative to the row scale) counts as singular.
const SINGULAR: f64 = 1e-300;

impl BlockBandedSolver {
    pub(crate) fn new(n: usize, m: usize) -> Self {
        let stride = stride_of(n);
        let p = n / 2;
        BlockBandedSolver {
            n,
            p,
            m,
            store: Vec::with_capacity(m.saturating_sub(1) * n * stride),
            work: vec![0.0; (n + p) * stride],
            carry: vec![0.0; p * (n + 1)],
            x: vec![0.0; m * n],
            singular: false,
        }
    }

    /// Solves Σ blocks · Δy = −r for Δy (M × N, fixed components 0), with
    /// the blocks of all intervals given (a, b: (M − 1) × N × N; r: (M − 1) × N).
    /// `false` when the system is singular. (The Newton iteration streams the
    /// blocks instead; this entry point serves the tests.)
    #[cfg(test)]
    pub(crate) fn solve(&mut self, a: &[f64], b: &[f64], r: &[f64], dy: &mut [f64]) -> bool {
        let (n, m) = (self.n, self.m);
        let nn = n * n;
        self.begin();
        for k in 0..m.saturating_sub(1) {
            self.eliminate(
                k,
                &a[k * nn..(k + 1) * nn],
                &b[k * nn..(k + 1) * nn],
                &r[k * n..(k + 1) * n],
            );
        }
        self.finish(dy)
    }

    /// Starts a new system (the forward sweep goes k = 0, 1, …, M − 2).
    pub(crate) fn begin(&mut self) {
        self.singular = false;
        self.store.clear();
    }

    /// Forward elimination of interval k, given its blocks ∂r_k/∂y_k = a,
    /// ∂r_k/∂y_{k+1} = b (row-major N × N) and its residual r_k. The caller
    /// assembles and hands over one interval at a time, in order, so the
    /// blocks need not be stored (the collocation sweep feeds them directly).
    #[inline]
    pub(crate) fn eliminate(&mut self, k: usize, a: &[f64], b: &[f64], r: &[f64]) {
        match (self.n, self.p) {
            (6, 3) => self.eliminate_n::<6, 3>(k, a, b, r),
            (12, 6) => self.eliminate_n::<12, 6>(k, a, b, r),
            _ => self.singular = true,
        }
    }

    /// Solves the last node and back-substitutes into `dy` (M × N).
    /// `false` when the system was singular.
    pub(crate) fn finish(&mut self, dy: &mut [f64]) -> bool {
        match (self.n, self.p) {
            (6, 3) => self.finish_n::<6, 3>(dy),
            (12, 6) => self.finish_n::<12, 6>(dy),
            _ => false,
        }
    }

    fn eliminate_n<const N: usize, const P: usize>(
        &mut self,
        k: usize,
        a: &[f64],
        b: &[f64],
        r: &[f64],
    ) {
        let (n, p, m) = (N, P, self.m);
        if self.singular || k + 1 >= m {
            self.singular = true;
            return;
        }
        let stride = stride_of(n);
        let wc = width(n, p, m, k);
        let wn = width(n, p, m, k + 1);
        let (oc, on) = (offset(p, m, k), offset(p, m, k + 1));
        let cols = wc + wn + 1;
        let carry_rows = if k == 0 { 0 } else { p };
        let rows = carry_rows + n;
        let w = &mut self.work;
        // Carry rows: coefficients of Δy_k, zeros for Δy_{k+1}, right-hand side.
        for i in 0..carry_rows {
            let row = &mut w[i * stride..i * stride + cols];
            row[..wc].copy_from_slice(&self.carry[i * (n + 1)..i * (n + 1) + wc]);
            row[wc..wc + wn].fill(0.0);
            row[wc + wn] = self.carry[i * (n + 1) + wc];
        }
        for i in 0..n {
            let row = &mut w[(carry_rows + i) * stride..(carry_rows + i) * stride + cols];
            let ar = &a[i * n..(i + 1) * n];
            let br = &b[i * n..(i + 1) * n];
            row[..wc].copy_from_slice(&ar[oc..oc + wc]);
            row[wc..wc + wn].copy_from_slice(&br[on..on + wn]);
            row[wc + wn] = -r[i];
        }
        // Eliminate the wc columns of Δy_k.
        for j in 0..wc {
            let mut piv = j;
            let mut best = w[j * stride + j].abs();
            for i in j + 1..rows {
                let v = w[i * stride + j].abs();
                if v > best {
                    best = v;
                    piv = i;
                }
            }
            if best.is_nan() || best <= SINGULAR {
                self.singular = true;
                return;
            }
            if piv != j {
                for c in j..cols {
                    w.swap(j * stride + c, piv * stride + c);
                }
            }
            let inv = 1.0 / w[j * stride + j];
            // Row j against each row below it, as two disjoint slices (no
            // bounds checks in the update, which the compiler then vectorizes).
            let (upper, lower) = w.split_at_mut((j + 1) * stride);
            let pivot_row = &upper[j * stride + j + 1..j * stride + cols];
            for row in lower.chunks_exact_mut(stride).take(rows - j - 1) {
                let factor = row[j] * inv;
                if factor != 0.0 {
                    for (x, &v) in row[j + 1..cols].iter_mut().zip(pivot_row) {
                        *x -= factor * v;
                    }
                }
            }
        }
        if self.store.len() != k * n * stride {
            self.singular = true; // intervals out of order: a caller's bug, refused
            return;
        }
        self.store.extend_from_slice(&w[..n * stride]);
        // The p rows left form the next carry (columns of Δy_{k+1} and rhs).
        for i in 0..p {
            let src = (wc + i) * stride;
            let dst = i * (n + 1);
            self.carry[dst..dst + wn].copy_from_slice(&w[src + wc..src + wc + wn]);
            self.carry[dst + wn] = w[src + wc + wn];
        }
    }

    fn finish_n<const N: usize, const P: usize>(&mut self, dy: &mut [f64]) -> bool {
        let (n, p, m) = (N, P, self.m);
        let stride = stride_of(n);
        if self.singular || m < 2 || self.store.len() != (m - 1) * n * stride {
            return false;
        }
        // Last node: p × p system in the free components of Δy_{M−1}.
        let last = m - 1;
        let wl = width(n, p, m, last);
        let cs = n + 1;
        let c = &mut self.carry;
        for j in 0..wl {
            let mut piv = j;
            let mut best = c[j * cs + j].abs();
            for i in j + 1..wl {
                let v = c[i * cs + j].abs();
                if v > best {
                    best = v;
                    piv = i;
                }
            }
            if best.is_nan() || best <= SINGULAR {
                return false;
            }
            if piv != j {
                for col in j..=wl {
                    let (x1, x2) = (j * cs + col, piv * cs + col);
                    c.swap(x1, x2);
                }
                // The rhs sits at column wl.
            }
            let inv = 1.0 / c[j * cs + j];
            for i in j + 1..wl {
                let factor = c[i * cs + j] * inv;
                for col in j + 1..=wl {
                    c[i * cs + col] -= factor * c[j * cs + col];
                }
            }
        }
        let x = &mut self.x;
        let ol = if m == 1 { 0 } else { p };
        let xl = last * n;
        for j in (0..wl).rev() {
            let mut s = c[j * cs + wl];
            for i in j + 1..wl {
                s -= c[j * cs + i] * x[xl + ol + i];
            }
            x[xl + ol + j] = s / c[j * cs + j];
        }
        // Back substitution through the stored pivot rows.
        for k in (0..m - 1).rev() {
            let wc = width(n, p, m, k);
            let wn = width(n, p, m, k + 1);
            let (oc, on) = (offset(p, m, k), offset(p, m, k + 1));
            let cols = wc + wn + 1;
            let st = &self.store[k * n * stride..];
            for j in (0..wc).rev() {
                let row = &st[j * stride..j * stride + cols];
                let mut s = row[wc + wn];
                for i in j + 1..wc {
                    s -= row[i] * x[k * n + oc + i];
                }
                for i in 0..wn {
                    s -= row[wc + i] * x[(k + 1) * n + on + i];
                }
                x[k * n + oc + j] = s / row[j];
            }
        }
        for k in [0, m - 1] {
            x[k * n..k * n + p].fill(0.0);
        }
        dy.copy_from_slice(&x[..m * n]);
        dy.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relaxation::dense::DenseSolver;

    /// Block elimination and dense Gaussian elimination agree on random
    /// staircase systems, and the solution satisfies every block equation;
    /// one solver serves several systems in turn, as in a Newton iteration.
    #[test]
    fn agrees_with_dense_elimination() {
        let mut random = crate::test_random::Xorshift::new(12345);
        let mut rand = move || random.unit() - 0.5;
        for (n, m) in [(6, 3), (6, 9), (12, 4), (12, 17)] {
            let nn = n * n;
            let intervals = m - 1;
            let mut banded = BlockBandedSolver::new(n, m);
            let mut dense = DenseSolver::new(n, m);
            for _system in 0..3 {
                let mut a = vec![0.0; intervals * nn];
                let mut b = vec![0.0; intervals * nn];
                let mut r = vec![0.0; intervals * n];
                for k in 0..intervals {
                    for i in 0..n {
                        for j in 0..n {
                            a[k * nn + i * n + j] = rand() + if i == j { -1.0 } else { 0.0 };
                            b[k * nn + i * n + j] = rand() + if i == j { 1.0 } else { 0.0 };
                        }
                        r[k * n + i] = rand();
                    }
                }
                let (mut x1, mut x2) = (vec![0.0; m * n], vec![0.0; m * n]);
                assert!(banded.solve(&a, &b, &r, &mut x1));
                assert!(dense.solve(&a, &b, &r, &mut x2));
                for (u, v) in x1.iter().zip(&x2) {
                    assert!((u - v).abs() < 1e-9 * (1.0 + v.abs()), "{u} vs {v}");
                }
                for k in 0..intervals {
                    for i in 0..n {
                        let mut s = r[k * n + i];
                        for j in 0..n {
                            s += a[k * nn + i * n + j] * x1[k * n + j]
                                + b[k * nn + i * n + j] * x1[(k + 1) * n + j];
                        }
                        assert!(s.abs() < 1e-9, "interval {k} row {i}: {s}");
                    }
                }
                for k in [0, m - 1] {
                    assert!(x1[k * n..k * n + n / 2].iter().all(|&v| v == 0.0));
                }
            }
        }
    }

    /// The pivot rows are appended in interval order; a sweep that skips or
    /// repeats an interval is refused as singular instead of reading stale rows.
    #[test]
    fn intervals_out_of_order_are_refused() {
        let (n, m) = (6, 4);
        let a: Vec<f64> = (0..n * n)
            .map(|i| if i % (n + 1) == 0 { -1.0 } else { 0.1 })
            .collect();
        let b: Vec<f64> = (0..n * n)
            .map(|i| if i % (n + 1) == 0 { 1.0 } else { 0.2 })
            .collect();
        let r = vec![0.5; n];
        let mut dy = vec![0.0; m * n];
        let mut solver = BlockBandedSolver::new(n, m);
        for order in [&[0, 2, 1][..], &[0, 1], &[0, 1, 1, 2]] {
            solver.begin();
            for &k in order {
                solver.eliminate(k, &a, &b, &r);
            }
            assert!(!solver.finish(&mut dy), "order {order:?}");
        }
        solver.begin();
        for k in 0..m - 1 {
            solver.eliminate(k, &a, &b, &r);
        }
        assert!(solver.finish(&mut dy));
    }
}
