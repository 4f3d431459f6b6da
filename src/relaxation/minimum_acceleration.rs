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

    /// The bilinear `form` at (u, v), with the product rule for the tangents.
    // Out of line, as `jerk`: one copy (per K) for all its uses.
    #[inline(never)]
    fn bilinear<const K: usize>(&self, form: Form, u: &Dual<K>, v: &Dual<K>) -> Dual<K> {
        // Euler, D and × are all Bᵢ(u, v) = αᵢuⱼvₗ − βᵢuₗvⱼ, (i, j, l) cyclic:
        // E(u, v)ᵢ = kᵢuⱼvₗ; D(u, v) = G⁻¹(Gu × v) − u × v, α = p, β = q; u × v, α = β = 1.
        // One branch-free form, inlined into the product rule's 1 + 2K uses.
        let one = Vector3::repeat(1.0);
        let (alpha, beta) = match form {
            Form::Euler => (&self.euler, &Vector3::zeros()),
            Form::D => (&self.p, &self.q),
            Form::Cross => (&one, &one),
        };
        let at = |u: &Vector3<f64>, v: &Vector3<f64>| {
            Vector3::new(
                alpha.x * u.y * v.z - beta.x * u.z * v.y,
                alpha.y * u.z * v.x - beta.y * u.x * v.z,
                alpha.z * u.x * v.y - beta.z * u.y * v.x,
            )
        };
        Dual {
            v: at(&u.v, &v.v),
            d: std::array::from_fn(|k| at(&u.d[k], &v.v) + at(&u.v, &v.d[k])),
        }
    }

    /// F(ω, A)ᵢ = −(pᵢωⱼ² + qᵢωₗ²)Aᵢ = (|ω|² − ωᵀGω/Gᵢ)Aᵢ, with its tangents.
    #[inline(never)]
    fn f_form<const K: usize>(&self, w: &Dual<K>, a: &Dual<K>) -> Dual<K> {
        let (p, q) = (&self.p, &self.q);
        // The coefficient c(ω)ᵢ = −(pᵢωⱼ² + qᵢωₗ²) and its derivative along ω's tangent t.
        let c = |u: &Vector3<f64>| {
            -Vector3::new(
                p.x * u.y + q.x * u.z,
                p.y * u.z + q.y * u.x,
                p.z * u.x + q.z * u.y,
            )
        };
        let squares = w.v.component_mul(&w.v);
        let cw = c(&squares);
        Dual {
            v: cw.component_mul(&a.v),
            d: std::array::from_fn(|k| {
                c(&(w.v.component_mul(&w.d[k]) * 2.0)).component_mul(&a.v)
                    + cw.component_mul(&a.d[k])
            }),
        }
    }

    /// ω⁽³⁾ at (ω, ω̇, ω̈) and, with K tangents, its derivatives along them
    /// (forward mode: every term is a polynomial). K = 0 is the value alone,
    /// K = 3 three of the Jacobian's columns, carried through one evaluation.
    // Out of line: inlined into both calls it would be several KB of the `.wasm`.
    #[inline(never)]
    fn jerk<const K: usize>(&self, w: &Dual<K>, w1: &Dual<K>, w2: &Dual<K>) -> Dual<K> {
        let b = |form, u: &Dual<K>, v: &Dual<K>| self.bilinear(form, u, v);
        let a = w1 - &b(Form::Euler, w, w);
        let a1 = &(w2 - &b(Form::Euler, w1, w)) - &b(Form::Euler, w, w1);
        // ë = E(ω̈, ω) + 2E(ω̇, ω̇) + E(ω, ω̈), the doubling as a sum (exact either way).
        let e11 = b(Form::Euler, w1, w1);
        let ee = &(&b(Form::Euler, w2, w) + &(&e11 + &e11)) + &b(Form::Euler, w, w2);
        let wa = b(Form::Cross, w, &a);
        let terms = [
            b(Form::D, w1, &a),
            b(Form::D, w, &a1),
            b(Form::D, &a1, w),
            b(Form::D, &wa, w),
            b(Form::Cross, &a1, w),
            self.f_form(w, &a),
        ];
        // Summed in the order of the module's Ä + ë.
        let sum = terms[1..].iter().fold(terms[0], |sum, t| &sum + t);
        &sum + &ee
    }

    /// ∂ω⁽³⁾/∂ω̈ along the unit vectors (in `d`): ω̈ enters the module's ω⁽³⁾
    /// only through Ȧ = ω̈ − … and ë = E(ω̈, ω) + … + E(ω, ω̈), linearly, so the
    /// derivative along t is D(ω, t) + D(t, ω) + t × ω + E(t, ω) + E(ω, t),
    /// five of the forms instead of the jerk's thirteen.
    fn jerk_along_second_derivative(&self, w: &Vector3<f64>) -> Dual<3> {
        let w = Dual {
            v: *w,
            d: [Vector3::zeros(); 3],
        };
        let t = Dual {
            v: Vector3::zeros(),
            d: [Vector3::x(), Vector3::y(), Vector3::z()],
        };
        let b = |form, u: &Dual<3>, v: &Dual<3>| self.bilinear(form, u, v);
        let d = &b(Form::D, &w, &t) + &b(Form::D, &t, &w);
        let e = &b(Form::Euler, &t, &w) + &b(Form::Euler, &w, &t);
        &(&d + &b(Form::Cross, &t, &w)) + &e
    }
}

/// The forms of [`Anisotropy::bilinear`].
#[derive(Debug, Clone, Copy)]
enum Form {
    Euler,
    D,
    Cross,
}

/// A vector and its derivatives along K tangents.
#[derive(Debug, Clone, Copy)]
struct Dual<const K: usize> {
    v: Vector3<f64>,
    d: [Vector3<f64>; K],
}

// The operations out of line: inlined at every use they would add KBs to the `.wasm`.
impl<const K: usize> std::ops::Add for &Dual<K> {
    type Output = Dual<K>;
    #[inline(never)]
    fn add(self, o: &Dual<K>) -> Dual<K> {
        Dual {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}

impl<const K: usize> std::ops::Sub for &Dual<K> {
    type Output = Dual<K>;
    #[inline(never)]
    fn sub(self, o: &Dual<K>) -> Dual<K> {
        Dual {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}

/// (ω, ω̇, ω̈) with the unit tangents of one of them (`block`: 0 or 1).
fn with_unit_tangents(w: [Vector3<f64>; 3], block: usize) -> [Dual<3>; 3] {
    let mut out = w.map(|v| Dual {
        v,
        d: [Vector3::zeros(); 3],
    });
    out[block].d = [Vector3::x(), Vector3::y(), Vector3::z()];
    out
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
        // With a Jacobian, the anisotropic ω⁽³⁾ comes with its derivatives (below).
        // Passes of three tangents each, ∂/∂ω and ∂/∂ω̇ (nine in one pass would be
        // faster still, but several KB more of the `.wasm`), and ∂/∂ω̈ of the
        // affine dependence.
        let jerk = match (&self.anisotropy, jac.is_some()) {
            (Some(c), true) => {
                let [j0, j1] = [0, 1].map(|block| {
                    let [a, b, d] = with_unit_tangents([omega, w1, w2], block);
                    c.jerk(&a, &b, &d)
                });
                Some([j0, j1, c.jerk_along_second_derivative(&omega)])
            }
            _ => None,
        };
        let w3 = match (&self.anisotropy, &jerk) {
            // (20): ω⁽³⁾ = −ω × ω̈.
            (None, _) => -omega.cross(&w2),
            (Some(_), Some(j)) => j[0].v,
            (Some(c), None) => {
                let at = |v| Dual { v, d: [] };
                c.jerk(&at(omega), &at(w1), &at(w2)).v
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
                match &jerk {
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
                    // Column by column: the derivative along each unit tangent.
                    Some(j) => {
                        let columns = j.iter().flat_map(|pass| &pass.d);
                        for (column, d) in columns.enumerate() {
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
        let at = |v| Dual { v, d: [] };
        assert_eq!(c.jerk(&at(w), &at(w1), &at(w2)).v, -w.cross(&w2));
    }
}
