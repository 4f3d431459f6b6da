#![cfg(not(target_arch = "wasm32"))]
//! Two symmetries of the problem, each checked by solving a second problem
//! and comparing, on random bodies, ends and spins, by every method.
//!
//! - **Time reversal.** The energy (11) and the acceleration functional (19)
//!   do not change under t ↦ 1 − t, so the minimizer from the end pose back to
//!   the start, with both boundary velocities negated, is the forward one run
//!   backwards: A_rev(t) = A(1 − t).
//! - **Relabelling the principal axes.** For a rotation P that permutes the
//!   axes, R′ = RP has body angular velocity ω′ = Pᵀω, and the metric (8) with
//!   G′ = PᵀGP gives it the same energy. So the body with its moments relabelled,
//!   between ends R(0)P and R(1)P with spins Pᵀω, moves by R(t)P.
//!
//! Either way the method, the branch and the energy must be the same. The
//! solvers are written around neither (the projection's sweeps, the
//! relaxation's meshes, Newton iterations and branch searches have a start and
//! an end; the closed form of two equal moments finds which axis is the odd one).

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::{angle_between, Rng};
use se3_motion::{solve, Motion, Problem};

const SAMPLES: usize = 21;

/// Uniform in the ball of radius `r`.
fn ball(rng: &mut Rng, r: f64) -> [f64; 3] {
    loop {
        let v = [0, 1, 2].map(|_| 2.0 * rng.next_f64() - 1.0);
        if v.iter().map(|x| x * x).sum::<f64>() <= 1.0 {
            return v.map(|x| x * r);
        }
    }
}

/// The unit quaternion [x, y, z, w] of the rotation vector `s`.
fn quaternion(s: [f64; 3]) -> [f64; 4] {
    let angle = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    let k = if angle > 0.0 {
        (0.5 * angle).sin() / angle
    } else {
        0.5
    };
    [k * s[0], k * s[1], k * s[2], (0.5 * angle).cos()]
}

/// The Hamilton product pq, both [x, y, z, w].
fn product(p: [f64; 4], q: [f64; 4]) -> [f64; 4] {
    let [a, b, c, d] = p;
    let [e, f, g, h] = q;
    [
        d * e + a * h + b * g - c * f,
        d * f - a * g + b * h + c * e,
        d * g + a * f - b * e + c * h,
        d * h - a * e - b * f - c * g,
    ]
}

/// One end: orientation, position, body angular velocity, velocity.
#[derive(Clone, Copy)]
struct End {
    q: [f64; 4],
    d: [f64; 3],
    w: [f64; 3],
    v: [f64; 3],
}

struct Case {
    kind: &'static str,
    method: &'static str,
    g: [f64; 3],
    mass: f64,
    start: End,
    end: End,
}

impl Case {
    /// Case `n` of a deterministic stream: moments of box-like bodies over four
    /// decades (isotropic, two equal, three different), ends anywhere, spins up
    /// to 15 rad/s for minimum acceleration.
    fn random(rng: &mut Rng, n: usize) -> Case {
        let kind = ["geodesic", "minimum-acceleration"][n % 2];
        let method = ["auto", "relaxation", "projection", "closed-form"][(n / 2) % 4];
        let mut size = || 10f64.powf(4.0 * rng.next_f64() - 2.0);
        let (x, y, z) = (size(), size(), size());
        let (x, y, z) = match n % 5 {
            0 => (x, x, x),
            1 => (x, y, y),
            2 => (y, x, y),
            _ => (x, y, z),
        };
        let mass = 0.1 + 10.0 * rng.next_f64();
        let mut end = |reach: f64| End {
            q: quaternion(ball(rng, 3.1)),
            d: ball(rng, reach),
            w: ball(rng, 15.0),
            v: ball(rng, 5.0),
        };
        let (start, end) = (end(5.0), end(10.0));
        Case {
            kind,
            method,
            g: [y + z, x + z, x + y],
            mass,
            start,
            end,
        }
    }

    fn json(&self) -> String {
        let end = |e: &End| {
            let (q, d, w, v) = (e.q, e.d, e.w, e.v);
            if self.kind == "geodesic" {
                format!(r#"{{ "quaternion": {q:?}, "position": {d:?} }}"#)
            } else {
                format!(
                    r#"{{ "quaternion": {q:?}, "position": {d:?}, "angularVelocity": {w:?}, "velocity": {v:?} }}"#
                )
            }
        };
        format!(
            r#"{{ "kind": "{}", "method": "{}", "body": {{ "inertia": {:?}, "mass": {} }},
                 "start": {}, "end": {}, "samples": {SAMPLES} }}"#,
            self.kind,
            self.method,
            self.g,
            self.mass,
            end(&self.start),
            end(&self.end)
        )
    }

    fn solve(&self) -> se3_motion::Result<Motion> {
        Problem::from_json(&self.json()).and_then(|p| solve(&p))
    }
}

fn rotation(m: &Motion, k: usize) -> Matrix3<f64> {
    let p = &m.poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn position(m: &Motion, k: usize) -> Vector3<f64> {
    Vector3::from_column_slice(&m.positions[3 * k..3 * k + 3])
}

/// Solves each random case and its image, and checks that the image's sample
/// `map(k)` is sample k with its rotation times `right`: the same method,
/// branch and energy, within 1e-9. Returns the cases solved, by method.
fn check_symmetry(
    seed: u64,
    image: impl Fn(&Case) -> Case,
    map: impl Fn(usize) -> usize,
    right: Matrix3<f64>,
) -> [usize; 3] {
    let mut rng = Rng(seed);
    let mut solved = [0usize; 3];
    for n in 0..1200 {
        let case = Case::random(&mut rng, n);
        let (f, r) = match (case.solve(), image(&case).solve()) {
            (Ok(f), Ok(r)) => (f, r),
            // An unsupported method for the body, or no convergence: both or neither.
            (Err(_), Err(_)) => continue,
            (f, r) => panic!(
                "case {n} ({}, {}): {:?}, its image {:?}",
                case.kind,
                case.method,
                f.err(),
                r.err()
            ),
        };
        let label = format!("case {n} ({}, {} → {:?})", case.kind, case.method, f.method);
        assert_eq!((f.method, f.branch), (r.method, r.branch), "{label}");
        let scale = 1.0 + position(&f, SAMPLES - 1).norm() + position(&f, 0).norm();
        for k in 0..SAMPLES {
            let angle = angle_between(&(rotation(&f, k) * right), &rotation(&r, map(k)));
            let distance = (position(&f, k) - position(&r, map(k))).norm();
            assert!(angle < 1e-9, "{label}: sample {k}, {angle:e} rad apart");
            assert!(
                distance < 1e-9 * scale,
                "{label}: sample {k}, {distance:e} apart"
            );
        }
        let relative = (f.energy - r.energy).abs() / f.energy.abs().max(f64::MIN_POSITIVE);
        assert!(
            relative < 1e-9,
            "{label}: energies {} and {}",
            f.energy,
            r.energy
        );
        solved[f.method as usize] += 1;
    }
    solved
}

#[test]
fn every_method_run_backwards_is_the_reversed_problems_motion() {
    let negated = |e: &End| End {
        w: e.w.map(|x| -x),
        v: e.v.map(|x| -x),
        ..*e
    };
    let reversed = |c: &Case| Case {
        start: negated(&c.end),
        end: negated(&c.start),
        ..*c
    };
    let solved = check_symmetry(
        0x7E5E_2026_1217,
        reversed,
        |k| SAMPLES - 1 - k,
        Matrix3::identity(),
    );
    assert!(solved.iter().all(|&n| n >= 100), "by method: {solved:?}");
}

#[test]
fn every_method_with_the_axes_relabelled_is_the_same_motion() {
    // P maps x to y, y to z, z to x: a turn of 2π/3 about (1, 1, 1).
    let p = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let p_quaternion = [0.5, 0.5, 0.5, 0.5];
    // G′ = PᵀGP and ω′ = Pᵀω: G′ᵢ = G_π(i), ω′ᵢ = ω_π(i), π = (y, z, x).
    let relabel = |v: [f64; 3]| [v[1], v[2], v[0]];
    let moved = |e: &End| End {
        q: product(e.q, p_quaternion),
        w: relabel(e.w),
        ..*e
    };
    let relabelled = |c: &Case| Case {
        g: relabel(c.g),
        start: moved(&c.start),
        end: moved(&c.end),
        ..*c
    };
    let solved = check_symmetry(0x7E5E_2026_1218, relabelled, |k| k, p);
    assert!(solved.iter().all(|&n| n >= 100), "by method: {solved:?}");
}
