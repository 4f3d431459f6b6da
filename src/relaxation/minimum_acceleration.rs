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
        Vector3::from_column_slice(w1)
            - crate::body::euler_rate(&self.euler, &Vector3::from_column_slice(w))
    }

    /// E(u, v)ᵢ = kᵢuⱼvₗ: the Euler rate is E(ω, ω).
    fn euler(&self, u: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let k = &self.euler;
        Vector3::new(k.x * u.y * v.z, k.y * u.z * v.x, k.z * u.x * v.y)
    }

    /// The bilinear `form` at (u, v), with the product rule for the tangents.
    // Out of line, as `jerk`: one copy of each form for the fifteen uses.
    #[inline(never)]
    fn bilinear(&self, form: Form, u: Dual, v: Dual) -> Dual {
        let (p, q) = (&self.p, &self.q);
        let at = |u: &Vector3<f64>, v: &Vector3<f64>| match form {
            Form::Euler => self.euler(u, v),
            // D(u, v) = G⁻¹(Gu × v) − u × v.
            Form::D => Vector3::new(
                p.x * u.y * v.z - q.x * u.z * v.y,
                p.y * u.z * v.x - q.y * u.x * v.z,
                p.z * u.x * v.y - q.z * u.y * v.x,
            ),
            Form::Cross => u.cross(v),
            // F(ω, A)ᵢ = −(pᵢωⱼ² + qᵢωₗ²)Aᵢ = (|ω|² − ωᵀGω/Gᵢ)Aᵢ, here with u = ω² (componentwise).
            Form::F => Vector3::new(
                -(p.x * u.y + q.x * u.z) * v.x,
                -(p.y * u.z + q.y * u.x) * v.y,
                -(p.z * u.x + q.z * u.y) * v.z,
            ),
        };
        Dual {
            v: at(&u.v, &v.v),
            d: at(&u.d, &v.v) + at(&u.v, &v.d),
        }
    }

    /// ω⁽³⁾ at (ω, ω̇, ω̈) and its derivative along their tangents (forward mode:
    /// every term is a polynomial).
    // Out of line: inlined into both calls it would be several KB of the `.wasm`.
    #[inline(never)]
    fn jerk(&self, w: Dual, w1: Dual, w2: Dual) -> Dual {
        let b = |form, u, v| self.bilinear(form, u, v);
        let a = w1 - b(Form::Euler, w, w);
        let a1 = w2 - b(Form::Euler, w1, w) - b(Form::Euler, w, w1);
        let ee = b(Form::Euler, w2, w) + b(Form::Euler, w1, w1).scale(2.0) + b(Form::Euler, w, w2);
        let wa = b(Form::Cross, w, a);
        let squares = Dual::new(w.v.component_mul(&w.v), w.v.component_mul(&w.d) * 2.0);
        b(Form::D, w1, a)
            + b(Form::D, w, a1)
            + b(Form::D, a1, w)
            + b(Form::D, wa, w)
            + b(Form::Cross, a1, w)
            + b(Form::F, squares, a)
            + ee
    }
}

/// The forms of [`Anisotropy::bilinear`].
#[derive(Debug, Clone, Copy)]
enum Form {
    Euler,
    D,
    Cross,
    F,
}

/// A vector and its derivative along one tangent.
#[derive(Debug, Clone, Copy)]
struct Dual {
    v: Vector3<f64>,
    d: Vector3<f64>,
}

impl Dual {
    fn new(v: Vector3<f64>, d: Vector3<f64>) -> Self {
        Dual { v, d }
    }

    fn scale(self, s: f64) -> Dual {
        Dual::new(self.v * s, self.d * s)
    }
}

impl std::ops::Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.v + o.v, self.d + o.d)
    }
}

impl std::ops::Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.v - o.v, self.d - o.d)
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
        let w3 = match &self.anisotropy {
            // (20): ω⁽³⁾ = −ω × ω̈.
            None => -omega.cross(&w2),
            Some(c) => {
                let at = |v| Dual::new(v, Vector3::zeros());
                c.jerk(at(omega), at(w1), at(w2)).v
            }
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
                            let mut basis = [Vector3::zeros(); 3];
                            basis[column / 3][column % 3] = 1.0;
                            let [b0, b1, b2] = basis;
                            let d = c
                                .jerk(Dual::new(omega, b0), Dual::new(w1, b1), Dual::new(w2, b2))
                                .d;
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
        let at = |v| Dual::new(v, Vector3::zeros());
        assert_eq!(c.jerk(at(w), at(w1), at(w2)).v, -w.cross(&w2));
    }
}
