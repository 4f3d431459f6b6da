//! The minimum-acceleration ODE (20) for G = αI with the kinematics (7), in the
//! form (22)–(23): x = (σ, ω, ω̇, ω̈), N = 12,
//!
//! σ̇ = B(σ)ω,  (ω)˙ = ω̇,  (ω̇)˙ = ω̈,  (ω̈)˙ = −ω × ω̈.

use super::options::Kinematics;
use crate::exponential_coordinates::{sigma_dot, sigma_dot_with_jacobians};
use crate::so3;

use nalgebra::Vector3;

/// Right-hand side f_a of (23).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MinimumAccelerationOde {
    pub(crate) kinematics: Kinematics,
    /// The spin s of the moving frame (zero: the fixed chart).
    pub(crate) frame: Vector3<f64>,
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
        let w2 = Vector3::new(x[9], x[10], x[11]);
        // (20): ω⁽³⁾ = −ω × ω̈.
        let w3 = -omega.cross(&w2);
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
                // ∂(−ω × ω̈)/∂ω = (ω̈)^, ∂(−ω × ω̈)/∂ω̈ = −ω̂.
                let d_w = so3::hat(&w2);
                let d_w2 = -so3::hat(&omega);
                for i in 0..3 {
                    for j in 0..3 {
                        jac[i * N + j] = ds[(i, j)];
                        jac[i * N + 3 + j] = dw[(i, j)];
                        jac[(9 + i) * N + 3 + j] = d_w[(i, j)];
                        jac[(9 + i) * N + 9 + j] = d_w2[(i, j)];
                    }
                }
                for i in 3..9 {
                    jac[i * N + i + 3] = 1.0;
                }
            }
        }
    }
}
