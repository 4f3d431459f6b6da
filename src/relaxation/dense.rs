//! Reference linear solver: the whole (M−1)N × (M−1)N Newton system by dense
//! Gaussian elimination with partial pivoting, O((MN)³), the paper's section-6
//! approach. Used only by the benchmark to show the ratio to [`super::block_banded`].

/// Dense workspace for one mesh.
#[derive(Debug, Clone)]
pub(crate) struct DenseSolver {
    n: usize,
    p: usize,
    m: usize,
    matrix: Vec<f64>,
    rhs: Vec<f64>,
}

/// Column of component i of y_k, or `None` if fixed by the boundary conditions.
fn column(n: usize, p: usize, m: usize, k: usize, i: usize) -> Option<usize> {
    if k == 0 {
        (i >= p).then(|| i - p)
    } else if k + 1 == m {
        (i >= p).then(|| p + (k - 1) * n + (i - p))
    } else {
        Some(p + (k - 1) * n + i)
    }
}

impl DenseSolver {
    pub(crate) fn new(n: usize, m: usize) -> Self {
        let size = n * m.saturating_sub(1);
        DenseSolver {
            n,
            p: n / 2,
            m,
            matrix: vec![0.0; size * size],
            rhs: vec![0.0; size],
        }
    }

    /// Same contract as `BlockBandedSolver::solve`.
    pub(crate) fn solve(&mut self, a: &[f64], b: &[f64], r: &[f64], dy: &mut [f64]) -> bool {
        let (n, m) = (self.n, self.m);
        if m < 2 {
            return false;
        }
        let size = n * (m - 1);
        let nn = n * n;
        self.matrix.fill(0.0);
        for k in 0..m - 1 {
            for i in 0..n {
                let row = k * n + i;
                for j in 0..n {
                    if let Some(c) = column(n, self.p, m, k, j) {
                        self.matrix[row * size + c] += a[k * nn + i * n + j];
                    }
                    if let Some(c) = column(n, self.p, m, k + 1, j) {
                        self.matrix[row * size + c] += b[k * nn + i * n + j];
                    }
                }
                self.rhs[row] = -r[row];
            }
        }
        let mat = &mut self.matrix;
        let rhs = &mut self.rhs;
        for j in 0..size {
            let mut piv = j;
            let mut best = mat[j * size + j].abs();
            for i in j + 1..size {
                let v = mat[i * size + j].abs();
                if v > best {
                    best = v;
                    piv = i;
                }
            }
            if best.is_nan() || best <= 1e-300 {
                return false;
            }
            if piv != j {
                for c in 0..size {
                    mat.swap(j * size + c, piv * size + c);
                }
                rhs.swap(j, piv);
            }
            let inv = 1.0 / mat[j * size + j];
            // No skipping of zero multipliers: this is the paper's plain
            // Gaussian elimination on the full matrix, blind to the band.
            for i in j + 1..size {
                let factor = mat[i * size + j] * inv;
                for c in j + 1..size {
                    mat[i * size + c] -= factor * mat[j * size + c];
                }
                rhs[i] -= factor * rhs[j];
            }
        }
        for j in (0..size).rev() {
            let mut s = rhs[j];
            for c in j + 1..size {
                s -= mat[j * size + c] * rhs[c];
            }
            rhs[j] = s / mat[j * size + j];
        }
        for k in 0..m {
            for i in 0..n {
                dy[k * n + i] = match column(n, self.p, m, k, i) {
                    Some(c) => rhs[c],
                    None => 0.0,
                };
            }
        }
        dy.iter().all(|v| v.is_finite())
    }
}
