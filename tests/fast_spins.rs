//! Minimum acceleration between fast boundary spins: motions that wind as
//! many turns as the body spins. A torque-free motion (12) has zero covariant
//! acceleration ω̇ + G⁻¹(ω × Gω), so between its own ends it is the minimizer
//! of (19), L_a = 0, however often it turns. Here it comes from the test's own
//! RK4 integration of Euler's equations, and the relaxation must return it,
//! with the homotopy class its sampled path has.
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::*;
use se3_motion::{
    relaxation, Body, BoundaryConditions, Branch, Endpoint, Kind, RelaxationOptions, Trajectory,
};

/// Ends with the given rotations and body spins, and a uniform translation
/// (zero in (19)) alongside.
fn spinning_ends([r0, r1]: [Matrix3<f64>; 2], [w0, w1]: [Vector3<f64>; 2]) -> BoundaryConditions {
    let velocity = Vector3::new(0.3, -0.2, 0.1);
    BoundaryConditions {
        start: Endpoint {
            rotation: r0,
            position: Vector3::zeros(),
            angular_velocity: w0,
            velocity,
        },
        end: Endpoint {
            rotation: r1,
            position: velocity,
            angular_velocity: w1,
            velocity,
        },
    }
}

/// The unit quaternion [x, y, z, w] of a rotation matrix (Shepperd), written here.
fn quaternion(r: &Matrix3<f64>) -> [f64; 4] {
    let t = r.trace();
    let q = if t > 0.0 {
        let s = 2.0 * (1.0 + t).sqrt();
        [
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
            0.25 * s,
        ]
    } else if r[(0, 0)] > r[(1, 1)] && r[(0, 0)] > r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
        [
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(2, 1)] - r[(1, 2)]) / s,
        ]
    } else if r[(1, 1)] > r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]).sqrt();
        [
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]).sqrt();
        [
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        ]
    };
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    q.map(|c| c / n)
}

fn dot(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The unit quaternion of a path's last rotation, lifted continuously along it
/// from its first rotation's.
fn lifted_end(path: &[Matrix3<f64>]) -> [f64; 4] {
    let mut lift = quaternion(&path[0]);
    for r in &path[1..] {
        let q = quaternion(r);
        lift = if dot(&lift, &q) >= 0.0 {
            q
        } else {
            q.map(|c| -c)
        };
    }
    lift
}

/// The homotopy class of a sampled path of rotations: lifted continuously to
/// unit quaternions from R(0)'s, it ends at the lift of R(1) that the short
/// geodesic from R(0) reaches (the short class) or at its negative.
fn class_of(path: &[Matrix3<f64>]) -> Branch {
    let (r0, r1) = (path[0], path[path.len() - 1]);
    // The short geodesic R(0)exp(t·log(R(0)ᵀR(1))), lifted the same way.
    let short = log(&(r0.transpose() * r1));
    let geodesic: Vec<_> = (0..=64)
        .map(|k| r0 * rodrigues(&(short * (f64::from(k) / 64.0))))
        .collect();
    if dot(&lifted_end(path), &lifted_end(&geodesic)) > 0.0 {
        Branch::Short
    } else {
        Branch::Long
    }
}

/// The relaxation's minimum-acceleration motion, with L_a (19) ≤ `bound`
/// and its poses within 1e-7 rad of `rotations` (at t = k/(n − 1)), reported
/// in the class its own sampled path has.
fn assert_returns(
    body: &Body,
    boundary: &BoundaryConditions,
    rotations: &[Matrix3<f64>],
    bound: f64,
    case: &str,
) {
    let mut motion = relaxation::solve(
        Kind::MinimumAcceleration,
        body,
        boundary,
        &RelaxationOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{case}: {e}"));
    assert_boundary_met(&mut motion, boundary);
    assert!(
        motion.energy <= bound,
        "{case}: L_a = {:e}, not ≤ {bound:e}",
        motion.energy
    );
    let n = rotations.len();
    let path: Vec<_> = (0..n)
        .map(|k| motion.state(k as f64 / (n - 1) as f64).rotation)
        .collect();
    let worst = path
        .iter()
        .zip(rotations)
        .map(|(a, b)| angle_between(a, b))
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "{case}: {worst:e} rad from the reference");
    assert_eq!(motion.branch, class_of(&path), "{case}: reported class");
}

/// Regression: a cube spinning freely at 10 rad/s about z, ω(0) = ω(1) and
/// R(1) = exp(10ẑ), was returned with L_a = 1895 (a motion wound −1 turns about
/// the relative rotation's axis) instead of its own free spin, L_a = 0 (two
/// turns and 10 − 4π rad more).
#[test]
fn regression_a_fast_free_spin_winds_as_often_as_it_spins() {
    let spin = Vector3::new(0.0, 0.0, 10.0);
    let boundary = spinning_ends([Matrix3::identity(), rodrigues(&spin)], [spin, spin]);
    let rotations: Vec<_> = (0..=100)
        .map(|k| rodrigues(&(spin * (f64::from(k) / 100.0))))
        .collect();
    assert_returns(&cube(), &boundary, &rotations, 1e-12, "10 rad/s about z");
}

/// Torque-free motions over 1 to 6 turns: any axis for G = αI, and within
/// 1e-3 of the spin of a stable principal axis (largest and smallest moment,
/// an axisymmetric body's symmetry axis) for three distinct or two equal
/// moments. A nutation of 1e-2 is out of reach for those bodies: the guess,
/// a cubic deviation from the mean spin's one-parameter subgroup, misses its
/// fast precession and Newton reaches another extremal (README, limits).
#[test]
fn torque_free_motions_between_fast_spins_have_no_acceleration() {
    let mut rng = Rng(0x5b1e);
    let cases: [([f64; 3], &[usize]); 3] = [
        ([4.0, 4.0, 4.0], &[]),
        ([52.0, 4.0, 52.0], &[1, 0]),
        ([1.0, 2.0, 3.0], &[0, 2]),
    ];
    for (g, axes) in cases {
        let body = Body::from_inertia(g, 1.0).unwrap();
        let g = Vector3::from(g);
        for (i, spin) in [7.0, 13.0, 25.0, 38.0].into_iter().enumerate() {
            let r0 = rng.rotation();
            let w0 = match axes.get(i % 2) {
                None => rng.unit() * spin,
                Some(&axis) => {
                    let sign = if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };
                    Vector3::ith(axis, sign * spin) + rng.unit() * (1e-3 * spin)
                }
            };
            let shot = shoot_free_motion(&g, &r0, &w0, 401, 50);
            let (r1, w1) = shot[400];
            let boundary = spinning_ends([r0, r1], [w0, w1]);
            let rotations: Vec<_> = shot.iter().step_by(4).map(|(r, _)| *r).collect();
            // (19) of the exact answer is 0; the mesh's error, relative to the
            // scale G·‖ω‖² of the spin, is far below this.
            let bound = 1e-10 * g.max() * spin * spin;
            assert_returns(
                &body,
                &boundary,
                &rotations,
                bound,
                &format!("G = {g:?}, ω(0) = {w0:?}"),
            );
        }
    }
}

/// Regression: a box (1, 2, 3) tumbling about its largest axis at 5 rad/s,
/// nutating by 0.3 of that: the relaxation found its free motion (L_a = 0) in
/// one class and failed the other, and reported the failure. No motion costs
/// less than zero, so a zero-cost motion now excludes the failed class.
#[test]
fn regression_a_free_motion_is_returned_when_the_other_class_fails() {
    let g = Vector3::new(1.0, 2.0, 3.0);
    let body = Body::from_inertia([1.0, 2.0, 3.0], 1.0).unwrap();
    let r0 = rodrigues(&Vector3::new(
        -0.979124827801859,
        2.582884792940914,
        0.5273850170336398,
    ));
    let w0 = Vector3::new(-0.9125587757029952, -0.990543749741925, 5.660348060294461);
    let shot = shoot_free_motion(&g, &r0, &w0, 401, 50);
    let (r1, w1) = shot[400];
    let boundary = spinning_ends([r0, r1], [w0, w1]);
    let rotations: Vec<_> = shot.iter().step_by(4).map(|(r, _)| *r).collect();
    assert_returns(
        &body,
        &boundary,
        &rotations,
        1e-10 * 3.0 * 25.0,
        "tumbling at 5 rad/s",
    );
}

/// A coaxial spin-up of a body with G = αI, ω from a·e to b·e with
/// R(1) = R(0)exp((a + b)/2·ê): (19) ≥ α‖w(1) − w(0)‖² for any curve (w = Rω,
/// ∫‖ω̇‖² = ∫‖ẇ‖² ≥ ‖∫ẇ‖², Cauchy–Schwarz), attained by the uniform spin-up
/// about e, which therefore is the minimizer.
#[test]
fn a_coaxial_spin_up_costs_exactly_its_lower_bound() {
    let alpha = 4.0;
    let body = Body::from_inertia([alpha; 3], 1.0).unwrap();
    let mut rng = Rng(0xc0a7);
    for (a, b) in [(9.0, 15.0), (20.0, 31.0), (-3.0, 30.0), (40.0, 12.0)] {
        let (r0, e) = (rng.rotation(), rng.unit());
        let turn = |t: f64| r0 * rodrigues(&(e * (a * t + 0.5 * (b - a) * t * t)));
        let boundary = spinning_ends([r0, turn(1.0)], [e * a, e * b]);
        let rotations: Vec<_> = (0..=100).map(|k| turn(f64::from(k) / 100.0)).collect();
        let least = alpha * (b - a) * (b - a);
        assert_returns(
            &body,
            &boundary,
            &rotations,
            least * (1.0 + 1e-9),
            &format!("{a} → {b}"),
        );
        let motion = relaxation::solve(
            Kind::MinimumAcceleration,
            &body,
            &boundary,
            &RelaxationOptions::default(),
        )
        .unwrap();
        assert!(
            motion.energy >= least * (1.0 - 1e-9),
            "{a} → {b}: L_a = {} below the bound {least}",
            motion.energy
        );
    }
}
