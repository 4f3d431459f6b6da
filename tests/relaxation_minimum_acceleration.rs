//! The relaxation's minimum-acceleration motions (20) with (7), G = αI:
//! boundary conditions, the first integral of (20) by finite differences of
//! the sampled ω, RK4 shooting agreement, and the branch choice.
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::*;
use se3_motion::{
    relaxation, Body, BoundaryConditions, Branch, Endpoint, Kind, RelaxationOptions, Trajectory,
};
use std::f64::consts::PI;

/// Shooting (20) from the relaxation's (R, ω, ω̇, ω̈)(0): agreement at every
/// sample and landing on R(1), ω(1).
fn assert_matches_shooting(
    motion: &mut relaxation::RelaxedMotion,
    boundary: &BoundaryConditions,
    samples: usize,
) {
    let s0 = motion.state(0.0);
    let (wd, wdd) = motion.angular_derivatives(0.0).unwrap();
    let per_sample = (10_000 / (samples - 1)).max(1);
    let shot = shoot_minimum_acceleration(
        &s0.rotation,
        [s0.angular_velocity, wd, wdd],
        samples,
        per_sample,
    );
    let (r1, w1) = shot[samples - 1];
    assert!(
        angle_between(&r1, &boundary.end.rotation) < 1e-6,
        "lands {:e}",
        angle_between(&r1, &boundary.end.rotation)
    );
    assert!(
        (w1 - boundary.end.angular_velocity).norm() < 1e-5,
        "ω(1) off by {:e}",
        (w1 - boundary.end.angular_velocity).norm()
    );
    let mut worst: f64 = 0.0;
    for (k, (r, _)) in shot.iter().enumerate() {
        let t = k as f64 / (samples - 1) as f64;
        worst = worst.max(angle_between(r, &motion.state(t).rotation));
    }
    assert!(worst < 1e-6, "samples = {samples}: worst {worst:e}");
}

#[test]
fn cube_meets_its_four_boundary_conditions_and_matches_shooting() {
    let boundary = paper_boundary(Matrix3::identity());
    let mut motion = relax_minimum_acceleration(&cube(), &boundary);
    assert_eq!(motion.branch, Branch::Short);
    assert_boundary_met(&mut motion, &boundary);
    for samples in [2, 101, 10_001] {
        assert_matches_shooting(&mut motion, &boundary, samples);
    }
}

#[test]
fn cube_satisfies_the_first_integral_of_equation_20() {
    // (20) integrates to ω̈ + ω × ω̇ = c; check c is constant, with ω̇, ω̈ from
    // central differences of the sampled ω.
    let boundary = paper_boundary(Matrix3::identity());
    let mut motion = relax_minimum_acceleration(&cube(), &boundary);
    let h = 1e-3;
    let mut constants = Vec::new();
    for k in 1..20 {
        let t = 0.05 * k as f64;
        let w = |m: &mut relaxation::RelaxedMotion, t: f64| m.state(t).angular_velocity;
        let (wm2, wm, w0, wp, wp2) = (
            w(&mut motion, t - 2.0 * h),
            w(&mut motion, t - h),
            w(&mut motion, t),
            w(&mut motion, t + h),
            w(&mut motion, t + 2.0 * h),
        );
        let wd = (wm2 - wm * 8.0 + wp * 8.0 - wp2) / (12.0 * h);
        let wdd = (wm * 16.0 + wp * 16.0 - wm2 - wp2 - w0 * 30.0) / (12.0 * h * h);
        constants.push(wdd + w0.cross(&wd));
    }
    let scale = constants[0].norm().max(1.0);
    for c in &constants {
        assert!(
            (c - constants[0]).norm() < 1e-3 * scale,
            "{c:?} vs {:?}",
            constants[0]
        );
    }
    // Translation (21): the cubic Hermite, d⁽⁴⁾ = 0 and the end velocities met.
    let s = motion.state(0.5);
    let (d0, d1, v0, v1) = (
        boundary.start.position,
        boundary.end.position,
        boundary.start.velocity,
        boundary.end.velocity,
    );
    let expected = (d0 + d1) * 0.5 + (v0 - v1) * 0.125;
    assert!((s.position - expected).norm() < 1e-12);
}

#[test]
fn random_rotations_match_shooting() {
    let mut rng = Rng(11);
    let body = Body::from_inertia([2.0, 2.0, 2.0], 3.0).unwrap();
    for (i, angle) in [0.0, 0.5, 1.5, 2.5, 3.0].into_iter().enumerate() {
        let r0 = rng.rotation();
        let r1 = r0 * rodrigues(&(rng.unit() * angle));
        let boundary = BoundaryConditions {
            start: Endpoint {
                rotation: r0,
                position: Vector3::zeros(),
                angular_velocity: rng.unit() * 1.5,
                velocity: Vector3::new(1.0, 0.0, 0.0),
            },
            end: Endpoint {
                rotation: r1,
                position: Vector3::new(1.0, 2.0, 3.0),
                angular_velocity: rng.unit() * 1.0,
                velocity: Vector3::zeros(),
            },
        };
        let mut motion = relax_minimum_acceleration(&body, &boundary);
        assert_boundary_met(&mut motion, &boundary);
        assert_matches_shooting(&mut motion, &boundary, [2, 101, 10_001][i % 3]);
    }
}

/// Spinning at −5 rad/s about z at both ends, asked to end 2.5 rad further
/// about +z: the long way round (−(2π − 2.5) about z) goes with the spin.
/// From the identity to `end`, at rest in translation, spinning at `spin` at both ends.
fn spin_between(spin: Vector3<f64>, end: Matrix3<f64>) -> BoundaryConditions {
    BoundaryConditions {
        start: Endpoint {
            rotation: Matrix3::identity(),
            position: Vector3::zeros(),
            angular_velocity: spin,
            velocity: Vector3::zeros(),
        },
        end: Endpoint {
            rotation: end,
            position: Vector3::zeros(),
            angular_velocity: spin,
            velocity: Vector3::zeros(),
        },
    }
}

fn spinning_boundary() -> BoundaryConditions {
    spin_between(
        Vector3::new(0.0, 0.0, -5.0),
        rodrigues(&Vector3::new(0.0, 0.0, 2.5)),
    )
}

#[test]
fn long_branch_is_detected_and_cheaper() {
    let boundary = spinning_boundary();
    let options = RelaxationOptions::default();
    let mut best = relax_minimum_acceleration(&cube(), &boundary);
    assert_eq!(best.branch, Branch::Long);
    let short = relaxation::solve_branch(
        Kind::MinimumAcceleration,
        &cube(),
        &boundary,
        &options,
        Branch::Short,
    )
    .unwrap();
    let long = relaxation::solve_branch(
        Kind::MinimumAcceleration,
        &cube(),
        &boundary,
        &options,
        Branch::Long,
    )
    .unwrap();
    assert_eq!(short.branch, Branch::Short);
    assert_eq!(long.branch, Branch::Long);
    assert!(
        long.energy < short.energy,
        "long {} short {}",
        long.energy,
        short.energy
    );
    assert!((best.energy - long.energy).abs() < 1e-9 * long.energy);
    assert_boundary_met(&mut best, &boundary);
    assert_matches_shooting(&mut best, &boundary, 101);
    // The long motion turns through −(2π − 2.5) about z: at t = ½ it is near
    // exp(−(π − 1.25)ẑ), not near exp(1.25ẑ).
    let mid = best.state(0.5).rotation;
    let long_mid = rodrigues(&Vector3::new(0.0, 0.0, -(PI - 1.25)));
    let short_mid = rodrigues(&Vector3::new(0.0, 0.0, 1.25));
    assert!(angle_between(&mid, &long_mid) < angle_between(&mid, &short_mid));
}

/// Regression: with equal end rotations the long class was skipped (the
/// relative rotation defines no axis), so a body spinning at 4 rad/s about z
/// was wound back and forth (L_a = 192) instead of turned on once. Now it turns
/// about the spin axis: the cubic angle φ with φ(0) = 0, φ(1) = 2π,
/// φ̇(0) = φ̇(1) = 4 gives L_a = 12(2π − 4)² for G = I, continuous with a
/// relative rotation of 1e-5 rad (whose axis the data do define).
#[test]
fn equal_end_rotations_with_spin_turn_about_the_spin_axis() {
    let spin = Vector3::new(0.0, 0.0, 4.0);
    let unit = Body::from_inertia([1.0, 1.0, 1.0], 1.0).unwrap();
    let boundary = |end: Matrix3<f64>| spin_between(spin, end);
    let exact = 12.0 * (2.0 * PI - 4.0).powi(2);
    let same = boundary(Matrix3::identity());
    let mut turned = relax_minimum_acceleration(&unit, &same);
    assert_eq!(turned.branch, Branch::Long);
    assert!(
        (turned.energy - exact).abs() < 1e-6 * exact,
        "{} vs {exact}",
        turned.energy
    );
    assert_boundary_met(&mut turned, &same);
    assert_matches_shooting(&mut turned, &same, 101);
    for tiny in [
        Vector3::new(0.0, 0.0, 1e-5),
        Vector3::new(0.0, 1e-7, 0.0),
        Vector3::new(3e-7, 0.0, 0.0),
    ] {
        let nearby = boundary(rodrigues(&tiny));
        let mut motion = relax_minimum_acceleration(&unit, &nearby);
        assert_eq!(motion.branch, Branch::Long, "{tiny:?}");
        assert!(
            (motion.energy - exact).abs() < 1e-3 * exact,
            "{tiny:?}: {}",
            motion.energy
        );
        assert_boundary_met(&mut motion, &nearby);
    }
}

/// Regression (session 6): with end rotations 1e-6 to 1e-4 rad apart and a
/// boundary spin about another axis, both long-class candidates (turns about the
/// tiny relative rotation's axis) left the chart and the solve failed, although
/// the short branch is the minimizer; equal ends and 1e-3 rad apart worked. The
/// long class is now also tried as a turn about the spin axis. Each solve must
/// meet its boundary conditions, match shooting, and L_a be continuous in ε.
#[test]
fn nearly_equal_end_rotations_with_spin_are_solved() {
    let body = Body::from_inertia([1.1849337843271637; 3], 0.01756523923758444).unwrap();
    let r0 = rodrigues(&Vector3::new(
        -0.16410376987983347,
        0.28023838510785476,
        0.23902950939317,
    ));
    let r1 = rodrigues(&Vector3::new(
        -0.16410447861754116,
        0.28024440159231456,
        0.23904686173480627,
    ));
    let relative = log(&(r0.transpose() * r1));
    let boundary = |epsilon: f64| BoundaryConditions {
        start: Endpoint {
            rotation: r0,
            position: Vector3::new(1.5156350108956544, -1.6955165561987913, 0.4848982329631039),
            angular_velocity: Vector3::new(
                -2.1523711693705656,
                2.9334440790222875,
                -1.2229727890954551,
            ),
            velocity: Vector3::new(-3.3919951069227903, -0.07251043228875137, 2.270938641568012),
        },
        end: Endpoint {
            rotation: r0 * rodrigues(&(relative.normalize() * epsilon)),
            position: Vector3::new(1.6395380071343677, -1.2954630823226267, -0.4699377462582708),
            angular_velocity: Vector3::new(
                5.479677002720854,
                1.2995942589318439,
                -0.036153256684840505,
            ),
            velocity: Vector3::new(-8.045704714001342, 4.81055915413101, 0.442543783377497),
        },
    };
    let mut energies = Vec::new();
    for epsilon in [0.0, 1e-7, 1e-6, 1e-5, relative.norm(), 1e-4, 1e-3] {
        let problem = boundary(epsilon);
        let mut motion = relax_minimum_acceleration(&body, &problem);
        assert_boundary_met(&mut motion, &problem);
        assert_matches_shooting(&mut motion, &problem, 101);
        energies.push((epsilon, motion.energy));
    }
    let at_zero = energies[0].1;
    for &(epsilon, energy) in &energies {
        // L_a moves by O(ε·L_a) as the end rotation moves by ε.
        assert!(
            (energy - at_zero).abs() <= (1e-9 + 10.0 * epsilon) * at_zero,
            "{energies:?}"
        );
    }
}

#[test]
fn near_half_turn_relative_rotations_work() {
    let mut rng = Rng(5);
    for angle in [3.0, 3.1, PI] {
        let r0 = rng.rotation();
        let r1 = r0 * rodrigues(&(rng.unit() * angle));
        let boundary = BoundaryConditions {
            start: Endpoint {
                rotation: r0,
                position: Vector3::zeros(),
                angular_velocity: Vector3::new(0.3, 0.0, -0.2),
                velocity: Vector3::zeros(),
            },
            end: Endpoint {
                rotation: r1,
                position: Vector3::zeros(),
                angular_velocity: Vector3::new(0.0, 0.4, 0.1),
                velocity: Vector3::zeros(),
            },
        };
        let mut motion = relax_minimum_acceleration(&cube(), &boundary);
        assert_boundary_met(&mut motion, &boundary);
        assert_matches_shooting(&mut motion, &boundary, 101);
    }
}

#[test]
fn absurd_velocities_do_not_converge() {
    let mut boundary = paper_boundary(Matrix3::identity());
    boundary.start.angular_velocity = Vector3::new(1e4, -2e4, 3e4);
    boundary.end.angular_velocity = Vector3::new(-1e4, 1e4, 1e4);
    match relaxation::solve(
        Kind::MinimumAcceleration,
        &cube(),
        &boundary,
        &RelaxationOptions::default(),
    ) {
        Err(se3_motion::Error::NotConverged {
            iterations,
            residual,
            field,
            ..
        }) => {
            assert!(iterations > 0);
            assert!(residual > 0.0 && residual.is_finite());
            assert!(!field.is_empty());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn one_iteration_is_not_enough() {
    let boundary = paper_boundary(Matrix3::identity());
    let options = RelaxationOptions {
        max_iterations: 1,
        ..Default::default()
    };
    for (kind, body) in [
        (Kind::MinimumAcceleration, cube()),
        (Kind::Geodesic, slab()),
    ] {
        match relaxation::solve(kind, &body, &boundary, &options) {
            Err(se3_motion::Error::NotConverged {
                iterations,
                residual,
                field,
                ..
            }) => {
                assert_eq!(field, "maxIterations");
                assert!(iterations >= 1);
                assert!(residual > options.tolerance);
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }
}

#[test]
fn bad_options_are_rejected() {
    let boundary = paper_boundary(Matrix3::identity());
    for (options, field) in [
        (
            RelaxationOptions {
                mesh: Some(2),
                ..Default::default()
            },
            "mesh",
        ),
        (
            RelaxationOptions {
                mesh: Some(0),
                ..Default::default()
            },
            "mesh",
        ),
        (
            RelaxationOptions {
                tolerance: f64::NAN,
                ..Default::default()
            },
            "tolerance",
        ),
        (
            RelaxationOptions {
                tolerance: -1.0,
                ..Default::default()
            },
            "tolerance",
        ),
        (
            RelaxationOptions {
                max_iterations: 0,
                ..Default::default()
            },
            "maxIterations",
        ),
    ] {
        let err = relaxation::solve(Kind::Geodesic, &slab(), &boundary, &options).unwrap_err();
        assert_eq!(err.code(), "invalid-input");
        assert_eq!(err.field(), field);
    }
    let mut bad = boundary;
    bad.end.angular_velocity.x = f64::INFINITY;
    let err = relaxation::solve(
        Kind::MinimumAcceleration,
        &cube(),
        &bad,
        &RelaxationOptions::default(),
    )
    .unwrap_err();
    assert_eq!(err.field(), "end.angularVelocity");
}

#[test]
fn left_invariance_of_minimum_acceleration() {
    // Premultiplying both ends by A₀ = (R_a, d_a) rotates the fixed-frame
    // velocities ḋ and leaves the body-frame ω alone; the motion must be A₀·A(t).
    let mut rng = Rng(31);
    let boundary = paper_boundary(rng.rotation());
    let mut m1 = relax_minimum_acceleration(&cube(), &boundary);
    for _ in 0..4 {
        let r_a = rng.rotation();
        let d_a = rng.unit() * 7.0;
        let moved = BoundaryConditions {
            start: Endpoint {
                rotation: r_a * boundary.start.rotation,
                position: r_a * boundary.start.position + d_a,
                velocity: r_a * boundary.start.velocity,
                ..boundary.start
            },
            end: Endpoint {
                rotation: r_a * boundary.end.rotation,
                position: r_a * boundary.end.position + d_a,
                velocity: r_a * boundary.end.velocity,
                ..boundary.end
            },
        };
        let mut m2 = relax_minimum_acceleration(&cube(), &moved);
        assert_eq!(m1.branch, m2.branch);
        assert!((m1.energy - m2.energy).abs() < 1e-7 * m1.energy);
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let (s1, s2) = (m1.state(t), m2.state(t));
            assert!(angle_between(&(r_a * s1.rotation), &s2.rotation) < 1e-7);
            assert!((r_a * s1.position + d_a - s2.position).norm() < 1e-9);
            assert!((r_a * s1.velocity - s2.velocity).norm() < 1e-9);
            assert!((s1.angular_velocity - s2.angular_velocity).norm() < 1e-6);
        }
    }
}

/// Regression: boundary spins of 17 and 11 rad/s. The search in the centred
/// chart returned the short class's extremal, L_a = 2556; the long class has one
/// costing 817, which Newton reaches only from the moving frame's guess (R(0)
/// exp(tŝ) and the deviation from it). Since session 17 the short class's two
/// turns about the mean spin (tests/fast_spins.rs) reach a short extremal
/// cheaper still. Both classes' answers are checked as extremals of (20)
/// by RK4 shooting from their initial states and meet every boundary condition;
/// the search must return the cheaper, and each class alone what it found.
#[test]
fn regression_fast_spins_take_the_cheaper_extremal_of_the_moving_frame() {
    let body = Body::from_inertia([1.4524663388854115; 3], 1.0).unwrap();
    let boundary = BoundaryConditions {
        start: Endpoint {
            rotation: rodrigues(&Vector3::new(
                0.44044465758016876,
                -0.20549823002489878,
                1.1943585185803716,
            )),
            position: Vector3::zeros(),
            angular_velocity: Vector3::new(
                9.02405223263619,
                -7.381015618186676,
                -12.911719870537283,
            ),
            velocity: Vector3::new(2.6363156513332093, -0.3598381855686834, 0.7739981968276526),
        },
        end: Endpoint {
            rotation: rodrigues(&Vector3::new(
                2.8380495273350896,
                -0.9261733596197822,
                -0.8270455910515024,
            )),
            position: Vector3::new(-0.42050647589853773, 0.8702621109497632, 4.478158175313566),
            angular_velocity: Vector3::new(
                1.9470150062018865,
                -10.540826282684307,
                -2.437628896102915,
            ),
            velocity: Vector3::new(1.6269998479962984, 1.1323907586658952, 2.1980683766351063),
        },
    };
    let options = RelaxationOptions::default();
    let class = |branch| {
        relaxation::solve_branch(
            Kind::MinimumAcceleration,
            &body,
            &boundary,
            &options,
            branch,
        )
        .unwrap()
    };
    let (mut short, mut long) = (class(Branch::Short), class(Branch::Long));
    for motion in [&mut short, &mut long] {
        assert_boundary_met(motion, &boundary);
        assert_matches_shooting(motion, &boundary, 101);
    }
    // The centred chart's short extremal, 2556, is no answer of either.
    assert!(
        long.energy < 0.5 * 2556.0 && short.energy < 0.5 * 2556.0,
        "long {} short {}",
        long.energy,
        short.energy
    );
    let (class, least) = if short.energy < long.energy {
        (Branch::Short, short.energy)
    } else {
        (Branch::Long, long.energy)
    };
    let mut cheapest = relax_minimum_acceleration(&body, &boundary);
    assert_eq!(cheapest.branch, class);
    assert!((cheapest.energy - least).abs() < 1e-9 * least);
    assert_matches_shooting(&mut cheapest, &boundary, 101);
}
