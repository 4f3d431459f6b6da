//! The rigid body: principal inertia G = diag(Gxx, Gyy, Gzz) and mass m, the
//! data of the kinetic-energy metric (8).

use crate::error::{Error, Result};
use crate::value::Plain;
use nalgebra::{Matrix3, Vector3};

/// Relative spread of the principal moments below which G counts as αI.
pub const ISOTROPY_TOLERANCE: f64 = 1e-12;

/// A rigid body, in its principal frame with the origin at the centroid.
///
/// ```
/// use se3_motion::Body;
/// let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).unwrap();
/// assert!(!slab.is_isotropic());
/// assert!(Body::from_inertia([1.0, 1.0, 3.0], 1.0).is_err()); // 3 > 1 + 1
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    inertia: Vector3<f64>,
    mass: f64,
}

fn check_positive(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::invalid(
            field,
            format!("expected a finite number, got {}", Plain(value)),
        ));
    }
    if value <= 0.0 {
        return Err(Error::invalid(
            field,
            format!("must be positive, got {}", Plain(value)),
        ));
    }
    Ok(())
}

impl Body {
    /// A body with principal moments `inertia` = [Gxx, Gyy, Gzz] and mass `mass`.
    ///
    /// Rejects non-finite or non-positive values, and moments that break the
    /// triangle inequality (Gxx ≤ Gyy + Gzz, and cyclically): no rigid body has
    /// them, and W = ½tr(G)I − G of the projection would not be positive definite.
    pub fn from_inertia(inertia: [f64; 3], mass: f64) -> Result<Body> {
        // Static paths: formatting them on every solve showed in profiles.
        let fields = ["body.inertia[0]", "body.inertia[1]", "body.inertia[2]"];
        for (&g, field) in inertia.iter().zip(fields) {
            check_positive(field, g)?;
        }
        check_positive("body.mass", mass)?;
        let names = ["Gxx", "Gyy", "Gzz"];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            if inertia[i] > (inertia[j] + inertia[k]) * (1.0 + 1e-12) {
                return Err(Error::invalid(
                    "body.inertia",
                    format!(
                        "not a rigid body: {} = {} exceeds {} + {} = {} (triangle inequality)",
                        names[i],
                        Plain(inertia[i]),
                        names[j],
                        names[k],
                        Plain(inertia[j] + inertia[k])
                    ),
                ));
            }
        }
        Ok(Body {
            inertia: Vector3::from(inertia),
            mass,
        })
    }

    /// A solid box of edges a × b × c (along the body's x, y, z) and mass m,
    /// with the physical moments Gxx = m(b² + c²)/12 and cyclically.
    ///
    /// The paper's section 5 writes m/24 instead. That halves G, which scales
    /// the rotational energy but changes no motion, since the rotational and
    /// translational parts of metric (8) decouple.
    pub fn from_box(size: [f64; 3], mass: f64) -> Result<Body> {
        for (i, &s) in size.iter().enumerate() {
            check_positive(&format!("body.box[{i}]"), s)?;
        }
        check_positive("body.mass", mass)?;
        let [a, b, c] = size;
        let k = mass / 12.0;
        Body::from_inertia(
            [
                k * (b * b + c * c),
                k * (a * a + c * c),
                k * (a * a + b * b),
            ],
            mass,
        )
    }

    /// [Gxx, Gyy, Gzz].
    pub fn inertia(&self) -> Vector3<f64> {
        self.inertia
    }

    /// G as a diagonal matrix.
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.inertia)
    }

    /// m.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Whether G = αI (to [`ISOTROPY_TOLERANCE`]), the case of the closed form.
    pub fn is_isotropic(&self) -> bool {
        let g = self.inertia;
        g.max() - g.min() <= ISOTROPY_TOLERANCE * g.max()
    }

    /// The index of the symmetry axis when exactly two principal moments are
    /// equal (to [`ISOTROPY_TOLERANCE`]): the case of
    /// [`crate::closed_form::AxisymmetricGeodesic`].
    pub fn symmetry_axis(&self) -> Option<usize> {
        if self.is_isotropic() {
            return None;
        }
        let g = self.inertia;
        (0..3).find(|&i| {
            let (j, l) = (g[(i + 1) % 3], g[(i + 2) % 3]);
            (j - l).abs() <= ISOTROPY_TOLERANCE * j.max(l)
        })
    }

    /// Euler's coefficients of the torque-free equation (12), see [`euler_coefficients`].
    pub(crate) fn euler_coefficients(&self) -> Vector3<f64> {
        euler_coefficients(&self.inertia)
    }

    /// W = ½tr(G)I − G, the weight of the projection method (section 4.2).
    ///
    /// Each entry ½(Gⱼ + Gₗ − Gᵢ) is summed as ½((max(Gⱼ, Gₗ) − Gᵢ) + min(Gⱼ, Gₗ)):
    /// for a needle such as G = (1, 1, 1e-16), ½tr(G) − 1 rounds to 0 and W's
    /// first two entries would vanish, where the difference is exact.
    pub fn projection_weight(&self) -> Matrix3<f64> {
        let g = self.inertia;
        Matrix3::from_diagonal(&Vector3::from_fn(|i, _| {
            let (j, l) = (g[(i + 1) % 3], g[(i + 2) % 3]);
            0.5 * ((j.max(l) - g[i]) + j.min(l))
        }))
    }
}

/// k = ((G₂ − G₃)/G₁, (G₃ − G₁)/G₂, (G₁ − G₂)/G₃), so that Euler's equation (12),
/// ω̇ = −G⁻¹(ω × Gω), reads ω̇ᵢ = kᵢ ωⱼ ωₗ (i, j, l cyclic); see [`euler_rate`].
///
/// Written with the differences of G rather than as the cross product: for a
/// thin rod (G₃ ≪ G₁ ≈ G₂) the product's z component cancels to rounding noise
/// of size ε·G₁/G₃·‖ω‖², 1e-9 and more for a 1e-8 ratio, which no Newton
/// iteration can push below; the difference G₁ − G₂ is exact when they are close.
pub(crate) fn euler_coefficients(g: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new((g.y - g.z) / g.x, (g.z - g.x) / g.y, (g.x - g.y) / g.z)
}

/// −G⁻¹(ω × Gω) from the coefficients of [`euler_coefficients`]: ω̇ of (12).
#[inline]
pub(crate) fn euler_rate(k: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(k.x * w.y * w.z, k.y * w.z * w.x, k.z * w.x * w.y)
}
