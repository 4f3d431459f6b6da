//! The collocation solution between mesh points: the cubic Hermite
//! interpolant from (y_k, f_k, y_{k+1}, f_{k+1}). For Lobatto IIIA it is the
//! collocation polynomial itself (its midpoint value is the stage y_m), so it
//! is fourth-order accurate uniformly, not only at the nodes.

/// A solution on a mesh: nodes, values and ODE derivatives, M × N each.
#[derive(Debug, Clone)]
pub(crate) struct MeshSolution {
    pub(crate) n: usize,
    pub(crate) t: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) f: Vec<f64>,
}

impl MeshSolution {
    /// The interval [t_k, t_{k+1}] containing `t` (clamped to [0, 1]), found
    /// from `cursor` forwards for non-decreasing calls, by bisection otherwise.
    pub(crate) fn interval(&self, t: f64, cursor: &mut usize) -> usize {
        let m = self.t.len();
        if m < 2 {
            return 0;
        }
        let last = m - 2;
        let mut k = (*cursor).min(last);
        if t < self.t[k] {
            // Out of order: bisect.
            let (mut lo, mut hi) = (0usize, last);
            while lo < hi {
                let mid = (lo + hi).div_ceil(2);
                if self.t[mid] <= t {
                    lo = mid;
                } else {
                    hi = mid - 1;
                }
            }
            k = lo;
        } else {
            while k < last && self.t[k + 1] <= t {
                k += 1;
            }
        }
        *cursor = k;
        k
    }

    /// y(t) by cubic Hermite interpolation into `out` (length N).
    pub(crate) fn eval(&self, t: f64, cursor: &mut usize, out: &mut [f64]) {
        let n = self.n;
        if self.t.len() < 2 {
            out.copy_from_slice(&self.y[..n]);
            return;
        }
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let k = self.interval(t, cursor);
        let h = self.t[k + 1] - self.t[k];
        let s = ((t - self.t[k]) / h).clamp(0.0, 1.0);
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = (s3 - 2.0 * s2 + s) * h;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = (s3 - s2) * h;
        let (y0, y1) = (
            &self.y[k * n..(k + 1) * n],
            &self.y[(k + 1) * n..(k + 2) * n],
        );
        let (f0, f1) = (
            &self.f[k * n..(k + 1) * n],
            &self.f[(k + 1) * n..(k + 2) * n],
        );
        for i in 0..n {
            out[i] = h00 * y0[i] + h10 * f0[i] + h01 * y1[i] + h11 * f1[i];
        }
    }

    /// The interpolant at the nodes `t` (M' × N), the start of a finer solve.
    pub(crate) fn resample(&self, t: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut y = vec![0.0; t.len() * n];
        let mut cursor = 0;
        for (k, &tk) in t.iter().enumerate() {
            self.eval(tk, &mut cursor, &mut y[k * n..(k + 1) * n]);
        }
        y
    }
}

/// M equally spaced nodes on [0, 1].
pub(crate) fn uniform_mesh(m: usize) -> Vec<f64> {
    let last = (m.max(2) - 1) as f64;
    (0..m.max(2)).map(|k| k as f64 / last).collect()
}
