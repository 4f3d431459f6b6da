//! The geodesic ODE (12) with the kinematics (7), in the form (22)–(23):
//! x = (σ, ω), N = 6,
//!
//! σ̇ = B(σ)ω,  ω̇ = −G⁻¹(ω × Gω), component by component ω̇ᵢ = kᵢ ωⱼ ωₗ.

use super::options::Kinematics;
use crate::body::{euler_coefficients, euler_rate};
use crate::exponential_coordinates::sigma_dot_with_jacobians;
use nalgebra::Vector3;

/// Right-hand side f_g of (23) for a body with principal inertia G.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GeodesicOde {
    /// Euler's coefficients k of G (see [`euler_coefficients`]).
    euler: Vector3<f64>,
    pub(crate) kinematics: Kinematics,
}

impl GeodesicOde {
    /// Number of first-order equations.
    pub(crate) const DIM: usize = 6;

    pub(crate) fn new(inertia: &Vector3<f64>, kinematics: Kinematics) -> Self {
        GeodesicOde {
            euler: euler_coefficients(inertia),
            kinematics,
        }
    }

    /// f(x) into `f`; with `jac` (row-major 6×6) also ∂f/∂x.
    #[inline]
    pub(crate) fn eval(&self, x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>) {
        let sigma = Vector3::new(x[0], x[1], x[2]);
        let omega = Vector3::new(x[3], x[4], x[5]);
        // Euler's equation (12).
        let w_dot = euler_rate(&self.euler, &omega);
        match jac {
            None => {
                let s_dot =
                    crate::exponential_coordinates::sigma_dot(self.kinematics, &sigma, &omega);
                f[..3].copy_from_slice(s_dot.as_slice());
                f[3..6].copy_from_slice(w_dot.as_slice());
            }
            Some(jac) => {
                let (s_dot, ds, dw) = sigma_dot_with_jacobians(self.kinematics, &sigma, &omega);
                f[..3].copy_from_slice(s_dot.as_slice());
                f[3..6].copy_from_slice(w_dot.as_slice());
                jac.fill(0.0);
                for i in 0..3 {
                    for j in 0..3 {
                        jac[i * 6 + j] = ds[(i, j)];
                        jac[i * 6 + 3 + j] = dw[(i, j)];
                    }
                    // ∂(kᵢ ωⱼ ωₗ)/∂ωⱼ = kᵢ ωₗ and /∂ωₗ = kᵢ ωⱼ; the diagonal is zero.
                    let (j, l) = ((i + 1) % 3, (i + 2) % 3);
                    jac[(3 + i) * 6 + 3 + j] = self.euler[i] * omega[l];
                    jac[(3 + i) * 6 + 3 + l] = self.euler[i] * omega[j];
                }
            }
        }
    }
}
