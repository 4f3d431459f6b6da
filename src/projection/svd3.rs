//! The singular value decomposition of a 3×3 matrix by one-sided Jacobi
//! (Hestenes): plane rotations make the columns of A V orthogonal, so
//! A V = U Σ. Accurate to a few ulps relative to ‖A‖, and much smaller in
//! the .wasm than a general SVD; the projection needs it only for cold starts
//! and degenerate poses.

use nalgebra::{Matrix3, Vector3};

/// Column pairs with |cos| of their angle below this many ε are orthogonal.
const SETTLED: f64 = 8.0;

/// Sweeps over the three column pairs before giving up (each sweep roughly
/// squares the off-orthogonality; 3×3 matrices settle in 4–6).
const MAX_SWEEPS: usize = 30;

/// A = U diag(σ) Vᵀ with U, V orthogonal and σ ≥ 0 (unordered). `None` for
/// non-finite input or if the rotations do not settle.
// Out of line: three callers, all cold (the .wasm size).
#[inline(never)]
pub(super) fn svd3(a: &Matrix3<f64>) -> Option<(Matrix3<f64>, Vector3<f64>, Matrix3<f64>)> {
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let mut b = *a;
    let mut v = Matrix3::identity();
    // Columns this small are zero to working precision: nothing to orthogonalize.
    let negligible = (f64::EPSILON * a.norm()).powi(2);
    let mut settled = false;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let alpha = b.column(p).norm_squared();
            let beta = b.column(q).norm_squared();
            let gamma = b.column(p).dot(&b.column(q));
            // Rounding leaves |γ| of a few ε·√(αβ) after a rotation; a tighter
            // test could rotate back and forth forever.
            if alpha.min(beta) <= negligible
                || gamma.abs() <= SETTLED * f64::EPSILON * (alpha * beta).sqrt()
            {
                continue;
            }
            rotated = true;
            // tan of the angle that makes columns p and q orthogonal, the smaller root.
            let zeta = (beta - alpha) / (2.0 * gamma);
            let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = c * t;
            for m in [&mut b, &mut v] {
                let (mp, mq) = (m.column(p).into_owned(), m.column(q).into_owned());
                m.set_column(p, &(mp * c - mq * s));
                m.set_column(q, &(mp * s + mq * c));
            }
        }
        if !rotated {
            settled = true;
            break;
        }
    }
    if !settled {
        return None;
    }
    let sigma = Vector3::new(b.column(0).norm(), b.column(1).norm(), b.column(2).norm());
    let floor = f64::EPSILON * sigma.max();
    // U's columns: the normalized columns of AV for the two larger σ, and their
    // cross product for the smallest, signed as its own column. Normalizing that
    // column instead fails where σ is rounding noise above the floor (a flat
    // body's M(t)W, rank 2): its direction is then noise, U is not orthogonal,
    // and neither is the Procrustes R built from it.
    let small = sigma.imin();
    let (i, j) = ((small + 1) % 3, (small + 2) % 3);
    let mut u = Matrix3::zeros();
    if sigma[i] > floor && sigma[j] > floor {
        let ui = b.column(i) / sigma[i];
        let bj = b.column(j) - ui * ui.dot(&b.column(j));
        let uj = bj.normalize();
        let cross = ui.cross(&uj);
        let sign = if cross.dot(&b.column(small)) < 0.0 {
            -1.0
        } else {
            1.0
        };
        u.set_column(i, &ui);
        u.set_column(j, &uj);
        u.set_column(small, &(cross * sign));
        return Some((u, sigma, v));
    }
    // Rank one or zero: the known column (if any) completed to an orthonormal basis.
    let first = (0..3).find(|&k| sigma[k] > floor);
    let e = first.map_or_else(Vector3::x, |k| b.column(k) / sigma[k]);
    let [f, g] = super::smallest_eigenpair::orthonormal_complement(&e);
    let mut rest = [e, f, g].into_iter().skip(usize::from(first.is_some()));
    for k in 0..3 {
        if Some(k) == first {
            u.set_column(k, &e);
        } else {
            u.set_column(k, &rest.next().unwrap_or(g));
        }
    }
    Some((u, sigma, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The decomposition is orthogonal, reconstructs A, and its singular values
    /// match `expected` (sorted ascending) to `tolerance`·‖A‖.
    fn check_against(a: &Matrix3<f64>, expected: [f64; 3], tolerance: f64) {
        let (u, s, v) = svd3(a).expect("settles");
        let scale = a.norm().max(1e-300);
        assert!((u * Matrix3::from_diagonal(&s) * v.transpose() - a).norm() <= 1e-14 * scale);
        assert!((u.transpose() * u - Matrix3::identity()).norm() < 1e-14);
        assert!((v.transpose() * v - Matrix3::identity()).norm() < 1e-14);
        let mut ours = [s[0], s[1], s[2]];
        ours.sort_by(f64::total_cmp);
        for (x, y) in ours.iter().zip(&expected) {
            assert!(
                (x - y).abs() <= tolerance * scale,
                "{ours:?} vs {expected:?}"
            );
        }
    }

    fn check(a: &Matrix3<f64>) {
        let (u, s, v) = svd3(a).expect("settles");
        let scale = a.norm().max(1e-300);
        assert!((u * Matrix3::from_diagonal(&s) * v.transpose() - a).norm() <= 1e-14 * scale);
        assert!((u.transpose() * u - Matrix3::identity()).norm() < 1e-14);
        assert!((v.transpose() * v - Matrix3::identity()).norm() < 1e-14);
        let reference = nalgebra::SVD::new(*a, false, false).singular_values;
        let (mut ours, mut theirs) = (
            [s[0], s[1], s[2]],
            [reference[0], reference[1], reference[2]],
        );
        ours.sort_by(f64::total_cmp);
        theirs.sort_by(f64::total_cmp);
        for (x, y) in ours.iter().zip(&theirs) {
            assert!((x - y).abs() <= 1e-14 * scale, "{ours:?} vs {theirs:?}");
        }
    }

    #[test]
    fn decomposes_general_rank_deficient_and_clustered_matrices() {
        check(&Matrix3::new(1.0, 2.0, 3.0, -4.0, 5.0, 6.0, 7.0, -8.0, 9.5));
        check(&Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, -1.0, 0.5, 2.0)); // rank 2
        check(&Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 3.0, 6.0, 9.0)); // rank 1
        check(&Matrix3::zeros());
        check(&Matrix3::from_diagonal(&Vector3::new(2.0, 50.0, 2.0)));
        check(&(Matrix3::from_diagonal(&Vector3::new(2.0, 2.0 + 1e-12, 50.0)) * 3.0));
        let r = crate::so3::exp(&Vector3::new(0.3, -1.2, 2.0));
        check(&(r * Matrix3::from_diagonal(&Vector3::new(1e-9, 1.0, 1e9))));
        assert!(svd3(&Matrix3::repeat(f64::NAN)).is_none());
    }

    /// Regression: with a tolerance of exactly ε·√(αβ) the rotations of this
    /// pencil (the shrunk proptest case of the projection's left invariance)
    /// never settled, so the cold start failed and σ_min was reported as 0.
    #[test]
    fn jacobi_sweeps_settle_on_the_left_invariance_pencil() {
        let r0 = Matrix3::from_column_slice(&[
            -0.7658131160794366,
            0.6263209749984044,
            0.14578171187687117,
            0.13285310386351024,
            0.3759016930734641,
            -0.9170866752593969,
            -0.6291902129201744,
            -0.6829494515859509,
            -0.3710791324554834,
        ]);
        let ra = Matrix3::from_column_slice(&[
            -0.9931071467963002,
            0.06343403044790819,
            -0.09856124371803333,
            -0.1171949528403699,
            -0.5508944581228659,
            0.8263054151088794,
            -0.001880960088673625,
            0.8321606934905349,
            0.5545313716991104,
        ]);
        let w = Matrix3::from_diagonal(&Vector3::new(6.896, 22.568, 24.518));
        let (s, e) = (ra * r0, ra);
        for k in 0..=32 {
            let t = f64::from(k) / 32.0;
            check(&((s + (e - s) * t) * w));
        }
    }

    /// Regression (review 15, F2): a flat body's M(t)W has rank 2, and its third
    /// column of AV is rounding noise. Where that noise lay above ε·σ₁, U's column
    /// was the normalized noise, not orthogonal to the others, and a projected
    /// pose was no rotation (‖RᵀR − I‖ = 0.985, det R = 0.17).
    #[test]
    fn regression_u_is_orthogonal_where_the_smallest_singular_value_is_rounding_noise() {
        let mut random = crate::test_random::Xorshift::new(0x2545_f491_4f6c_dd1d);
        let mut uniform = move || random.unit() * 2.0 - 1.0;
        for k in 0..20_000 {
            let mut v = || Vector3::new(uniform(), uniform(), uniform()) * 3.0;
            let (p, q) = (crate::so3::exp(&v()), crate::so3::exp(&v()));
            let noise = [0.0, 1e-17, 3e-16, 1e-15, 1e-14][k % 5];
            let d = Vector3::new(1.0 + uniform().abs(), 0.5 + uniform().abs(), noise);
            let a = p * Matrix3::from_diagonal(&d) * q;
            let (u, s, v) = svd3(&a).expect("settles");
            assert!(
                (u.transpose() * u - Matrix3::identity()).norm() < 1e-14,
                "{k}"
            );
            assert!(
                (u * Matrix3::from_diagonal(&s) * v.transpose() - a).norm() <= 1e-14 * a.norm()
            );
        }
    }

    #[test]
    fn settles_on_many_random_matrices() {
        let mut random = crate::test_random::Xorshift::new(0x9e37_79b9_7f4a_7c15);
        let mut uniform = move || random.unit() * 2.0 - 1.0;
        for _ in 0..20_000 {
            let mut v = || Vector3::new(uniform(), uniform(), uniform()) * 3.0;
            let (p, q) = (crate::so3::exp(&v()), crate::so3::exp(&v()));
            // Singular values known by construction (to the rounding of the product).
            let d = v().map(|x| 10f64.powf(2.0 * x));
            let mut expected = [d[0], d[1], d[2]];
            expected.sort_by(f64::total_cmp);
            check_against(&(p * Matrix3::from_diagonal(&d) * q), expected, 1e-14);
        }
    }
}
