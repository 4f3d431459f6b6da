//! The minimum-acceleration ODE with the kinematics (7), in the form (22)–(23):
//! x = (σ, ω, ω̇, ω̈), N = 12,
//!
//! σ̇ = B(σ)ω,  (ω)˙ = ω̇,  (ω̇)˙ = ω̈,  (ω̈)˙ = ω⁽³⁾.
//!
//! For G = αI, ω⁽³⁾ = −ω × ω̈, the paper's (20). For any other G the paper
//! leaves the equations underived ("difficult to derive and not suited for
//! numerical integration", section 3.2). They follow from the first variation
//! of (19): with the covariant acceleration A = ω̇ + G⁻¹(ω × Gω) and
//! δA = δω̇ + G⁻¹(δω × Gω + ω × Gδω), δω = η̇ + ω × η, integrating by parts
//! twice gives
//!
//!   μ̇ + ω × μ = 0,  μ = −GȦ + Gω × A − G(ω × A)
//!
//! (so Rμ is constant, as ω̈ + ω × ω̇ is for G = αI). Solved for ω⁽³⁾ without
//! the cancellation of G⁻¹(Gu × v) − u × v (its exact form D below, zero for
//! G = αI):
//!
//!   Ä = D(ω̇, A) + D(ω, Ȧ) + D(Ȧ, ω) + D(ω × A, ω) + Ȧ × ω + F(ω, A),
//!   ω⁽³⁾ = Ä + ë,
//!
//! with A = ω̇ − e, e the Euler rate (12) (eᵢ = kᵢωⱼωₗ, kᵢ = (Gⱼ − Gₗ)/Gᵢ),
//! Dᵢ(u, v) = pᵢuⱼvₗ − qᵢuₗvⱼ and Fᵢ(ω, A) = −(pᵢωⱼ² + qᵢωₗ²)Aᵢ, where
//! pᵢ = (Gⱼ − Gᵢ)/Gᵢ, qᵢ = (Gₗ − Gᵢ)/Gᵢ and (i, j, l) cyclic.

use super::options::Kinematics;
use crate::exponential_coordinates::{sigma_dot, sigma_dot_with_jacobians};
use crate::so3;

use nalgebra::Vector3;

/// The coefficients of an anisotropic G in the module's ω⁽³⁾.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anisotropy {
    /// kᵢ = (Gⱼ − Gₗ)/Gᵢ, the Euler rate's.
    euler: Vector3<f64>,
    /// pᵢ = (Gⱼ − Gᵢ)/Gᵢ.
    p: Vector3<f64>,
    /// qᵢ = (Gₗ − Gᵢ)/Gᵢ.
    q: Vector3<f64>,
}

impl Anisotropy {
    pub(crate) fn new(g: &Vector3<f64>) -> Self {
        let ratio = |i: usize, j: usize| (g[j] - g[i]) / g[i];
        Anisotropy {
            euler: crate::body::euler_coefficients(g),
            p: Vector3::new(ratio(0, 1), ratio(1, 2), ratio(2, 0)),
            q: Vector3::new(ratio(0, 2), ratio(1, 0), ratio(2, 1)),
        }
    }

    /// A = ω̇ − E(ω, ω), the covariant acceleration of (19).
    pub(crate) fn covariant_acceleration(&self, w: &[f64], w1: &[f64]) -> Vector3<f64> {
        let w = Vector3::from_column_slice(w);
        Vector3::from_column_slice(w1) - self.euler(&w, &w)
    }

    /// E(u, v)ᵢ = kᵢuⱼvₗ: the Euler rate is E(ω, ω).
    fn euler(&self, u: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let k = &self.euler;
        Vector3::new(k.x * u.y * v.z, k.y * u.z * v.x, k.z * u.x * v.y)
    }

    /// D(u, v) = G⁻¹(Gu × v) − u × v.
    fn d(&self, u: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let (p, q) = (&self.p, &self.q);
        Vector3::new(
            p.x * u.y * v.z - q.x * u.z * v.y,
            p.y * u.z * v.x - q.y * u.x * v.z,
            p.z * u.x * v.y - q.z * u.y * v.x,
        )
    }

    /// F(ω, A)ᵢ = −(pᵢωⱼ² + qᵢωₗ²)Aᵢ, i.e. (|ω|² − ωᵀGω/Gᵢ)Aᵢ, trilinear as F(ω, ω′, A).
    fn f(&self, w: &Vector3<f64>, v: &Vector3<f64>, a: &Vector3<f64>) -> Vector3<f64> {
        let (p, q) = (&self.p, &self.q);
        Vector3::new(
            -(p.x * w.y * v.y + q.x * w.z * v.z) * a.x,
            -(p.y * w.z * v.z + q.y * w.x * v.x) * a.y,
            -(p.z * w.x * v.x + q.z * w.y * v.y) * a.z,
        )
    }

    /// ω⁽³⁾ at (ω, ω̇, ω̈) and, for a tangent (dω, dω̇, dω̈), its derivative
    /// along it (every term is a polynomial: the product rule, term by term).
    // Out of line: inlined into both calls it would be several KB of the `.wasm`.
    #[inline(never)]
    fn jerk(&self, x: [&Vector3<f64>; 3], dx: [&Vector3<f64>; 3]) -> (Vector3<f64>, Vector3<f64>) {
        let ([w, w1, w2], [dw, dw1, dw2]) = (x, dx);
        let e = |u: &Vector3<f64>, v: &Vector3<f64>| self.euler(u, v);
        // A = ω̇ − E(ω, ω), Ȧ = ω̈ − E(ω̇, ω) − E(ω, ω̇), ë = E(ω̈, ω) + 2E(ω̇, ω̇) + E(ω, ω̈).
        let a = w1 - e(w, w);
        let da = dw1 - e(dw, w) - e(w, dw);
        let a1 = w2 - e(w1, w) - e(w, w1);
        let da1 = dw2 - e(dw1, w) - e(w1, dw) - e(dw, w1) - e(w, dw1);
        let ee = e(w2, w) + e(w1, w1) * 2.0 + e(w, w2);
        let dee = e(dw2, w) + e(w2, dw) + (e(dw1, w1) + e(w1, dw1)) * 2.0 + e(dw, w2) + e(w, dw2);
        let wa = w.cross(&a);
        let dwa = dw.cross(&a) + w.cross(&da);
        let value = self.d(w1, &a)
            + self.d(w, &a1)
            + self.d(&a1, w)
            + self.d(&wa, w)
            + a1.cross(w)
            + self.f(w, w, &a)
            + ee;
        let tangent = self.d(dw1, &a)
            + self.d(w1, &da)
            + self.d(dw, &a1)
            + self.d(w, &da1)
            + self.d(&da1, w)
            + self.d(&a1, dw)
            + self.d(&dwa, w)
            + self.d(&wa, dw)
            + da1.cross(w)
            + a1.cross(dw)
            + self.f(dw, w, &a)
            + self.f(w, dw, &a)
            + self.f(w, w, &da)
            + dee;
        (value, tangent)
    }
}

/// Right-hand side f_a of (23).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MinimumAccelerationOde {
    pub(crate) kinematics: Kinematics,
    /// The spin s of the moving frame (zero: the fixed chart).
    pub(crate) frame: Vector3<f64>,
    /// `None` for G = αI, the paper's (20).
    pub(crate) anisotropy: Option<Anisotropy>,
}

impl MinimumAccelerationOde {
    /// Number of first-order equations.
    pub(crate) const DIM: usize = 12;

    /// f(x) into `f`; with `jac` (row-major 12×12) also ∂f/∂x.
    #[inline]
    pub(crate) fn eval(&self, x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>) {
        const N: usize = 12;
        let sigma = Vector3::new(x[0], x[1], x[2]);
        let omega = Vector3::new(x[3], x[4], x[5]);
        // In the moving frame of spin s, σ̇ = B(σ)(ω − u) with u = exp(−σ̂)s,
        // and ∂u/∂σ = û J(σ) (see [`super::chart`]).
        let moving = self.frame != Vector3::zeros();
        let (u, jr) = if moving {
            so3::rotate_back_and_right_jacobian(&sigma, &self.frame)
        } else {
            (Vector3::zeros(), nalgebra::Matrix3::zeros())
        };
        let relative = omega - u;
        let w1 = Vector3::new(x[6], x[7], x[8]);
        let w2 = Vector3::new(x[9], x[10], x[11]);
        let zero = Vector3::zeros();
        let w3 = match &self.anisotropy {
            // (20): ω⁽³⁾ = −ω × ω̈.
            None => -omega.cross(&w2),
            Some(c) => c.jerk([&omega, &w1, &w2], [&zero, &zero, &zero]).0,
        };
        f[3..9].copy_from_slice(&x[6..12]);
        f[9..12].copy_from_slice(w3.as_slice());
        match jac {
            None => {
                let s_dot = sigma_dot(self.kinematics, &sigma, &relative);
                f[..3].copy_from_slice(s_dot.as_slice());
            }
            Some(jac) => {
                let (s_dot, mut ds, dw) =
                    sigma_dot_with_jacobians(self.kinematics, &sigma, &relative);
                if moving {
                    ds -= dw * so3::hat(&u) * jr;
                }
                f[..3].copy_from_slice(s_dot.as_slice());
                jac.fill(0.0);
                for i in 0..3 {
                    for j in 0..3 {
                        jac[i * N + j] = ds[(i, j)];
                        jac[i * N + 3 + j] = dw[(i, j)];
                    }
                }
                match &self.anisotropy {
                    None => {
                        // ∂(−ω × ω̈)/∂ω = (ω̈)^, ∂(−ω × ω̈)/∂ω̈ = −ω̂.
                        let d_w = so3::hat(&w2);
                        let d_w2 = -so3::hat(&omega);
                        for i in 0..3 {
                            for j in 0..3 {
                                jac[(9 + i) * N + 3 + j] = d_w[(i, j)];
                                jac[(9 + i) * N + 9 + j] = d_w2[(i, j)];
                            }
                        }
                    }
                    Some(c) => {
                        // Column by column: the derivative along each unit tangent.
                        for column in 0..9 {
                            let mut basis = [zero; 3];
                            basis[column / 3][column % 3] = 1.0;
                            let (_, d) =
                                c.jerk([&omega, &w1, &w2], [&basis[0], &basis[1], &basis[2]]);
                            for i in 0..3 {
                                jac[(9 + i) * N + 3 + column] = d[i];
                            }
                        }
                    }
                }
                for i in 3..9 {
                    jac[i * N + i + 3] = 1.0;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobian's ω⁽³⁾ rows against central differences of f itself.
    #[test]
    fn the_anisotropic_jacobian_is_the_derivative_of_the_jerk() {
        let ode = MinimumAccelerationOde {
            kinematics: Kinematics::Exact,
            frame: Vector3::zeros(),
            anisotropy: Some(Anisotropy::new(&Vector3::new(52.0, 4.0, 50.0))),
        };
        let x = [
            0.3, -0.2, 0.4, 1.1, -0.7, 2.3, 0.5, 1.9, -1.2, -2.1, 0.8, 0.6,
        ];
        let (mut f, mut jac) = ([0.0; 12], [0.0; 144]);
        ode.eval(&x, &mut f, Some(&mut jac));
        for column in 3..12 {
            let h = 1e-6;
            let (mut plus, mut minus) = (x, x);
            plus[column] += h;
            minus[column] -= h;
            let (mut fp, mut fm) = ([0.0; 12], [0.0; 12]);
            ode.eval(&plus, &mut fp, None);
            ode.eval(&minus, &mut fm, None);
            for row in 9..12 {
                let numeric = (fp[row] - fm[row]) / (2.0 * h);
                let analytic = jac[row * 12 + column];
                assert!(
                    (numeric - analytic).abs() <= 1e-6 * (1.0 + analytic.abs()),
                    "∂f{row}/∂x{column}: {analytic} vs {numeric}"
                );
            }
        }
    }

    /// For G = αI the general form is (20) itself.
    #[test]
    fn the_general_jerk_reduces_to_20_for_an_isotropic_body() {
        let c = Anisotropy::new(&Vector3::repeat(3.0));
        let (w, w1, w2) = (
            Vector3::new(1.1, -0.7, 2.3),
            Vector3::new(0.5, 1.9, -1.2),
            Vector3::new(-2.1, 0.8, 0.6),
        );
        let zero = Vector3::zeros();
        let (jerk, _) = c.jerk([&w, &w1, &w2], [&zero, &zero, &zero]);
        assert_eq!(jerk, -w.cross(&w2));
    }
}
