//! The relaxation geodesic (12) with (7), checked against computations that
//! do not use the solver: the closed form of the isotropic case written here,
//! the ODE residual by finite differences of the sampled motion, and a
//! separate RK4 shooting integrator on R (tests/relaxation_support).
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use relaxation_support::*;
use se3_motion::{
    relaxation, Body, BoundaryConditions, Branch, Endpoint, Kind, Kinematics, RelaxationOptions,
    Trajectory,
};
use std::f64::consts::PI;

fn solve(body: &Body, boundary: &BoundaryConditions) -> relaxation::RelaxedMotion {
    relaxation::solve(
        Kind::Geodesic,
        body,
        boundary,
        &RelaxationOptions::default(),
    )
    .unwrap()
}

fn boundary_between(r0: Matrix3<f64>, r1: Matrix3<f64>) -> BoundaryConditions {
    BoundaryConditions {
        start: Endpoint::at_rest(r0, Vector3::new(1.0, -2.0, 0.5)),
        end: Endpoint::at_rest(r1, Vector3::new(4.0, 3.0, -1.0)),
    }
}

/// Checks the relaxation against RK4 shooting from its own ω(0), at
/// `samples` output times: the error at every sample and at R(1).
fn assert_matches_shooting(body: &Body, boundary: &BoundaryConditions, samples: usize, tol: f64) {
    let mut motion = solve(body, boundary);
    let start = motion.state(0.0);
    assert!(angle_between(&start.rotation, &boundary.start.rotation) < 1e-12);
    // 10 000 RK4 steps in all (h = 1e-4), whatever the number of samples.
    let per_sample = (10_000 / (samples - 1)).max(1);
    let shot = shoot_geodesic(
        &body.inertia(),
        &start.rotation,
        &start.angular_velocity,
        samples,
        per_sample,
    );
    let landing = angle_between(&shot[samples - 1], &boundary.end.rotation);
    assert!(landing < tol, "shooting lands {landing:e} rad from R(1)");
    let mut worst: f64 = 0.0;
    for (k, r) in shot.iter().enumerate() {
        let t = k as f64 / (samples - 1) as f64;
        worst = worst.max(angle_between(r, &motion.state(t).rotation));
    }
    assert!(
        worst < tol,
        "samples = {samples}: worst deviation {worst:e} rad"
    );
}

#[test]
fn isotropic_geodesic_equals_the_closed_form() {
    let mut rng = Rng(7);
    let cube = cube();
    for angle in [0.0, 1e-7, 0.3, 1.9, 3.0, 3.1, PI - 1e-4] {
        let r0 = rng.rotation();
        let axis = rng.unit();
        let r1 = r0 * rodrigues(&(axis * angle));
        let boundary = boundary_between(r0, r1);
        let mut motion = solve(&cube, &boundary);
        assert_eq!(motion.branch, Branch::Short);
        // (16)-(18) written here: R(t) = R(0) exp(t ω̂₀), ω₀ = angle·axis.
        let omega0 = axis * angle;
        for k in 0..=100 {
            let t = k as f64 / 100.0;
            let s = motion.state(t);
            let expected = r0 * rodrigues(&(omega0 * t));
            let err = angle_between(&s.rotation, &expected);
            assert!(err < 1e-9, "angle {angle}, t = {t}: {err:e}");
            assert!((s.angular_velocity - omega0).norm() < 1e-9);
            let d = boundary.start.position + (boundary.end.position - boundary.start.position) * t;
            assert!((s.position - d).norm() < 1e-12);
        }
        // And the crate's closed form (geometry's implementation of the same formula).
        if angle < PI - 1e-6 {
            let mut closed =
                se3_motion::closed_form::ClosedFormGeodesic::new(&cube, &boundary).unwrap();
            for k in 0..=50 {
                let t = k as f64 / 50.0;
                let err = angle_between(&closed.state(t).rotation, &motion.state(t).rotation);
                assert!(err < 1e-9, "closed form, angle {angle}, t = {t}: {err:e}");
            }
            assert!((closed.energy() - motion.energy).abs() < 1e-9 * closed.energy().max(1.0));
        }
        let energy = 4.0 * angle * angle
            + 12.0 * (boundary.end.position - boundary.start.position).norm_squared();
        assert!(
            (motion.energy - energy).abs() < 1e-9 * energy.max(1.0),
            "{} vs {energy}",
            motion.energy
        );
    }
}

#[test]
fn isotropic_half_turn_is_rejected() {
    let r1 = rodrigues(&(Vector3::new(0.0, 0.6, 0.8) * PI));
    let err = relaxation::solve(
        Kind::Geodesic,
        &cube(),
        &boundary_between(Matrix3::identity(), r1),
        &RelaxationOptions::default(),
    )
    .unwrap_err();
    assert_eq!(err.field(), "end.rotation");
    assert_eq!(err.code(), "invalid-input");
}

/// ω by a fourth-order central difference of the sampled R(t): ω̂ = RᵀṘ.
fn omega_by_differences(motion: &mut relaxation::RelaxedMotion, t: f64, h: f64) -> Vector3<f64> {
    let r = |m: &mut relaxation::RelaxedMotion, t: f64| m.state(t).rotation;
    let d = (r(motion, t - 2.0 * h) - r(motion, t - h) * 8.0 + r(motion, t + h) * 8.0
        - r(motion, t + 2.0 * h))
        / (12.0 * h);
    let w = r(motion, t).transpose() * d;
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

/// (7) written here with the closed form α(y) = (y/2)cot(y/2).
fn b_times(sigma: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
    let y = sigma.norm();
    let k = hat(sigma);
    let coefficient = if y < 1e-3 {
        1.0 / 12.0
    } else {
        (1.0 - 0.5 * y / (0.5 * y).tan()) / (y * y)
    };
    (Matrix3::identity() + k * 0.5 + k * k * coefficient) * omega
}

#[test]
fn slab_geodesic_satisfies_euler_and_kinematics() {
    let slab = slab();
    let g = slab.inertia();
    let boundary = paper_boundary(Matrix3::identity());
    let mut motion = solve(&slab, &boundary);
    // Derivatives of the fourth-order interpolant are third-order accurate,
    // hence tolerances of a few 1e-6 on rates (the rotation itself is within 1e-7).
    let h = 1e-3;
    for k in 1..40 {
        let t = 0.025 * k as f64;
        let s = motion.state(t);
        let w_fd = omega_by_differences(&mut motion, t, h);
        assert!(
            (w_fd - s.angular_velocity).norm() < 5e-6,
            "t = {t}: ω {w_fd:?} vs {:?}",
            s.angular_velocity
        );
        // (12): ω̇ = −G⁻¹(ω × Gω), ω̇ from differences of the sampled ω.
        let w = |m: &mut relaxation::RelaxedMotion, t: f64| m.state(t).angular_velocity;
        let w_dot = (w(&mut motion, t - 2.0 * h) - w(&mut motion, t - h) * 8.0
            + w(&mut motion, t + h) * 8.0
            - w(&mut motion, t + 2.0 * h))
            / (12.0 * h);
        let om = s.angular_velocity;
        let euler = -om.cross(&om.component_mul(&g)).component_div(&g);
        assert!(
            (w_dot - euler).norm() < 1e-5,
            "t = {t}: {w_dot:?} vs {euler:?}"
        );
        // (7): σ̇ = B(σ)ω with σ = log R (R(0) = I, so ‖σ‖ < π here).
        let sigma = |m: &mut relaxation::RelaxedMotion, t: f64| log(&m.state(t).rotation);
        let s_dot = (sigma(&mut motion, t - 2.0 * h) - sigma(&mut motion, t - h) * 8.0
            + sigma(&mut motion, t + h) * 8.0
            - sigma(&mut motion, t + 2.0 * h))
            / (12.0 * h);
        let sg = sigma(&mut motion, t);
        assert!((s_dot - b_times(&sg, &om)).norm() < 5e-6, "t = {t}");
    }
    assert!(angle_between(&motion.state(1.0).rotation, &boundary.end.rotation) < 1e-12);
}

#[test]
fn slab_geodesic_matches_shooting_at_every_sample() {
    let boundary = paper_boundary(Matrix3::identity());
    for samples in [2, 101, 10_001] {
        assert_matches_shooting(&slab(), &boundary, samples, 1e-6);
    }
}

#[test]
fn geodesics_match_shooting_for_random_rotations_and_bodies() {
    let mut rng = Rng(2024);
    let bodies = [
        Body::from_inertia([1.0, 2.0, 2.5], 1.0).unwrap(),
        slab(),
        Body::from_inertia([3.0, 3.0, 5.9], 2.0).unwrap(),
        Body::from_box([1.0, 2.0, 3.0], 5.0).unwrap(),
    ];
    for (i, body) in bodies.iter().enumerate() {
        for angle in [0.4, 1.5, 2.5, 3.0] {
            let r0 = rng.rotation();
            let r1 = r0 * rodrigues(&(rng.unit() * angle));
            let samples = [2, 101, 10_001][(i + (angle * 10.0) as usize) % 3];
            assert_matches_shooting(body, &boundary_between(r0, r1), samples, 1e-6);
        }
    }
}

#[test]
fn near_half_turn_relative_rotations_work() {
    let mut rng = Rng(99);
    let body = Body::from_inertia([1.0, 2.0, 2.5], 1.0).unwrap();
    for angle in [3.0, 3.1, PI - 1e-3, PI] {
        let r0 = rng.rotation();
        let r1 = r0 * rodrigues(&(rng.unit() * angle));
        assert_matches_shooting(&body, &boundary_between(r0, r1), 101, 1e-6);
    }
}

#[test]
fn slab_geodesic_is_cheaper_than_the_bi_invariant_interpolant() {
    let slab = slab();
    let boundary = paper_boundary(Matrix3::identity());
    let motion = solve(&slab, &boundary);
    // The bi-invariant interpolant (16) written here: ω₀ constant, energy ω₀ᵀGω₀ + m‖Δd‖².
    let omega0 = log(&boundary.end.rotation);
    let bi = omega0.component_mul(&slab.inertia()).dot(&omega0)
        + 12.0 * (boundary.end.position - boundary.start.position).norm_squared();
    assert!(motion.energy < bi, "{} vs {bi}", motion.energy);
    // Energy by an independent quadrature of the sampled ω (composite Simpson, 2000 panels).
    let mut m = motion.clone();
    let n = 2000;
    let mut e = 0.0;
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let w = m.state(t).angular_velocity;
        let weight = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        e += weight * w.component_mul(&slab.inertia()).dot(&w);
    }
    e = e / (3.0 * n as f64)
        + 12.0 * (boundary.end.position - boundary.start.position).norm_squared();
    assert!(
        (e - motion.energy).abs() < 1e-6 * e,
        "{e} vs {}",
        motion.energy
    );
}

#[test]
fn slab_energy_ordering_relaxation_projection_bi_invariant() {
    let slab = slab();
    let boundary = paper_boundary(Matrix3::identity());
    let relaxed = solve(&slab, &boundary);
    let projection = se3_motion::projection::Projection::geodesic(&slab, &boundary).unwrap();
    let bi = se3_motion::closed_form::ClosedFormGeodesic::bi_invariant(&slab, &boundary).unwrap();
    println!(
        "slab energies: relaxation {} projection {} bi-invariant {}",
        relaxed.energy,
        projection.energy(),
        bi.energy()
    );
    assert!(
        relaxed.energy < projection.energy(),
        "{} vs {}",
        relaxed.energy,
        projection.energy()
    );
    assert!(
        projection.energy() < bi.energy(),
        "{} vs {}",
        projection.energy(),
        bi.energy()
    );
}

#[test]
fn truncated_series_reproduces_the_papers_deviation() {
    let slab = slab();
    let boundary = paper_boundary(Matrix3::identity());
    let mut exact = solve(&slab, &boundary);
    let options = RelaxationOptions {
        kinematics: Kinematics::TruncatedSeries,
        ..Default::default()
    };
    let mut series = relaxation::solve(Kind::Geodesic, &slab, &boundary, &options).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=1000 {
        let t = k as f64 / 1000.0;
        worst = worst.max(angle_between(
            &exact.state(t).rotation,
            &series.state(t).rotation,
        ));
    }
    assert!((3.0e-3..4.5e-3).contains(&worst), "deviation {worst:e}");
    // Meanwhile the exact kinematics agree with shooting to 1e-6.
    assert_matches_shooting(&slab, &boundary, 101, 1e-6);
}

#[test]
fn fixed_mesh_is_used_exactly_and_converges_at_fourth_order() {
    let slab = slab();
    let boundary = paper_boundary(Matrix3::identity());
    let fine = RelaxationOptions {
        mesh: Some(641),
        ..Default::default()
    };
    let mut reference =
        relaxation::solve_branch(Kind::Geodesic, &slab, &boundary, &fine, Branch::Short).unwrap();
    let mut errors = Vec::new();
    for m in [11, 21, 41] {
        let options = RelaxationOptions {
            mesh: Some(m),
            ..Default::default()
        };
        let mut motion =
            relaxation::solve_branch(Kind::Geodesic, &slab, &boundary, &options, Branch::Short)
                .unwrap();
        assert_eq!(motion.mesh, m);
        let mut worst: f64 = 0.0;
        for k in 0..=400 {
            let t = k as f64 / 400.0;
            worst = worst.max(angle_between(
                &motion.state(t).rotation,
                &reference.state(t).rotation,
            ));
        }
        errors.push(worst);
    }
    // Halving h divides the error by ~16 (fourth order).
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((12.0..20.0).contains(&ratio), "{errors:?}");
    }
}

#[test]
fn anisotropic_long_branch_is_considered() {
    // A thin rod about to be turned by 3.1 rad about its long axis... the
    // long way round about the cheap axis can win.
    let rod = Body::from_inertia([10.0, 10.0, 0.5], 1.0).unwrap();
    let axis = Vector3::new(1.0, 0.0, 0.2).normalize();
    let boundary = boundary_between(Matrix3::identity(), rodrigues(&(axis * 3.0)));
    let options = RelaxationOptions::default();
    let best = relaxation::solve(Kind::Geodesic, &rod, &boundary, &options).unwrap();
    let short =
        relaxation::solve_branch(Kind::Geodesic, &rod, &boundary, &options, Branch::Short).unwrap();
    let long =
        relaxation::solve_branch(Kind::Geodesic, &rod, &boundary, &options, Branch::Long).unwrap();
    let expected = if long.energy < short.energy {
        Branch::Long
    } else {
        Branch::Short
    };
    assert_eq!(best.branch, expected);
    println!("rod: short {} long {}", short.energy, long.energy);
    assert!((best.energy - short.energy.min(long.energy)).abs() < 1e-9 * best.energy);
}

/// Regression (review of the numerics, session 13): asked for the long way, a
/// body with three distinct moments was turned the long way about the relative
/// axis, 2.5(2π − 0.5)² = 83.61 for a half-radian turn about z, where a near-full
/// turn about its cheap x axis reaches the same end for about 39.58 (the
/// reviewer's RK4 shooting); 28 of 150 random problems came out dearer, up to 20×.
/// Checked here by shooting from the motion's ω(0), and by its quaternions' class.
#[test]
fn regression_the_long_way_of_three_distinct_moments_turns_about_the_cheap_axis() {
    let body = Body::from_inertia([1.0, 2.0, 2.5], 1.0).unwrap();
    let end = rodrigues(&Vector3::new(0.0, 0.0, 0.5));
    let boundary = boundary_between(Matrix3::identity(), end);
    let options = RelaxationOptions::default();
    let mut long =
        relaxation::solve_branch(Kind::Geodesic, &body, &boundary, &options, Branch::Long).unwrap();
    assert_eq!(long.branch, Branch::Long);
    let translation = (boundary.end.position - boundary.start.position).norm_squared();
    let rotational = long.energy - translation;
    let about_z = 2.5 * (2.0 * PI - 0.5_f64).powi(2);
    assert!(
        rotational < 0.5 * about_z,
        "{rotational} against the turn about z's {about_z}"
    );
    // A geodesic: RK4 from (R(0), ω(0)) follows it and lands on R(1).
    let start = long.state(0.0);
    let shot = shoot_geodesic(
        &body.inertia(),
        &start.rotation,
        &start.angular_velocity,
        101,
        100,
    );
    assert!(
        angle_between(&shot[100], &end) < 1e-6,
        "lands {:e} rad off",
        angle_between(&shot[100], &end)
    );
    let worst = (0..=100)
        .map(|k| angle_between(&shot[k], &long.state(k as f64 / 100.0).rotation))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst:e} rad from the shooting");
    // The long class: the quaternion lift of R(t), kept sign-continuous, ends at −q(R(1)).
    let quaternion = |r: &Matrix3<f64>| nalgebra::UnitQuaternion::from_matrix(r).into_inner();
    let mut q = quaternion(&start.rotation);
    for k in 1..=400 {
        let next = quaternion(&long.state(k as f64 / 400.0).rotation);
        q = if next.dot(&q) < 0.0 { -next } else { next };
    }
    assert!(
        q.dot(&quaternion(&end)) < -0.999,
        "ends on the short class's lift"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    /// Left invariance: premultiplying both ends by A₀ gives A₀·A(t).
    #[test]
    fn left_invariance(
        a in prop::array::uniform3(-3.0f64..3.0),
        b in prop::array::uniform3(-3.0f64..3.0),
        p in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let body = Body::from_inertia([1.0, 2.0, 2.5], 1.0).unwrap();
        let boundary = paper_boundary(rodrigues(&Vector3::from(b)));
        let r_a = rodrigues(&Vector3::from(a));
        let d_a = Vector3::from(p);
        let moved = BoundaryConditions {
            start: Endpoint { rotation: r_a * boundary.start.rotation, position: r_a * boundary.start.position + d_a, ..boundary.start },
            end: Endpoint { rotation: r_a * boundary.end.rotation, position: r_a * boundary.end.position + d_a, ..boundary.end },
        };
        let mut m1 = solve(&body, &boundary);
        let mut m2 = solve(&body, &moved);
        prop_assert_eq!(m1.branch, m2.branch);
        prop_assert!((m1.energy - m2.energy).abs() < 1e-7 * m1.energy);
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let (s1, s2) = (m1.state(t), m2.state(t));
            prop_assert!(angle_between(&(r_a * s1.rotation), &s2.rotation) < 1e-7);
            prop_assert!((r_a * s1.position + d_a - s2.position).norm() < 1e-9);
            prop_assert!((s1.angular_velocity - s2.angular_velocity).norm() < 1e-6);
        }
    }
}

/// Regression (session 6): for a thin rod, Euler's equation written as
/// G⁻¹(ω × Gω) cancelled to rounding noise of ε·G_max/G_min, so the collocation
/// residual stalled near 1e-9, above the default tolerance, and the solve
/// failed ("line search found no descent"); how far depended on the scale of G.
#[test]
fn thin_rod_geodesics_converge_at_the_default_tolerance() {
    let ends = [
        Vector3::new(0.2, 0.3, 0.1),
        Vector3::new(-1.03, 0.98, -0.68),
        Vector3::new(0.8, -1.0, -0.63),
    ];
    for size in [[1e-4, 1e-4, 1.0], [1e-4, 2.5e-4, 1.0], [3e-5, 3e-5, 2.0]] {
        for end in &ends {
            let boundary = boundary_between(Matrix3::identity(), rodrigues(end));
            let mut reference: Option<relaxation::RelaxedMotion> = None;
            // The rotation of a geodesic depends on G only up to a factor.
            for mass in [1e-6, 1.0, 1e6] {
                let body = Body::from_box(size, mass).unwrap();
                let mut motion = solve(&body, &boundary);
                assert!(
                    motion.residual <= 1e-10,
                    "{size:?} {mass}: {}",
                    motion.residual
                );
                assert_matches_shooting(&body, &boundary, 11, 1e-7);
                match &mut reference {
                    None => reference = Some(motion),
                    Some(r) => {
                        for k in 0..=10 {
                            let t = k as f64 / 10.0;
                            let gap =
                                angle_between(&r.state(t).rotation, &motion.state(t).rotation);
                            assert!(gap < 1e-9, "{size:?}, mass {mass}: {gap:e} rad at t = {t}");
                        }
                    }
                }
            }
        }
    }
}

/// Regression (session 6): near a half-turn an anisotropic body's boundary-value
/// problem has several geodesics per class, and Newton converged to ones that
/// are not minimizers: E = 946.4 (short) and 944.96 (long, returned), where the
/// bi-invariant curve R(0)exp(t·log(R(0)ᵀR(1))), a feasible curve, costs 914.9.
/// The result must be an extremal (shooting from its ω(0) lands on R(1)) and cost
/// no more than that curve, for relative angles from 2.9 to π − 1.6e-3 about one axis.
#[test]
fn near_half_turn_geodesic_costs_no_more_than_the_bi_invariant_curve() {
    let body = Body::from_inertia(
        [93.49772380139134, 0.1331810611299479, 93.59460825112023],
        0.013027453762819186,
    )
    .unwrap();
    let r0 = rodrigues(&Vector3::new(
        -0.8234800871147687,
        0.12620386492920774,
        -0.31971971537928345,
    ));
    let r1 = rodrigues(&Vector3::new(
        1.711155609388911,
        -1.072082933476231,
        -1.9530391385132768,
    ));
    let relative = log(&(r0.transpose() * r1));
    let axis = relative.normalize();
    let (d0, d1) = (
        Vector3::new(
            -0.08032647499591145,
            -0.18928835722896975,
            -0.8306791870163397,
        ),
        Vector3::new(0.40235649697613907, -0.2475780005075383, 0.605884539149004),
    );
    for angle in [relative.norm(), 2.9, 3.1, 3.135, PI - 1.6e-3] {
        let sigma = axis * angle;
        let boundary = BoundaryConditions {
            start: Endpoint::at_rest(r0, d0),
            end: Endpoint::at_rest(r0 * rodrigues(&sigma), d1),
        };
        let motion = solve(&body, &boundary);
        let bi_invariant = sigma.component_mul(&body.inertia()).dot(&sigma)
            + body.mass() * (d1 - d0).norm_squared();
        assert!(
            motion.energy <= bi_invariant * (1.0 + 1e-9),
            "angle {angle}: E = {} above the bi-invariant curve's {bi_invariant}",
            motion.energy
        );
        assert_matches_shooting(&body, &boundary, 11, 1e-6);
    }
}
