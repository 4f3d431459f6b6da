//! The geodesic ODE (12) with the kinematics (7), in the form (22)–(23):
//! x = (σ, ω), N = 6,
//!
//! σ̇ = B(σ)ω,  ω̇ = −G⁻¹(ω × Gω).

use super::options::Kinematics;
use crate::exponential_coordinates::sigma_dot_with_jacobians;
use crate::so3::hat;
use nalgebra::{Matrix3, Vector3};

/// Right-hand side f_g of (23) for a body with principal inertia G.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GeodesicOde {
    pub(crate) inertia: Vector3<f64>,
    pub(crate) kinematics: Kinematics,
}

impl GeodesicOde {
    /// Number of first-order equations.
    pub(crate) const DIM: usize = 6;

    /// f(x) into `f`; with `jac` (row-major 6×6) also ∂f/∂x.
    #[inline]
    pub(crate) fn eval(&self, x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>) {
        let sigma = Vector3::new(x[0], x[1], x[2]);
        let omega = Vector3::new(x[3], x[4], x[5]);
        let g = self.inertia;
        let g_omega = omega.component_mul(&g);
        // Euler's equation (12): ω̇ = −G⁻¹(ω × Gω).
        let w_dot = -omega.cross(&g_omega).component_div(&g);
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
                // ∂(ω × Gω)/∂ω = ω̂G − (Gω)^.
                let d_cross = hat(&omega) * Matrix3::from_diagonal(&g) - hat(&g_omega);
                jac.fill(0.0);
                for i in 0..3 {
                    for j in 0..3 {
                        jac[i * 6 + j] = ds[(i, j)];
                        jac[i * 6 + 3 + j] = dw[(i, j)];
                        jac[(3 + i) * 6 + 3 + j] = -d_cross[(i, j)] / g[i];
                    }
                }
            }
        }
    }
}
