//! Two poses at once: f64 pairs and the 3×3 algebra of the projection's
//! Newton step on them.
//!
//! The two lanes are the forward and the backward sweep of
//! [`super::Projection`]'s sampling, which do the same arithmetic on different
//! poses. Written as plain pairs, the operations compile to two-wide SIMD
//! (SSE2 natively, simd128 in wasm when enabled) without `unsafe` or
//! target-specific code; elsewhere they are simply two scalar operations.

use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A pair of f64, one per lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct X2(pub [f64; 2]);

impl X2 {
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Self {
        X2([a, b])
    }

    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        X2([x, x])
    }

    #[inline(always)]
    pub fn recip(self) -> Self {
        X2([1.0 / self.0[0], 1.0 / self.0[1]])
    }

    #[inline(always)]
    pub fn abs(self) -> Self {
        X2([self.0[0].abs(), self.0[1].abs()])
    }

    /// Whether `self < other` in both lanes (false for NaN).
    #[inline(always)]
    pub fn all_lt(self, other: X2) -> bool {
        (self.0[0] < other.0[0]) & (self.0[1] < other.0[1])
    }

    /// Whether `self <= other` in both lanes (false for NaN).
    #[inline(always)]
    pub fn all_le(self, other: X2) -> bool {
        (self.0[0] <= other.0[0]) & (self.0[1] <= other.0[1])
    }

    /// Whether `self > other` in both lanes (false for NaN).
    #[inline(always)]
    pub fn all_gt(self, other: X2) -> bool {
        (self.0[0] > other.0[0]) & (self.0[1] > other.0[1])
    }

    /// Per lane, whether `self > other` (false for NaN).
    #[inline(always)]
    pub fn gt(self, other: X2) -> [bool; 2] {
        [self.0[0] > other.0[0], self.0[1] > other.0[1]]
    }
}

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for X2 {
            type Output = X2;
            #[inline(always)]
            fn $method(self, o: X2) -> X2 {
                X2([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
            }
        }
        impl $trait<f64> for X2 {
            type Output = X2;
            #[inline(always)]
            fn $method(self, o: f64) -> X2 {
                X2([self.0[0] $op o, self.0[1] $op o])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

impl Neg for X2 {
    type Output = X2;
    #[inline(always)]
    fn neg(self) -> X2 {
        X2([-self.0[0], -self.0[1]])
    }
}

impl AddAssign for X2 {
    #[inline(always)]
    fn add_assign(&mut self, o: X2) {
        *self = *self + o;
    }
}

/// A 3-vector per lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct V3(pub [X2; 3]);

/// A 3×3 matrix per lane, column-major: `c[j][i]` is entry (i, j).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct M3 {
    pub c: [[X2; 3]; 3],
}

impl V3 {
    #[inline(always)]
    pub fn from_lanes(a: &Vector3<f64>, b: &Vector3<f64>) -> Self {
        V3([X2::new(a.x, b.x), X2::new(a.y, b.y), X2::new(a.z, b.z)])
    }

    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.0[0].0[l], self.0[1].0[l], self.0[2].0[l])
    }

    /// Σ_k v_k t^k (at least one coefficient), as [`M3::polynomial`].
    #[inline(always)]
    pub fn polynomial<const N: usize>(coefficients: &[Vector3<f64>; N], t: X2) -> Self {
        let mut out = V3::default();
        if let Some((leading, rest)) = coefficients.split_last() {
            for (i, x) in out.0.iter_mut().enumerate() {
                let mut acc = X2::splat(leading[i]);
                for v in rest.iter().rev() {
                    acc = acc * t + v[i];
                }
                *x = acc;
            }
        }
        out
    }

    #[inline(always)]
    pub fn scale(&self, s: X2) -> V3 {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }

    #[inline(always)]
    pub fn add(&self, o: &V3) -> V3 {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }

    #[inline(always)]
    pub fn sub(&self, o: &V3) -> V3 {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }

    #[inline(always)]
    pub fn dot(&self, o: &V3) -> X2 {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    #[inline(always)]
    pub fn norm_squared(&self) -> X2 {
        self.dot(self)
    }

    #[inline(always)]
    pub fn cross(&self, o: &V3) -> V3 {
        let [a, b, c] = self.0;
        let [x, y, z] = o.0;
        V3([b * z - c * y, c * x - a * z, a * y - b * x])
    }
}

impl M3 {
    #[inline(always)]
    pub fn from_lanes(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Self {
        let mut c = [[X2::default(); 3]; 3];
        for (j, column) in c.iter_mut().enumerate() {
            for (i, x) in column.iter_mut().enumerate() {
                *x = X2::new(a[(i, j)], b[(i, j)]);
            }
        }
        M3 { c }
    }

    #[inline(always)]
    pub fn lane(&self, l: usize) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.c[j][i].0[l])
    }

    #[inline(always)]
    pub fn at(&self, i: usize, j: usize) -> X2 {
        self.c[j][i]
    }

    /// Σ_k m_k t^k entrywise (at least one coefficient), the coefficients the
    /// same in both lanes. Horner from the leading one: 0·t + m is not m to
    /// the compiler (t may be infinite), so starting from zero costs a step.
    #[inline(always)]
    pub fn polynomial<const N: usize>(coefficients: &[Matrix3<f64>; N], t: X2) -> Self {
        let mut c = [[X2::default(); 3]; 3];
        if let Some((leading, rest)) = coefficients.split_last() {
            for (j, column) in c.iter_mut().enumerate() {
                for (i, x) in column.iter_mut().enumerate() {
                    let mut acc = X2::splat(leading[(i, j)]);
                    for m in rest.iter().rev() {
                        acc = acc * t + m[(i, j)];
                    }
                    *x = acc;
                }
            }
        }
        M3 { c }
    }

    #[inline(always)]
    pub fn mul(&self, o: &M3) -> M3 {
        let mut c = [[X2::default(); 3]; 3];
        for (j, column) in c.iter_mut().enumerate() {
            for (i, x) in column.iter_mut().enumerate() {
                *x = self.at(i, 0) * o.at(0, j)
                    + self.at(i, 1) * o.at(1, j)
                    + self.at(i, 2) * o.at(2, j);
            }
        }
        M3 { c }
    }

    /// selfᵀ o.
    #[inline(always)]
    pub fn tr_mul(&self, o: &M3) -> M3 {
        let mut c = [[X2::default(); 3]; 3];
        for (j, column) in c.iter_mut().enumerate() {
            for (i, x) in column.iter_mut().enumerate() {
                *x = self.at(0, i) * o.at(0, j)
                    + self.at(1, i) * o.at(1, j)
                    + self.at(2, i) * o.at(2, j);
            }
        }
        M3 { c }
    }

    /// vee(M − Mᵀ)/2.
    #[inline(always)]
    pub fn vee(&self) -> V3 {
        V3([
            (self.at(2, 1) - self.at(1, 2)) * 0.5,
            (self.at(0, 2) - self.at(2, 0)) * 0.5,
            (self.at(1, 0) - self.at(0, 1)) * 0.5,
        ])
    }

    /// The six distinct entries of (M + Mᵀ)/2: (00, 11, 22, 01, 02, 12).
    #[inline(always)]
    pub fn symmetric_part(&self) -> Sym3 {
        Sym3([
            self.at(0, 0),
            self.at(1, 1),
            self.at(2, 2),
            (self.at(0, 1) + self.at(1, 0)) * 0.5,
            (self.at(0, 2) + self.at(2, 0)) * 0.5,
            (self.at(1, 2) + self.at(2, 1)) * 0.5,
        ])
    }

    /// R φ̂, column by column: (Rφ̂)e_j = R(φ × e_j).
    #[inline(always)]
    pub fn skew_product(&self, phi: &V3) -> M3 {
        let [x, y, z] = phi.0;
        let col = |j: usize| V3(self.c[j]);
        let (c0, c1, c2) = (col(0), col(1), col(2));
        let k0 = c1.scale(z).sub(&c2.scale(y));
        let k1 = c2.scale(x).sub(&c0.scale(z));
        let k2 = c0.scale(y).sub(&c1.scale(x));
        M3 {
            c: [k0.0, k1.0, k2.0],
        }
    }

    #[inline(always)]
    pub fn add(&self, o: &M3) -> M3 {
        let mut c = self.c;
        for (column, other) in c.iter_mut().zip(&o.c) {
            for (x, y) in column.iter_mut().zip(other) {
                *x += *y;
            }
        }
        M3 { c }
    }
}

/// A symmetric 3×3 matrix per lane by its entries (00, 11, 22, 01, 02, 12).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Sym3(pub [X2; 6]);

impl Sym3 {
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Matrix3<f64> {
        let [a, b, c, d, e, f] = self.0.map(|x| x.0[l]);
        Matrix3::new(a, d, e, d, b, f, e, f, c)
    }

    #[inline(always)]
    pub fn trace(&self) -> X2 {
        self.0[0] + self.0[1] + self.0[2]
    }

    /// tr(S)I − S.
    #[inline(always)]
    pub fn hessian(&self) -> Sym3 {
        let tr = self.trace();
        let [a, b, c, d, e, f] = self.0;
        Sym3([tr - a, tr - b, tr - c, -d, -e, -f])
    }

    #[inline(always)]
    pub fn mul_vec(&self, v: &V3) -> V3 {
        let [a, b, c, d, e, f] = self.0;
        let [x, y, z] = v.0;
        V3([
            a * x + d * y + e * z,
            d * x + b * y + f * z,
            e * x + f * y + c * z,
        ])
    }

    /// Whether S − mI is positive definite in both lanes (Sylvester's criterion).
    #[inline(always)]
    pub fn above(&self, m: X2) -> [bool; 2] {
        let [a, b, c, d, e, f] = self.0;
        let (a, b, c) = (a - m, b - m, c - m);
        let minor = a * b - d * d;
        let det = a * (b * c - f * f) + d * (e * f - d * c) + e * (d * f - e * b);
        let zero = X2::default();
        let [a0, a1] = a.gt(zero);
        let [m0, m1] = minor.gt(zero);
        let [d0, d1] = det.gt(zero);
        [a0 & m0 & d0, a1 & m1 & d1]
    }
}

/// The inverse of a symmetric positive definite matrix per lane, by its
/// adjugate (see `super::SpdInverse`).
#[derive(Debug, Clone, Copy)]
pub(super) struct SpdInverse2 {
    adj: [X2; 6],
    inv_det: X2,
}

impl SpdInverse2 {
    /// `None` unless both lanes pass the definiteness test of `super::SpdInverse`.
    #[inline(always)]
    pub fn new(h: &Sym3, tolerance: f64) -> Option<SpdInverse2> {
        let [a, b, c, d, e, f] = h.0;
        let c00 = b * c - f * f;
        let c11 = a * c - e * e;
        let c22 = a * b - d * d;
        let c01 = e * f - d * c;
        let c02 = d * f - e * b;
        let c12 = d * e - a * f;
        let det = a * c00 + d * c01 + e * c02;
        let floor = (a + b + c).abs() * tolerance;
        let definite = a.all_gt(floor) && c22.all_gt(floor * a) && det.all_gt(floor * c22);
        definite.then(|| SpdInverse2 {
            adj: [c00, c11, c22, c01, c02, c12],
            inv_det: det.recip(),
        })
    }

    #[inline(always)]
    pub fn solve(&self, b: &V3) -> V3 {
        let [i00, i11, i22, i01, i02, i12] = self.adj;
        let [x, y, z] = b.0;
        V3([
            i00 * x + i01 * y + i02 * z,
            i01 * x + i11 * y + i12 * z,
            i02 * x + i12 * y + i22 * z,
        ])
        .scale(self.inv_det)
    }
}
