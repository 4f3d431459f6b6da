#![cfg(not(target_arch = "wasm32"))]
//! The projection method (section 4.2), checked against an SVD computed here
//! from the paper's M(t), finite differences, the closed form, and invariance.

use nalgebra::{Matrix3, Vector3, SVD};
use proptest::prelude::*;
use se3_motion::closed_form::ClosedFormGeodesic;
use se3_motion::functionals;
use se3_motion::paper::{boundary as paper_boundary, cube, slab};
use se3_motion::projection::Projection;
use se3_motion::{so3, Body, BoundaryConditions, Endpoint, Error, Kind, Trajectory};
use std::f64::consts::PI;

fn build(kind: Kind, body: &Body, bc: &BoundaryConditions) -> se3_motion::Result<Projection> {
    match kind {
        Kind::Geodesic => Projection::geodesic(body, bc),
        Kind::MinimumAcceleration => Projection::minimum_acceleration(body, bc),
    }
}

/// M(t) of section 4.2, written out from the paper.
fn paper_m(kind: Kind, bc: &BoundaryConditions, t: f64) -> Matrix3<f64> {
    let (r0, r1) = (bc.start.rotation, bc.end.rotation);
    match kind {
        Kind::Geodesic => r0 + (r1 - r0) * t,
        Kind::MinimumAcceleration => {
            let m1 = r0 * so3::hat(&bc.start.angular_velocity);
            let rd1 = r1 * so3::hat(&bc.end.angular_velocity);
            let m2 = r0 * -3.0 + r1 * 3.0 - m1 * 2.0 - rd1;
            let m3 = r0 * 2.0 - r1 * 2.0 + m1 + rd1;
            r0 + m1 * t + m2 * (t * t) + m3 * (t * t * t)
        }
    }
}

/// The special orthogonal Procrustes solution by a plain SVD, and the singular values.
fn svd_polar(a: &Matrix3<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    let svd = SVD::new(*a, true, true);
    let mut u = svd.u.unwrap();
    let v_t = svd.v_t.unwrap();
    let sv = svd.singular_values;
    if (u * v_t).determinant() < 0.0 {
        let i = sv.imin();
        u.column_mut(i).neg_mut();
    }
    let r = u * v_t;
    (polish(r, a), sv)
}

/// Newton's method for max tr(RᵀA) on SO(3), written here, from the SVD's
/// rotation: that carries a rounding residual of order ε·σ₁/(σ_i − σ_j) when the
/// singular values cluster (about 1e-12 at the ends of the cube's cubic), and
/// nalgebra's 3×3 SVD is sometimes off by far more (7e-3 rad on a cubic with
/// |ω| ≈ 10 at t = 1, where the answer is R(1) exactly). The SVD picks the
/// maximizer's basin, Newton converges in it.
fn polish(mut r: Matrix3<f64>, a: &Matrix3<f64>) -> Matrix3<f64> {
    for _ in 0..20 {
        let s = r.transpose() * a;
        let sym = (s + s.transpose()) * 0.5;
        let h = Matrix3::identity() * sym.trace() - sym;
        let b = Vector3::new(
            s[(2, 1)] - s[(1, 2)],
            s[(0, 2)] - s[(2, 0)],
            s[(1, 0)] - s[(0, 1)],
        );
        let Some(h_inv) = h
            .try_inverse()
            .filter(|_| h.determinant() > 0.0 && h.trace() > 0.0)
        else {
            return r;
        };
        let step = h_inv * b;
        r *= so3::exp(&step);
        if step.norm() < 1e-15 {
            break;
        }
    }
    r
}

/// The singularity margin of A, σ₂ + sign(det A)·σ₃ from nalgebra's singular
/// values: the least eigenvalue of tr(P)I − P at the Procrustes maximizer, whose
/// P has the eigenvalues σ₁, σ₂ and sign(det A)·σ₃.
fn margin(a: &Matrix3<f64>) -> f64 {
    let mut sv = SVD::new(*a, false, false).singular_values;
    sv.as_mut_slice().sort_by(|x, y| y.total_cmp(x));
    sv[1] + a.determinant().signum() * sv[2]
}

/// The margin at the ends, where A = RW: the sum of W's two smaller entries.
fn end_margin(w: &Matrix3<f64>) -> f64 {
    let d = w.diagonal();
    d.sum() - d.max()
}

/// A floor of the margin over t ∈ [0, 1]: σ₂ and σ₃ are 1-Lipschitz in A (Weyl)
/// and the margin is continuous (σ₃ = 0 where det A changes sign), so between
/// grid points it lies at most 2‖A(t) − A(tᵢ)‖ below its value at tᵢ; for a
/// cubic on 20,000 steps, ‖A(t) − A(tᵢ)‖ ≤ 1.5‖A(tᵢ₊₁) − A(tᵢ)‖ there.
fn margin_floor(kind: Kind, bc: &BoundaryConditions, w: &Matrix3<f64>) -> f64 {
    let n = 20_000;
    let grid: Vec<Matrix3<f64>> = (0..=n)
        .map(|i| paper_m(kind, bc, i as f64 / n as f64) * w)
        .collect();
    grid.windows(2)
        .map(|a| margin(&a[0]) - 3.0 * (a[1] - a[0]).norm())
        .fold(f64::INFINITY, f64::min)
}

/// The reported margin is the least at the samples; or, where the samples are
/// too few to resolve the motion (a search between two of them ran), below
/// that and above the motion's floor. From 31 samples on, the paper's cases are
/// resolved, and it must be the samples' exactly.
fn assert_margin(
    reported: f64,
    at_samples: f64,
    samples: usize,
    floor: impl Fn() -> f64,
    what: &str,
) {
    let tolerance = 1e-12 * at_samples.max(1.0);
    if (reported - at_samples).abs() < tolerance {
        return;
    }
    assert!(
        samples < 31,
        "{what}: {reported} vs {at_samples} at the samples"
    );
    let floor = floor();
    assert!(
        reported < at_samples && reported >= floor - tolerance,
        "{what}: {reported} outside [{floor}, {at_samples}]"
    );
}

fn times(samples: usize) -> impl Iterator<Item = f64> {
    (0..samples).map(move |k| k as f64 / (samples - 1) as f64)
}

fn rotation_error(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    so3::angle_between(a, b)
}

#[test]
fn meets_all_boundary_conditions() {
    let bc = paper_boundary();
    for body in [cube(), slab()] {
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            let mut p = build(kind, &body, &bc).unwrap();
            let s0 = p.state(0.0);
            let s1 = p.state(1.0);
            assert!(rotation_error(&s0.rotation, &bc.start.rotation) < 1e-14);
            assert!(rotation_error(&s1.rotation, &bc.end.rotation) < 1e-13);
            assert!((s0.position - bc.start.position).norm() < 1e-14);
            assert!((s1.position - bc.end.position).norm() < 1e-13);
            if kind == Kind::MinimumAcceleration {
                // With Ṁ(0) = R(0)ω̂(0), the projected ω(0) is ω(0) exactly:
                // (tr W I − W)ω = vee(ω̂W + Wω̂).
                assert!((s0.angular_velocity - bc.start.angular_velocity).norm() < 1e-12);
                assert!((s1.angular_velocity - bc.end.angular_velocity).norm() < 1e-12);
                assert!((s0.velocity - bc.start.velocity).norm() < 1e-14);
                assert!((s1.velocity - bc.end.velocity).norm() < 1e-13);
            } else {
                let dd = bc.end.position - bc.start.position;
                assert!((p.state(1.0).velocity - dd).norm() < 1e-14);
            }
        }
    }
}

#[test]
fn warm_started_polar_equals_the_svd_polar_on_the_paper_cases() {
    let bc = paper_boundary();
    for body in [cube(), slab()] {
        let w = body.projection_weight();
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            for samples in [2, 3, 101, 1001, 10001] {
                let mut p = build(kind, &body, &bc).unwrap();
                let mut min_margin = end_margin(&w);
                for t in times(samples) {
                    let s = p.state(t);
                    let a = paper_m(kind, &bc, t) * w;
                    let (r, _) = svd_polar(&a);
                    min_margin = min_margin.min(margin(&a));
                    assert!(
                        (s.rotation - r).abs().max() < 1e-12,
                        "{kind:?} samples {samples} t {t}: {:e}",
                        (s.rotation - r).abs().max()
                    );
                    assert!(
                        (s.rotation.transpose() * s.rotation - Matrix3::identity()).norm() < 1e-13
                    );
                    assert!((s.rotation.determinant() - 1.0).abs() < 1e-13);
                }
                assert_margin(
                    p.singularity_margin(),
                    min_margin,
                    samples,
                    || margin_floor(kind, &bc, &w),
                    &format!("{kind:?} {samples}"),
                );
            }
        }
    }
}

#[test]
fn angular_velocity_matches_finite_differences_of_the_rotation() {
    let bc = paper_boundary();
    let h = 1e-5;
    for body in [
        cube(),
        slab(),
        Body::from_inertia([1.0, 2.0, 2.5], 3.0).unwrap(),
    ] {
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            let mut p = build(kind, &body, &bc).unwrap();
            let mut fresh = build(kind, &body, &bc).unwrap();
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                let s = p.state(t);
                // Fourth-order central difference of R, then ω̂ = RᵀṘ.
                let mut r = |x: f64| fresh.state(x).rotation;
                let rdot = (r(t - 2.0 * h) * (1.0 / 12.0) - r(t - h) * (2.0 / 3.0)
                    + r(t + h) * (2.0 / 3.0)
                    - r(t + 2.0 * h) * (1.0 / 12.0))
                    / h;
                let w_fd = so3::vee(&(s.rotation.transpose() * rdot));
                assert!(
                    (s.angular_velocity - w_fd).norm() < 1e-8 * (1.0 + w_fd.norm()),
                    "{kind:?} t {t}: {:?} vs {:?}",
                    s.angular_velocity,
                    w_fd
                );
                // ω̇ against a central difference of the exact ω.
                let mut w = |x: f64| fresh.state(x).angular_velocity;
                let w_dot_fd = (w(t - 2.0 * h) * (1.0 / 12.0) - w(t - h) * (2.0 / 3.0)
                    + w(t + h) * (2.0 / 3.0)
                    - w(t + 2.0 * h) * (1.0 / 12.0))
                    / h;
                let w_dot = p.angular_acceleration(t);
                assert!(
                    (w_dot - w_dot_fd).norm() < 1e-7 * (1.0 + w_dot_fd.norm()),
                    "{kind:?} t {t}: {w_dot:?} vs {w_dot_fd:?}"
                );
            }
        }
    }
}

/// Composite Simpson on a uniform grid, written here.
fn simpson_uniform(f: &[f64]) -> f64 {
    let n = f.len() - 1;
    assert!(n % 2 == 0);
    let h = 1.0 / n as f64;
    let inner: f64 = (1..n)
        .map(|i| if i % 2 == 1 { 4.0 * f[i] } else { 2.0 * f[i] })
        .sum();
    h / 3.0 * (f[0] + f[n] + inner)
}

#[test]
fn energy_matches_an_independent_quadrature() {
    // E (11) from ω by finite differences of R(t) and Simpson on 2001 points.
    let bc = paper_boundary();
    let h = 1e-5;
    for body in [cube(), slab()] {
        let mut p = Projection::geodesic(&body, &bc).unwrap();
        let g = body.inertia_matrix();
        let dd = bc.end.position - bc.start.position;
        let density: Vec<f64> = times(2001)
            .map(|t| {
                let r = p.state(t).rotation;
                let lo = (t - h).max(0.0);
                let hi = (t + h).min(1.0);
                let rdot = (p.state(hi).rotation - p.state(lo).rotation) / (hi - lo);
                // One-sided at the ends is only first order: refine with the exact ω there.
                let w = if t == 0.0 || t == 1.0 {
                    p.state(t).angular_velocity
                } else {
                    so3::vee(&(r.transpose() * rdot))
                };
                w.dot(&(g * w)) + body.mass() * dd.norm_squared()
            })
            .collect();
        let reference = simpson_uniform(&density);
        let e = p.energy();
        // The fixed 16 × 8-point Gauss–Legendre rule over the sampled ω(t).
        let mut q = Projection::geodesic(&body, &bc).unwrap();
        let gauss = functionals::integrate(|t| {
            let s = q.state(t);
            functionals::energy_density(&body, &s.angular_velocity, &s.velocity)
        });
        assert!((e - gauss).abs() < 1e-12 * e, "{e} vs {gauss}");
        assert!(
            (e - reference).abs() < 1e-7 * reference,
            "{e} vs {reference}"
        );
    }
}

#[test]
fn acceleration_functional_matches_the_sampled_one() {
    let bc = paper_boundary();
    for body in [cube(), slab()] {
        let p = Projection::minimum_acceleration(&body, &bc).unwrap();
        let mut q = p.clone();
        let ts: Vec<f64> = times(4001).collect();
        let mut w = Vec::new();
        let mut v = Vec::new();
        for &t in &ts {
            let s = q.state(t);
            w.extend_from_slice(s.angular_velocity.as_slice());
            v.extend_from_slice(s.velocity.as_slice());
        }
        let sampled = functionals::acceleration_of_samples(&body, &ts, &w, &v).unwrap();
        let e = p.energy();
        assert!((e - sampled).abs() < 1e-8 * e, "{e} vs {sampled}");
    }
}

#[test]
fn slab_projection_geodesic_beats_the_bi_invariant_curve() {
    // The bi-invariant curve ignores the anisotropy of G; the projection uses W.
    let bc = paper_boundary();
    let body = slab();
    let projection = Projection::geodesic(&body, &bc).unwrap().energy();
    let bi = ClosedFormGeodesic::bi_invariant(&body, &bc)
        .unwrap()
        .energy();
    assert!(projection < bi, "{projection} vs {bi}");
}

#[test]
fn isotropic_projection_geodesic_is_the_closed_form_path_reparameterized() {
    // For G = αI, polar((1 − t)I + tQ) = exp(ψ(t) n̂) with
    // ψ(t) = atan2(t sin θ, 1 − t + t cos θ): the same path as the closed form
    // R(0)exp(tθn̂), traversed at a different rate except at t = 0, ½, 1. This is
    // the paper's "no noticeable difference"; the closed form has the lower energy.
    let base = so3::exp(&Vector3::new(0.4, -1.0, 2.0));
    let n = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    for theta in [1e-9, 0.3, PI * 14f64.sqrt() / 6.0, 3.0, PI - 1e-5] {
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(base, Vector3::zeros()),
            end: Endpoint::at_rest(base * so3::exp(&(n * theta)), Vector3::new(1.0, 2.0, 3.0)),
        };
        let mut p = Projection::geodesic(&cube(), &bc).unwrap();
        let mut c = ClosedFormGeodesic::new(&cube(), &bc).unwrap();
        for t in times(41) {
            let psi = (t * theta.sin()).atan2(1.0 - t + t * theta.cos());
            let expected = base * so3::exp(&(n * psi));
            let s = p.state(t);
            assert!(
                rotation_error(&s.rotation, &expected) < 1e-9,
                "θ {theta} t {t}"
            );
            if t == 0.5 {
                assert!(rotation_error(&s.rotation, &c.state(t).rotation) < 1e-9);
            }
        }
        // At t = ½, W = 2I: M(½)W has the singular values 2·{1, cos(θ/2), cos(θ/2)}
        // and det > 0, so the margin is 4 cos(θ/2).
        assert!((p.singularity_margin() - 4.0 * (0.5 * theta).cos()).abs() < 1e-10);
        let (ep, ec) = (p.energy(), c.energy());
        assert!(ep >= ec * (1.0 - 1e-12), "θ {theta}: {ep} < {ec}");
        if theta > 1.0 {
            assert!(ep > ec * 1.001, "θ {theta}: {ep} vs {ec}");
        }
    }
}

#[test]
fn half_turn_is_rejected_where_m_is_singular_at_the_middle() {
    let axis = Vector3::new(-2.0, 1.0, 2.0) / 3.0;
    for angle in [PI, PI - 1e-7] {
        let mut bc = paper_boundary();
        bc.end.rotation = bc.start.rotation * so3::exp(&(axis * angle));
        let mut resting = bc;
        resting.start.angular_velocity = Vector3::zeros();
        resting.end.angular_velocity = Vector3::zeros();
        for (kind, bc) in [(Kind::Geodesic, &bc), (Kind::MinimumAcceleration, &resting)] {
            match build(kind, &slab(), bc) {
                Err(e @ Error::InvalidInput { .. }) => assert_eq!(e.field(), "end.rotation"),
                other => panic!("expected end.rotation error, got {other:?}"),
            }
        }
        // Without spin the anisotropic minimum acceleration has no method left:
        // the message must not send the user to the relaxation alone.
        let message = build(Kind::MinimumAcceleration, &slab(), &resting)
            .unwrap_err()
            .to_string();
        assert!(message.contains("spin an end"), "{message}");
    }
}

#[test]
fn regression_a_spinning_minimum_acceleration_half_turn_is_projected() {
    // Review of session 14: with spin at the ends the cubic M(½) is regular,
    // yet the half-turn was rejected (telling the user to take the relaxation,
    // which does not solve (20) for this body).
    let body = Body::from_inertia([1.0, 2.0, 2.5], 1.0).unwrap();
    let mut bc = paper_boundary();
    bc.start.rotation = Matrix3::identity();
    bc.end.rotation = so3::exp(&Vector3::new(PI, 0.0, 0.0));
    bc.start.angular_velocity = Vector3::new(0.3, 1.0, -0.5);
    bc.end.angular_velocity = Vector3::new(0.2, -0.4, 1.0);
    let mut p = Projection::minimum_acceleration(&body, &bc).expect("projected");
    let w = body.projection_weight();
    for t in times(101) {
        let (expected, _) = svd_polar(&(paper_m(Kind::MinimumAcceleration, &bc, t) * w));
        let error = rotation_error(&p.state(t).rotation, &expected);
        assert!(
            error < 1e-9,
            "t = {t}: {error:e} rad from the SVD's polar factor"
        );
    }
    assert!(rotation_error(&p.state(1.0).rotation, &bc.end.rotation) < 1e-12);
    assert!(p.singularity_margin() > 1e-3, "{}", p.singularity_margin());
}

#[test]
fn regression_a_tiny_or_huge_bodys_projection_is_its_unit_bodys() {
    // Review of session 14: G = 1e-200·I missed both end rotations (by 1.6 and
    // 2 rad), the polar steps' products underflowing. W's scale does not change
    // R(t), so every pose must be the unit body's, and σ_min scale with G.
    let bc = paper_boundary();
    for (unit, factor) in [
        ([1.0, 1.0, 1.0], 1e-200),
        ([1.0, 2.0, 2.5], 1e-300),
        ([52.0, 4.0, 52.0], 1e-150),
        ([1.0, 2.0, 2.5], 1e250),
    ] {
        let scaled = unit.map(|g| g * factor);
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            let reference = build(kind, &Body::from_inertia(unit, 1.0).unwrap(), &bc).unwrap();
            let tiny = build(kind, &Body::from_inertia(scaled, 1.0).unwrap(), &bc).unwrap();
            let (mut reference, mut tiny) = (reference, tiny);
            for t in times(41) {
                let error = rotation_error(&tiny.state(t).rotation, &reference.state(t).rotation);
                assert!(error < 1e-12, "{scaled:?} {kind:?} t = {t}: {error:e} rad");
            }
            let ratio = tiny.singularity_margin() / (reference.singularity_margin() * factor);
            assert!(
                (ratio - 1.0).abs() < 1e-9,
                "{scaled:?} {kind:?}: σ_min ratio {ratio}"
            );
        }
    }
}

#[test]
fn regression_spins_too_fast_for_the_cubic_in_double_precision_are_refused() {
    // Review of session 14: at |ω(0)| = 1e12 the energy came out 1.2e19 instead
    // of about απ|ω|³/8 = 1.6e36, and R(1) was missed by 6.8e-5 rad, silently.
    let cube = cube();
    for (spin, ok) in [(1e4, true), (1e6, true), (1.1e6, false), (1e12, false)] {
        let mut bc = paper_boundary();
        bc.start.angular_velocity = Vector3::new(spin, 0.0, 0.0);
        match Projection::minimum_acceleration(&cube, &bc) {
            Ok(mut p) if ok => {
                let miss = rotation_error(&p.state(1.0).rotation, &bc.end.rotation);
                assert!(miss < 1e-9, "{spin}: R(1) missed by {miss:e} rad");
                // Near t = 0, M(t) ≈ I + tω̂ and R = Rx(atan ωt): L ≈ απω³/8 (α = 4).
                let expected = 4.0 * PI * spin.powi(3) / 8.0;
                let ratio = p.energy() / expected;
                assert!((ratio - 1.0).abs() < 1e-2, "{spin}: energy ratio {ratio}");
            }
            Err(e @ Error::InvalidInput { .. }) if !ok => {
                assert_eq!(e.field(), "start.angularVelocity")
            }
            other => panic!("{spin}: unexpected {other:?}"),
        }
    }
}

#[test]
fn regression_a_needle_is_refused_by_the_projection_not_projected_wrong() {
    // Review of session 14: G = (1, 1, 1e-16) rounded W to rank 1 and the poses
    // missed both end rotations by π/2, with no error.
    let bc = paper_boundary();
    for g in [1e-16, 4e-16, 1e-300] {
        let needle = Body::from_inertia([1.0, 1.0, g], 1.0).unwrap();
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            match build(kind, &needle, &bc) {
                Err(e @ Error::Unsupported { .. }) => assert_eq!(e.field(), "body.inertia"),
                other => panic!("g = {g}: expected a body.inertia error, got {other:?}"),
            }
        }
    }
    // Just above the floor the ends are met.
    let thin = Body::from_inertia([1.0, 1.0, 1e-15], 1.0).unwrap();
    for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
        let mut p = build(kind, &thin, &bc).unwrap();
        assert!(rotation_error(&p.state(0.0).rotation, &bc.start.rotation) < 1e-12);
        assert!(rotation_error(&p.state(1.0).rotation, &bc.end.rotation) < 1e-12);
    }
}

#[test]
fn bad_boundary_data_is_rejected_with_its_field() {
    let mut bc = paper_boundary();
    bc.start.angular_velocity.z = f64::NAN;
    let e = Projection::minimum_acceleration(&slab(), &bc).unwrap_err();
    assert_eq!(e.field(), "start.angularVelocity");
    let mut bc = paper_boundary();
    bc.end.velocity.x = f64::INFINITY;
    assert_eq!(
        Projection::geodesic(&slab(), &bc).unwrap_err().field(),
        "end.velocity"
    );
    let mut bc = paper_boundary();
    bc.end.rotation[(2, 2)] += 1e-3;
    assert_eq!(
        Projection::geodesic(&slab(), &bc).unwrap_err().field(),
        "end.rotation"
    );
}

#[test]
fn near_half_turn_geodesic_reports_its_near_singularity() {
    // θ = π − 1e-5: M(½) = ½(I + Q) has singular values 1, cos(θ/2), cos(θ/2).
    let axis = Vector3::new(0.0, 0.6, 0.8);
    let theta = PI - 1e-5;
    let bc = BoundaryConditions {
        start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
        end: Endpoint::at_rest(so3::exp(&(axis * theta)), Vector3::zeros()),
    };
    let body = slab();
    let w = body.projection_weight();
    let mut p = Projection::geodesic(&body, &bc).unwrap();
    let mut expected = end_margin(&w);
    for t in times(101) {
        let s = p.state(t);
        let a = paper_m(Kind::Geodesic, &bc, t) * w;
        let (r, _) = svd_polar(&a);
        expected = expected.min(margin(&a));
        assert!(s.angular_velocity.iter().all(|x| x.is_finite()));
        assert!(rotation_error(&s.rotation, &r) < 1e-7, "t {t}");
    }
    assert!(expected < 1e-4);
    assert!((p.singularity_margin() - expected).abs() < 1e-12);
    // The two sweeps meet at the near-singular middle, where the paired step
    // gives way to the scalar one and back.
    for samples in [101, 1001] {
        let mut q = Projection::geodesic(&body, &bc).unwrap();
        let mut expected = end_margin(&w);
        for (s, t) in uniform_states(&mut q, samples, false)
            .iter()
            .zip(times(samples))
        {
            let a = paper_m(Kind::Geodesic, &bc, t) * w;
            let (r, _) = svd_polar(&a);
            expected = expected.min(margin(&a));
            assert!(s.angular_velocity.iter().all(|x| x.is_finite()));
            assert!(
                rotation_error(&s.rotation, &r) < 1e-7,
                "samples {samples} t {t}"
            );
        }
        assert!((q.singularity_margin() - expected).abs() < 1e-12);
    }
}

/// ∫ ωᵀGω dt of the projection's rotation, computed here: R(t) by the SVD
/// polar of the paper's M(t)W, ω from the relative rotation of neighbouring
/// points (ω̂ ≈ log(R_iᵀR_(i+1))/Δt), midpoint rule on a grid graded
/// geometrically (400 points a decade) towards t = ½ down to 1e-12 from it.
fn rotational_energy_by_svd(body: &Body, bc: &BoundaryConditions) -> f64 {
    let w = body.projection_weight();
    let g = body.inertia_matrix();
    let mut grid = vec![0.0, 0.5, 1.0];
    for k in 0..=(400 * 12) {
        let d = 0.5 * 10f64.powf(-(k as f64) / 400.0);
        grid.extend([0.5 - d, 0.5 + d]);
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let rotation = |t: f64| svd_polar(&(paper_m(Kind::Geodesic, bc, t) * w)).0;
    let mut total = 0.0;
    let mut previous = rotation(grid[0]);
    for pair in grid.windows(2) {
        let next = rotation(pair[1]);
        let omega = so3::log(&(previous.transpose() * next)) / (pair[1] - pair[0]);
        total += omega.dot(&(g * omega)) * (pair[1] - pair[0]);
        previous = next;
    }
    total
}

/// Regression: within about 1e-5 rad of a half-turn R(t) turns through π near
/// t = ½ in a time of the order of π − θ, far less than the gap between the
/// Clenshaw–Curtis nodes. When translation dominated the energy, both
/// quadrature levels agreed without that peak and it was dropped: E = 100
/// instead of 104.19 for the first case, and the rotational 2.3e6 lost from
/// 1e12 in the second.
#[test]
fn energy_resolves_the_peak_near_a_half_turn() {
    let axis = Vector3::new(0.0, 1.0, 0.0);
    for (inertia, mass, off) in [
        ([1e-6, 1e-6, 1e-6], 1.0, 2.5e-6),
        ([4.0, 4.0, 4.0], 1e10, 1e-5),
        ([52.0, 4.0, 52.0], 12.0, 1e-4),
    ] {
        let body = Body::from_inertia(inertia, mass).unwrap();
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
            end: Endpoint::at_rest(so3::exp(&(axis * (PI - off))), Vector3::new(10.0, 0.0, 0.0)),
        };
        let translation = mass * 100.0;
        let rotational = rotational_energy_by_svd(&body, &bc);
        let e = Projection::geodesic(&body, &bc).unwrap().energy();
        assert!(
            ((e - translation) - rotational).abs() < 1e-4 * rotational,
            "G {inertia:?} m {mass}: E − translation = {} vs {rotational}",
            e - translation
        );
    }
}

/// A planar minimum-acceleration cubic, rotations about z: with G = diag(g, g, g₃)
/// the xy block of M(t)W is w·m(t) for the complex cubic
/// m(t) = h₀₀ + ik₀h₁₀ + e^{iθ}(h₀₁ + ik₁h₁₁) (Hermite basis, ω = (0, 0, k) at
/// the ends), and the projection's rotation is R_z(arg m(t)): ω = Im(ṁ/m),
/// ω̇ = Im(m̈/m − (ṁ/m)²), with no polar decomposition. k₀, k₁ put a zero of m
/// at t* = 0.379, between the Clenshaw–Curtis nodes 0.355 and 0.402, and k₀ + δ
/// moves it off by about δ: a peak of ω of width ~δ far from any node.
#[test]
fn acceleration_resolves_a_near_singular_pose_between_nodes() {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let add = |a: C, b: C| (a.0 + b.0, a.1 + b.1);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    // The Hermite basis h₀₀, h₁₀, h₀₁, h₁₁ and its first two derivatives.
    let hermite = |t: f64, order: usize| -> [f64; 4] {
        let (t2, t3) = (t * t, t * t * t);
        match order {
            0 => [
                2.0 * t3 - 3.0 * t2 + 1.0,
                t3 - 2.0 * t2 + t,
                3.0 * t2 - 2.0 * t3,
                t3 - t2,
            ],
            1 => [
                6.0 * t2 - 6.0 * t,
                3.0 * t2 - 4.0 * t + 1.0,
                6.0 * t - 6.0 * t2,
                3.0 * t2 - 2.0 * t,
            ],
            _ => [12.0 * t - 6.0, 6.0 * t - 4.0, 6.0 - 12.0 * t, 6.0 * t - 2.0],
        }
    };
    let (t_star, theta): (f64, f64) = (0.379, 2.5);
    let e = (theta.cos(), theta.sin());
    // m(t*) = 0: k₀(0, h₁₀) + k₁h₁₁(−sin θ, cos θ) = −(h₀₀ + e^{iθ}h₀₁).
    let h = hermite(t_star, 0);
    let c = add((h[0], 0.0), (e.0 * h[2], e.1 * h[2]));
    let k1 = c.0 / (h[3] * theta.sin());
    let k0_zero = (-c.1 - k1 * h[3] * theta.cos()) / h[1];
    let body = Body::from_inertia([2.0, 2.0, 1.0], 1.0).unwrap();
    for delta in [1e-2, 1e-3, 1e-4] {
        let k0 = k0_zero + delta;
        let m = |t: f64, order: usize| {
            let h = hermite(t, order);
            add((h[0], k0 * h[1]), mul(e, (h[2], k1 * h[3])))
        };
        let density = |t: f64| {
            let (m0, m1, m2) = (m(t, 0), m(t, 1), m(t, 2));
            let q = div(m1, m0);
            let w_dot = add(div(m2, m0), mul((-q.0, -q.1), q)).1;
            let z = |v: f64| Vector3::new(0.0, 0.0, v);
            functionals::acceleration_density(&body, &z(q.1), &z(w_dot), &Vector3::zeros())
        };
        // Panels graded geometrically towards t* from 1e-9 out.
        let mut breakpoints: Vec<f64> = (0..31)
            .map(|j| 1e-9 * 2f64.powi(j))
            .flat_map(|s| [t_star - s, t_star + s])
            .filter(|t| (0.0..=1.0).contains(t))
            .chain([0.0, t_star, 1.0])
            .collect();
        breakpoints.sort_by(f64::total_cmp);
        let reference = functionals::integrate_adaptive_on(density, &breakpoints, 1e-13);
        let endpoint = |theta: f64, k: f64| Endpoint {
            angular_velocity: Vector3::new(0.0, 0.0, k),
            ..Endpoint::at_rest(so3::exp(&Vector3::new(0.0, 0.0, theta)), Vector3::zeros())
        };
        let bc = BoundaryConditions {
            start: endpoint(0.0, k0),
            end: endpoint(theta, k1),
        };
        let energy = Projection::minimum_acceleration(&body, &bc)
            .unwrap()
            .energy();
        // Measured: 1.0e-13, 2.8e-12 and 2.0e-11 relative.
        assert!(
            (energy - reference).abs() < 1e-10 * reference,
            "δ {delta}: {energy} vs {reference}"
        );
    }
}

/// Every state of `sample_uniform` (or of `sample_poses_uniform`), by index,
/// checking that each index comes exactly once with its time.
fn uniform_states(p: &mut Projection, samples: usize, poses_only: bool) -> Vec<se3_motion::State> {
    let mut out: Vec<Option<se3_motion::State>> = vec![None; samples];
    let mut visit = |k: usize, t: f64, s: &se3_motion::State| {
        assert_eq!(t, k as f64 / (samples - 1) as f64);
        assert!(out[k].replace(*s).is_none(), "sample {k} visited twice");
    };
    if poses_only {
        p.sample_poses_uniform(samples, &mut visit);
    } else {
        p.sample_uniform(samples, &mut visit);
    }
    out.into_iter()
        .enumerate()
        .map(|(k, s)| s.unwrap_or_else(|| panic!("sample {k} not visited")))
        .collect()
}

/// The two interleaved sweeps (forward from R(0), backward from R(1), two
/// poses per step in the paired lanes) give the SVD's Procrustes rotation, the
/// single sweep's exact ω, and the exact least margin over the samples.
#[test]
fn two_sweep_sampling_equals_the_svd_polar_and_the_single_sweep() {
    let bc = paper_boundary();
    for body in [cube(), slab()] {
        let w = body.projection_weight();
        for kind in [Kind::Geodesic, Kind::MinimumAcceleration] {
            for samples in [2, 3, 4, 5, 6, 7, 8, 9, 31, 101, 1001, 10001] {
                for poses_only in [false, true] {
                    let mut p = build(kind, &body, &bc).unwrap();
                    let mut single = build(kind, &body, &bc).unwrap();
                    let states = uniform_states(&mut p, samples, poses_only);
                    let mut min_margin = end_margin(&w);
                    for (k, (s, t)) in states.iter().zip(times(samples)).enumerate() {
                        let a = paper_m(kind, &bc, t) * w;
                        let (r, _) = svd_polar(&a);
                        min_margin = min_margin.min(margin(&a));
                        let e = (s.rotation - r).abs().max();
                        assert!(e < 1e-12, "{kind:?} {samples} k {k}: {e:e}");
                        assert!(
                            (s.rotation.transpose() * s.rotation - Matrix3::identity()).norm()
                                < 1e-13
                        );
                        let reference = single.state(t);
                        assert!((s.position - reference.position).norm() < 1e-13);
                        if !poses_only {
                            let scale = 1.0 + reference.angular_velocity.norm();
                            let dw = (s.angular_velocity - reference.angular_velocity).norm();
                            assert!(dw < 1e-11 * scale, "{kind:?} {samples} k {k}: ω {dw:e}");
                            assert!((s.velocity - reference.velocity).norm() < 1e-13);
                        }
                    }
                    assert_margin(
                        p.singularity_margin(),
                        min_margin,
                        samples,
                        || margin_floor(kind, &bc, &w),
                        &format!("{kind:?} {samples}"),
                    );
                }
            }
        }
    }
}

/// The sweeps start from the margin at the middle sample (a cold probe): where the
/// minimum lies elsewhere, the poses below that floor must still lower it, so
/// the reported value stays the exact minimum over the samples.
#[test]
fn middle_probe_keeps_an_off_center_minimum_exact() {
    let fast = Vector3::new(-12.0, 6.0, 0.0);
    // A fast start puts the minimum in the backward sweep's half, a fast end
    // in the forward sweep's.
    for (w0, w1) in [(fast, Vector3::zeros()), (Vector3::zeros(), fast)] {
        let mut bc = paper_boundary();
        bc.start.angular_velocity = w0;
        bc.end.angular_velocity = w1;
        for body in [cube(), slab()] {
            let w = body.projection_weight();
            for samples in [64, 101, 1001] {
                let sv: Vec<f64> = times(samples)
                    .map(|t| margin(&(paper_m(Kind::MinimumAcceleration, &bc, t) * w)))
                    .collect();
                let (argmin, min_sv) = sv
                    .iter()
                    .copied()
                    .enumerate()
                    .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
                let middle = (samples - 1) / 2;
                assert!(
                    argmin.abs_diff(middle) > samples / 20 && min_sv < sv[middle] - 1e-2,
                    "the case must have its minimum away from the middle: {argmin} of {samples}"
                );
                for poses_only in [false, true] {
                    let mut p = build(Kind::MinimumAcceleration, &body, &bc).unwrap();
                    uniform_states(&mut p, samples, poses_only);
                    let reported = p.singularity_margin();
                    assert!(
                        (reported - min_sv.min(end_margin(&w))).abs() < 1e-12 * (1.0 + min_sv),
                        "{samples}: {reported} vs {min_sv}"
                    );
                }
            }
        }
    }
}

#[test]
fn rank_one_interior_pose_is_survived_and_reported() {
    // Planar case: R(1) = rot(z, π/2), ω(0) = ω(1) = (0, 0, −4 cot(π/4)). The xy
    // block of M(½) is ½(1 + e^{iθ}) + (ik/8)(1 − e^{iθ}) = 0 for k = −4 cot(θ/2),
    // so M(½) has rank 1 and the projection is undefined there.
    let w0 = Vector3::new(0.0, 0.0, -4.0);
    let bc = BoundaryConditions {
        start: Endpoint {
            angular_velocity: w0,
            ..Endpoint::at_rest(Matrix3::identity(), Vector3::zeros())
        },
        end: Endpoint {
            angular_velocity: w0,
            ..Endpoint::at_rest(so3::exp(&Vector3::new(0.0, 0.0, PI / 2.0)), Vector3::x())
        },
    };
    let m = paper_m(Kind::MinimumAcceleration, &bc, 0.5);
    let (_, sv) = svd_polar(&m);
    assert!(sv.min() < 1e-15 && sv.max() > 0.5, "{sv:?}");
    for body in [cube(), slab()] {
        let mut p = Projection::minimum_acceleration(&body, &bc).unwrap();
        for t in times(11) {
            let s = p.state(t);
            assert!(s.rotation.iter().all(|x| x.is_finite()));
            // |ω| ≤ 4 along this motion; at the rank-one pose the least-norm
            // solution must stay of that size, not 1/rounding.
            assert!(
                s.angular_velocity.norm() <= 10.0,
                "|ω({t})| = {}",
                s.angular_velocity.norm()
            );
            assert!((s.rotation.transpose() * s.rotation - Matrix3::identity()).norm() < 1e-12);
        }
        assert!(p.singularity_margin() < 1e-12, "{}", p.singularity_margin());
        assert!(p.energy().is_finite());
        for samples in [11, 101] {
            let mut q = Projection::minimum_acceleration(&body, &bc).unwrap();
            for s in uniform_states(&mut q, samples, false) {
                assert!(s.rotation.iter().all(|x| x.is_finite()));
                assert!(
                    s.angular_velocity.norm() <= 10.0,
                    "|ω| = {}",
                    s.angular_velocity.norm()
                );
                assert!((s.rotation.transpose() * s.rotation - Matrix3::identity()).norm() < 1e-12);
            }
            assert!(q.singularity_margin() < 1e-12, "{}", q.singularity_margin());
        }
    }
}

#[test]
fn state_survives_non_finite_times() {
    let mut p = Projection::minimum_acceleration(&slab(), &paper_boundary()).unwrap();
    let before = p.singularity_margin();
    assert!(p.state(f64::NAN).rotation[(0, 0)].is_nan());
    let _ = p.state(f64::INFINITY);
    assert_eq!(p.singularity_margin(), before);
    let s = p.state(0.5);
    let mut fresh = Projection::minimum_acceleration(&slab(), &paper_boundary()).unwrap();
    assert!((s.rotation - fresh.state(0.5).rotation).abs().max() < 1e-12);
}

fn rotation_strategy() -> impl Strategy<Value = Matrix3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64)
        .prop_map(|(x, y, z)| so3::exp(&Vector3::new(x, y, z)))
}

fn vector_strategy(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-scale..scale, -scale..scale, -scale..scale).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A valid rigid body: a box with random edges.
fn body_strategy() -> impl Strategy<Value = Body> {
    (0.2..5.0f64, 0.2..5.0f64, 0.2..5.0f64, 0.5..20.0f64)
        .prop_map(|(a, b, c, m)| Body::from_box([a, b, c], m).unwrap())
}

fn endpoint_strategy() -> impl Strategy<Value = Endpoint> {
    (
        rotation_strategy(),
        vector_strategy(10.0),
        // Up to 12 rad/s: fast ends bend M(t) far from SO(3) (20,000 cases pass).
        vector_strategy(12.0),
        vector_strategy(5.0),
    )
        .prop_map(
            |(rotation, position, angular_velocity, velocity)| Endpoint {
                rotation,
                position,
                angular_velocity,
                velocity,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The warm start lands on the SVD's Procrustes solution wherever that is
    /// well conditioned (σ₂ + sign(det)σ₃ bounded away from 0).
    #[test]
    fn warm_started_polar_equals_the_svd_polar(
        body in body_strategy(), start in endpoint_strategy(), end in endpoint_strategy(),
        cubic in any::<bool>(),
    ) {
        let bc = BoundaryConditions { start, end };
        prop_assume!(so3::angle_between(&start.rotation, &end.rotation) < PI - 1e-3);
        let kind = if cubic { Kind::MinimumAcceleration } else { Kind::Geodesic };
        let w = body.projection_weight();
        let ts: Vec<f64> = times(201).collect();
        let reference: Vec<(Matrix3<f64>, f64, f64)> = ts.iter().map(|&t| {
            let a = paper_m(kind, &bc, t) * w;
            let (r, sv) = svd_polar(&a);
            let mut sorted = [sv[0], sv[1], sv[2]];
            sorted.sort_by(|x, y| y.total_cmp(x));
            let gap = sorted[1] + a.determinant().signum() * sorted[2];
            (r, gap, gap / sorted[0])
        }).collect();
        prop_assume!(reference.iter().all(|x| x.2 > 1e-2));
        let mut p = build(kind, &body, &bc).unwrap();
        for (t, (r, _, _)) in ts.iter().zip(&reference) {
            let s = p.state(*t);
            prop_assert!((s.rotation - r).abs().max() < 1e-12,
                "t {}: {:e}", t, (s.rotation - r).abs().max());
        }
        let min_sv = reference.iter().map(|x| x.1).fold(end_margin(&w), f64::min);
        prop_assert!((p.singularity_margin() - min_sv).abs() < 1e-12 * (1.0 + min_sv),
            "{} vs {}", p.singularity_margin(), min_sv);
        let mut q = build(kind, &body, &bc).unwrap();
        for (k, (s, (r, _, _))) in uniform_states(&mut q, 201, false).iter().zip(&reference).enumerate() {
            prop_assert!((s.rotation - r).abs().max() < 1e-12,
                "two sweeps, k {}: {:e}", k, (s.rotation - r).abs().max());
        }
        prop_assert!((q.singularity_margin() - min_sv).abs() < 1e-12 * (1.0 + min_sv),
            "two sweeps: {} vs {}", q.singularity_margin(), min_sv);
        // The poses-only path, which writes the matrices straight from the sweeps' lanes.
        let method = se3_motion::MethodChoice::Projection;
        let problem = se3_motion::Problem::new(kind, body, bc)
            .and_then(|p| p.with_method(method))
            .and_then(|p| p.with_samples(201));
        if let Ok(problem) = problem {
            let mut poses = vec![f64::NAN; 16 * 201];
            let summary = se3_motion::solve_poses_into(&problem, &mut poses).unwrap();
            for (k, (r, _, _)) in reference.iter().enumerate() {
                let pose = &poses[16 * k..16 * k + 16];
                let written = Matrix3::new(
                    pose[0], pose[4], pose[8], pose[1], pose[5], pose[9], pose[2], pose[6], pose[10],
                );
                prop_assert!((written - r).abs().max() < 1e-12,
                    "poses only, k {}: {:e}", k, (written - r).abs().max());
                prop_assert_eq!([pose[3], pose[7], pose[11], pose[15]], [0.0, 0.0, 0.0, 1.0]);
            }
            let reported = summary.singularity_margin.unwrap();
            prop_assert!((reported - min_sv).abs() < 1e-12 * (1.0 + min_sv),
                "poses only: {} vs {}", reported, min_sv);
        }
    }

    /// Premultiplying both ends by A₀ = (R₀, d₀) premultiplies the motion; ω is unchanged.
    #[test]
    fn left_invariance(
        body in body_strategy(), start in endpoint_strategy(), end in endpoint_strategy(),
        ra in rotation_strategy(), da in vector_strategy(10.0), cubic in any::<bool>(),
    ) {
        prop_assume!(so3::angle_between(&start.rotation, &end.rotation) < PI - 1e-2);
        let bc = BoundaryConditions { start, end };
        let moved_end = |e: &Endpoint| Endpoint {
            rotation: ra * e.rotation,
            position: ra * e.position + da,
            angular_velocity: e.angular_velocity,
            velocity: ra * e.velocity,
        };
        let moved = BoundaryConditions { start: moved_end(&start), end: moved_end(&end) };
        let kind = if cubic { Kind::MinimumAcceleration } else { Kind::Geodesic };
        let mut p = build(kind, &body, &bc).unwrap();
        let mut q = build(kind, &body, &moved).unwrap();
        for t in times(33) {
            let a = p.state(t);
            let b = q.state(t);
            let scale = 1.0 + a.angular_velocity.norm();
            prop_assume!(a.angular_velocity.norm() < 1e6);
            prop_assert!(rotation_error(&(ra * a.rotation), &b.rotation) < 1e-9);
            prop_assert!((ra * a.position + da - b.position).norm() < 1e-10);
            prop_assert!((ra * a.velocity - b.velocity).norm() < 1e-10);
            prop_assert!((a.angular_velocity - b.angular_velocity).norm() < 1e-8 * scale);
        }
        prop_assert!((p.singularity_margin() - q.singularity_margin()).abs() < 1e-9);
        let (ep, eq) = (p.energy(), q.energy());
        prop_assert!((ep - eq).abs() < 1e-8 * (1.0 + ep), "{} vs {}", ep, eq);
    }
}

/// The energy's Clenshaw–Curtis quadrature (accepted on an extrapolated error
/// estimate) against adaptive Gauss–Kronrod at 1e-13 over the states of a
/// separate single sweep, on random bodies and boundaries (the stress run
/// behind it: 2,051 geodesics, worst 3.2e-12).
#[test]
fn clenshaw_curtis_energy_agrees_with_adaptive_gauss_kronrod_on_random_geodesics() {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut checked = 0;
    for _ in 0..400 {
        let mut v = |s: f64| Vector3::new(uniform(), uniform(), uniform()) * s;
        let edges = v(5.0).map(|x| 0.2 + x.abs());
        let body =
            Body::from_box([edges.x, edges.y, edges.z], 1.0 + 10.0 * v(1.0).x.abs()).unwrap();
        let end = |v: &mut dyn FnMut(f64) -> Vector3<f64>| Endpoint {
            rotation: so3::exp(&v(3.0)),
            position: v(5.0),
            angular_velocity: v(8.0),
            velocity: v(5.0),
        };
        let bc = BoundaryConditions {
            start: end(&mut v),
            end: end(&mut v),
        };
        let Ok(p) = Projection::geodesic(&body, &bc) else {
            continue; // a relative half-turn
        };
        let mut q = p.clone();
        let reference = functionals::integrate_adaptive(
            |t| {
                let s = q.state(t);
                functionals::energy_density(&body, &s.angular_velocity, &s.velocity)
            },
            1e-13,
        );
        let e = p.energy();
        assert!(
            (e - reference).abs() <= 1e-10 * reference,
            "{e} vs {reference}"
        );
        checked += 1;
    }
    assert!(checked > 300, "{checked}");
}

/// Regression (session 6): a thin rod (G = [5.255, 3.3e-4, 5.2548], so W is
/// nearly of rank one) 1.3e-6 rad outside the half-turn tolerance. At t = ½
/// λ_min(tr(P)I − P) is 1.5e-11 of its trace: the least-norm fallback dropped
/// the direction of the fast turn, so ω(½) came out as (1.45, 1.4e-5, 0.25)
/// instead of about (28, −3.0e6, 17), and the energy as 133.2 instead of
/// 1579.0 (a 40-digit computation gives 1578.97681). Checked here against the
/// SVD quadrature on a grid graded to 1e-12 from t = ½, and ω(½) against ω from
/// the SVD, Ω̂ = V·[(UᵀȦV)ᵢⱼ − (UᵀȦV)ⱼᵢ]/(σᵢ + σⱼ)·Vᵀ (signed σ₃), written here.
/// Regression (review 17): a rod G = (1, 1, 1e-6) turning about its own axis to
/// δ = 2e-6 short of a half-turn. M(t) = (1 − t)I + tR_z(θ) and W are aligned
/// with z, so R(t) = R_z(φ), φ = arg((1 − t) + te^{iθ}), and
/// E = G_z∫φ′² = G_z[β + 2√(β/α)·atan√(β/α)], α = 2sin²(δ/2), β = 1 + cos δ.
/// λ_min(H) is 5e-13 of its trace there, below the factor's definiteness
/// tolerance: the floor that locates the dip of λ_min was 0 on a plateau 4e-4
/// wide around a peak of ω 1e-6 wide, and the energy came out 46% low. The
/// tolerance is the conditioning of such data (README, Accuracy).
#[test]
fn regression_the_energy_of_a_rod_near_a_half_turn_about_its_axis_is_not_missed() {
    for (g, delta) in [
        ([1.0, 1.0, 1e-6], 2e-6),
        ([1e6, 1e6, 1.0], 2e-6),
        ([1.0, 1.0, 1e-6], 1e-5),
        ([1.0, 1.0, 1e-5], 2e-6),
        ([1.0, 1.0, 1e-6], 1e-4),
    ] {
        let body = Body::from_inertia(g, 1.0).unwrap();
        let theta = PI - delta;
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(Matrix3::identity(), Vector3::zeros()),
            end: Endpoint::at_rest(so3::exp(&Vector3::new(0.0, 0.0, theta)), Vector3::zeros()),
        };
        let alpha = 2.0 * (delta / 2.0).sin().powi(2);
        let beta = 1.0 + delta.cos();
        let ratio = (beta / alpha).sqrt();
        let exact = g[2] * (beta + 2.0 * ratio * ratio.atan());
        let energy = Projection::geodesic(&body, &bc).unwrap().energy();
        assert!(
            (energy - exact).abs() < 1e-4 * exact,
            "G = {g:?}, δ = {delta:e}: E = {energy}, exact {exact}"
        );
    }
}

#[test]
fn energy_and_omega_of_a_thin_rod_near_a_half_turn() {
    let body = Body::from_inertia(
        [5.25501721242706, 0.000333286092759112, 5.254812669106601],
        1.0,
    )
    .unwrap();
    let bc = BoundaryConditions {
        start: Endpoint::at_rest(
            so3::exp(&Vector3::new(
                0.17662629529152313,
                -0.0428240405601945,
                0.24133004888979828,
            )),
            Vector3::zeros(),
        ),
        end: Endpoint::at_rest(
            so3::exp(&Vector3::new(
                -2.0206444536279236,
                2.192580936138979,
                -0.08334336703319553,
            )),
            Vector3::new(1.0, 0.0, 0.0),
        ),
    };
    let projection = Projection::geodesic(&body, &bc).unwrap();
    let rotational = rotational_energy_by_svd(&body, &bc);
    let e = projection.energy() - body.mass();
    assert!(
        (e - rotational).abs() < 1e-4 * rotational,
        "E − translation = {e} vs {rotational}"
    );

    let w = body.projection_weight();
    let a = paper_m(Kind::Geodesic, &bc, 0.5) * w;
    let a_dot = (bc.end.rotation - bc.start.rotation) * w;
    let svd = SVD::new(a, true, true);
    let (mut u, v) = (svd.u.unwrap(), svd.v_t.unwrap().transpose());
    let mut sigma = svd.singular_values;
    if u.determinant() * v.determinant() < 0.0 {
        let i = sigma.imin();
        u.column_mut(i).neg_mut();
        sigma[i] = -sigma[i];
    }
    let x = u.transpose() * a_dot * v;
    let mut omega_hat = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            if i != j {
                omega_hat[(i, j)] = (x[(i, j)] - x[(j, i)]) / (sigma[i] + sigma[j]);
            }
        }
    }
    let expected = so3::vee(&(v * omega_hat * v.transpose()));
    let mut sampled = Projection::geodesic(&body, &bc).unwrap();
    let states = uniform_states(&mut sampled, 101, false);
    let omega = states[50].angular_velocity;
    assert!(
        (omega - expected).norm() < 1e-3 * expected.norm(),
        "ω(½) = {omega:?}, from the SVD {expected:?}"
    );
}

/// The numerics review's finding 4: boundaries of fast-spinning minimum-acceleration motions,
/// (ω(0), rotation vector of R(1), ω(1)), R(0) = I, d = 0 → (1, 2, 3) at rest.
fn spinning(body: Body, w0: [f64; 3], r1: [f64; 3], w1: [f64; 3]) -> (Body, BoundaryConditions) {
    let bc = BoundaryConditions {
        start: Endpoint {
            angular_velocity: Vector3::from(w0),
            ..Endpoint::at_rest(Matrix3::identity(), Vector3::zeros())
        },
        end: Endpoint {
            angular_velocity: Vector3::from(w1),
            ..Endpoint::at_rest(so3::exp(&Vector3::from(r1)), Vector3::new(1.0, 2.0, 3.0))
        },
    };
    (body, bc)
}

/// The least margin of the paper's M(t)W over [0, 1], computed here: a grid of
/// 20,001 times, then a ternary search around its lowest point.
fn least_margin_over_the_motion(kind: Kind, bc: &BoundaryConditions, w: &Matrix3<f64>) -> f64 {
    let f = |t: f64| margin(&(paper_m(kind, bc, t) * w));
    let n = 20_000;
    let k = (0..=n)
        .min_by(|&i, &j| f(i as f64 / n as f64).total_cmp(&f(j as f64 / n as f64)))
        .unwrap();
    let (mut lo, mut hi) = (
        (k.max(1) - 1) as f64 / n as f64,
        (k + 1).min(n) as f64 / n as f64,
    );
    for _ in 0..200 {
        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if f(a) < f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    f(0.5 * (lo + hi)).min(f(k as f64 / n as f64))
}

/// The margins that single `state` calls at the samples and the two sweeps
/// (states, and poses only) report; the sweeps' states go to `check` first.
fn margins_of_each_sampler(
    kind: Kind,
    body: &Body,
    bc: &BoundaryConditions,
    samples: usize,
    mut check: impl FnMut(&[se3_motion::State]),
) -> Vec<f64> {
    let mut single = build(kind, body, bc).unwrap();
    for t in times(samples) {
        single.state(t);
    }
    let mut reported = vec![single.singularity_margin()];
    for poses_only in [false, true] {
        let mut p = build(kind, body, bc).unwrap();
        check(&uniform_states(&mut p, samples, poses_only));
        reported.push(p.singularity_margin());
    }
    reported
}

/// F4a: G = 4I spinning at about 10 rad/s. M(t)W reaches σ₂ = σ₃ with det < 0 near
/// t = 0.526, where the Procrustes maximizer turns by π between two samples. The
/// smallest singular value there is 3.6e-3 and the margin at the samples is no
/// smaller than 1e-4, so the motion was returned with its jump and nothing said so.
#[test]
fn regression_a_jump_of_the_procrustes_maximizer_between_samples_shows_as_a_zero_margin() {
    let (body, bc) = spinning(
        Body::from_inertia([4.0, 4.0, 4.0], 1.0).unwrap(),
        [0.06602143477118683, 9.759892760843561, 2.0179470632606673],
        [0.4, -1.0, 1.7],
        [-3.648133049112543, 6.004000089597194, -1.437183566120755],
    );
    let kind = Kind::MinimumAcceleration;
    let w = body.projection_weight();
    let least = least_margin_over_the_motion(kind, &bc, &w);
    assert!(least < 1e-9, "the case must reach the tie: {least:e}");
    // From 11 samples on the steps resolve the motion away from the jump, whose
    // π turn no angular speed at the samples beside it accounts for.
    for samples in [11, 101, 1001] {
        // What an SVD at the samples sees: a π turn between two, no small margin.
        let polars: Vec<_> = times(samples)
            .map(|t| {
                let a = paper_m(kind, &bc, t) * w;
                (svd_polar(&a).0, margin(&a))
            })
            .collect();
        let at_samples = polars.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
        let largest_turn = polars
            .windows(2)
            .map(|x| rotation_error(&x[0].0, &x[1].0))
            .fold(0.0, f64::max);
        if samples >= 101 {
            assert!(
                at_samples > 1e-4 && largest_turn > 3.0,
                "{at_samples:e}, {largest_turn}"
            );
        }
        // Single calls, the two sweeps (states and poses only), and `solve`.
        let mut reported = margins_of_each_sampler(kind, &body, &bc, samples, |states| {
            for (s, (r, _)) in states.iter().zip(&polars) {
                assert!(rotation_error(&s.rotation, r) < 1e-8, "{samples}");
            }
        });
        let problem = se3_motion::Problem::new(kind, body, bc)
            .and_then(|p| p.with_method(se3_motion::MethodChoice::Projection))
            .and_then(|p| p.with_samples(samples))
            .unwrap();
        reported.push(
            se3_motion::solve(&problem)
                .unwrap()
                .singularity_margin
                .unwrap(),
        );
        let mut poses = vec![0.0; 16 * samples];
        let summary = se3_motion::solve_poses_into(&problem, &mut poses).unwrap();
        reported.push(summary.singularity_margin.unwrap());
        for m in reported {
            assert!((0.0..1e-9).contains(&m), "{samples} samples: {m:e}");
        }
    }
}

/// F4b and F4c: the smallest singular value of M(t)W reaches 0 where det M(t)W
/// changes sign, and is 0 throughout for a flat body (G = (2, 1, 1), W of rank 2),
/// both harmless: the maximizer stays unique. The margin is the one computed
/// here at the samples, far from 0.
#[test]
fn regression_a_flat_body_or_a_sign_change_of_det_is_not_reported_singular() {
    let cases = [
        spinning(
            Body::from_inertia([4.0, 4.0, 4.0], 1.0).unwrap(),
            [0.9547054602025755, 0.7674106981595518, -7.905670009847973],
            [1.814382046726577, -0.6893731974256988, -0.2301612821900766],
            [-6.513032011967953, 2.3186082794115492, -4.025477568900974],
        ),
        spinning(
            Body::from_inertia([2.0, 1.0, 1.0], 1.0).unwrap(),
            [1.0, 2.0, 3.0],
            [0.3, 1.1, -0.4],
            [2.0, 1.0, 1.0],
        ),
    ];
    let kind = Kind::MinimumAcceleration;
    for (body, bc) in cases {
        let w = body.projection_weight();
        let samples = 1001;
        let (mut smallest_singular_value, mut expected) = (f64::INFINITY, end_margin(&w));
        for t in times(samples) {
            let a = paper_m(kind, &bc, t) * w;
            smallest_singular_value =
                smallest_singular_value.min(SVD::new(a, false, false).singular_values.min());
            expected = expected.min(margin(&a));
        }
        assert!(
            smallest_singular_value < 3e-3,
            "{smallest_singular_value:e}"
        );
        assert!(expected > 0.5, "{expected}");
        assert!(least_margin_over_the_motion(kind, &bc, &w) > 0.5);
        for poses_only in [false, true] {
            let mut p = build(kind, &body, &bc).unwrap();
            uniform_states(&mut p, samples, poses_only);
            let reported = p.singularity_margin();
            assert!(
                (reported - expected).abs() < 1e-12 * expected,
                "{reported} vs {expected}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever the spins, the reported margin is no lower than a floor of the
    /// motion's, computed here on a fine grid, and no higher than at the samples:
    /// lower only where it searched between two samples.
    #[test]
    fn the_margin_lies_between_the_motions_least_and_the_samples_least(
        body in body_strategy(), start in endpoint_strategy(), end in endpoint_strategy(),
        samples in prop_oneof![Just(11usize), Just(101), Just(1001)],
    ) {
        let bc = BoundaryConditions { start, end };
        let kind = Kind::MinimumAcceleration;
        let w = body.projection_weight();
        let at_samples = times(samples)
            .map(|t| margin(&(paper_m(kind, &bc, t) * w)))
            .fold(end_margin(&w), f64::min);
        let least = margin_floor(kind, &bc, &w);
        let tolerance = 1e-12 * w.norm();
        for poses_only in [false, true] {
            let mut p = build(kind, &body, &bc).unwrap();
            uniform_states(&mut p, samples, poses_only);
            let reported = p.singularity_margin();
            prop_assert!(reported <= at_samples + tolerance, "{} > {}", reported, at_samples);
            prop_assert!(reported >= least - tolerance, "{} < {}", reported, least);
        }
    }
}

/// Review 15, F2: a flat body (G₁ = G₂ + G₃, W of rank 2). The cold start's SVD
/// built U's third column from rounding noise, so pose 5 of 11 was no rotation
/// (‖RᵀR − I‖ = 0.985, det 0.17), and the single sweep carried it on to t = 1.
#[test]
fn regression_a_flat_bodys_poses_are_rotations_after_a_cold_start() {
    let rotation = |v: [f64; 3]| so3::exp(&Vector3::from(v));
    let bc = BoundaryConditions {
        start: Endpoint {
            angular_velocity: Vector3::new(
                -0.823169904118628,
                -1.16749934659383,
                -0.2267534981664987,
            ),
            ..Endpoint::at_rest(
                rotation([1.8475512367099316, -1.1178152385814624, -1.8242934473098817]),
                Vector3::zeros(),
            )
        },
        end: Endpoint {
            angular_velocity: Vector3::new(
                -2.768996159534459,
                -2.577993041660449,
                2.7619197071413746,
            ),
            ..Endpoint::at_rest(
                rotation([
                    0.00861590146817459,
                    1.6306633614278074,
                    -0.01586933176473382,
                ]),
                Vector3::zeros(),
            )
        },
    };
    let body = Body::from_inertia(
        [2.7823231679586398, 1.570926133530439, 1.211397034428201],
        1.0,
    )
    .unwrap();
    let kind = Kind::MinimumAcceleration;
    let w = body.projection_weight();
    assert!(w.diagonal().min().abs() < 1e-14, "{w}");
    let expected: Vec<Matrix3<f64>> = times(11)
        .map(|t| svd_polar(&(paper_m(kind, &bc, t) * w)).0)
        .collect();
    let mut single = build(kind, &body, &bc).unwrap();
    let singles: Vec<Matrix3<f64>> = times(11).map(|t| single.state(t).rotation).collect();
    for poses_only in [false, true] {
        let mut p = build(kind, &body, &bc).unwrap();
        let swept: Vec<Matrix3<f64>> = uniform_states(&mut p, 11, poses_only)
            .iter()
            .map(|s| s.rotation)
            .collect();
        for (k, ((a, b), r)) in singles.iter().zip(&swept).zip(&expected).enumerate() {
            for q in [a, b] {
                assert!(
                    (q.transpose() * q - Matrix3::identity()).norm() < 1e-13,
                    "pose {k}"
                );
                assert!((q.determinant() - 1.0).abs() < 1e-13, "pose {k}");
                assert!(
                    rotation_error(q, r) < 1e-9,
                    "pose {k}: {}",
                    rotation_error(q, r)
                );
            }
        }
    }
}

/// Review 15, F1: the pose turned by about π between two samples, but the search
/// between them ran in neither sweep: the backward one came from the side of the
/// dip, where ω (923 rad/s, 1.7e-5 from it) made its predicted step too large to
/// be trusted, and a geodesic's turn fell between the two sweeps' last poses. The
/// margin was the samples' least, 67×, 12× and 2× the motion's.
#[test]
fn regression_a_dip_beside_a_sample_or_between_the_sweeps_is_searched() {
    let endpoint = |r: [f64; 3], d: [f64; 3], w: [f64; 3]| Endpoint {
        angular_velocity: Vector3::from(w),
        ..Endpoint::at_rest(so3::exp(&Vector3::from(r)), Vector3::from(d))
    };
    let (w0, r1) = (
        [0.06602143477118683, 9.759892760843561, 2.0179470632606673],
        [0.4, -1.0, 1.7],
    );
    // F4a's problem with ω(1) changed in its last digits: the tie becomes a dip.
    let spinning = |samples: usize, w1: [f64; 3]| {
        let start = endpoint([0.0; 3], [0.0; 3], w0);
        (
            Kind::MinimumAcceleration,
            samples,
            start,
            endpoint(r1, [1.0, 2.0, 3.0], w1),
        )
    };
    let cases = [
        spinning(
            3001,
            [-3.648133049112543, 6.004000089597194, -1.4371979379564164],
        ),
        spinning(
            5000,
            [-3.648497862417454, 6.004000089597194, -1.437183566120755],
        ),
        (
            Kind::Geodesic,
            5000,
            endpoint(
                [0.7655308859928956, -1.3047059936845924, 2.6196822062015985],
                [0.0; 3],
                [0.0; 3],
            ),
            endpoint(
                [1.7153186947989674, 0.7517113952458692, -0.21878890420388525],
                [1.0, 2.0, 3.0],
                [0.0; 3],
            ),
        ),
    ];
    let body = Body::from_inertia([4.0, 4.0, 4.0], 1.0).unwrap();
    let w = body.projection_weight();
    for (kind, samples, start, end) in cases {
        let bc = BoundaryConditions { start, end };
        let least = least_margin_over_the_motion(kind, &bc, &w);
        let at_samples = times(samples)
            .map(|t| margin(&(paper_m(kind, &bc, t) * w)))
            .fold(end_margin(&w), f64::min);
        assert!(
            at_samples > 1.9 * least,
            "{kind:?}: {at_samples:e} vs {least:e}"
        );
        let reported = margins_of_each_sampler(kind, &body, &bc, samples, |_| {});
        for m in reported {
            let ratio = m / least;
            assert!(
                (0.999_999..1.001).contains(&ratio),
                "{kind:?} {samples}: {m:e} vs {least:e}"
            );
        }
    }
}
