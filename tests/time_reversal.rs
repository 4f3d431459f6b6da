#![cfg(not(target_arch = "wasm32"))]
//! Time reversal. The energy (11) and the acceleration functional (19) do not
//! change under t ↦ 1 − t, so the minimizer from the end pose back to the
//! start, with both boundary velocities negated, is the forward minimizer run
//! backwards: A_rev(t) = A(1 − t), with the same energy, method and branch.
//! The solvers are not written around that symmetry (the projection's sweeps,
//! the relaxation's meshes, Newton iterations and branch searches all have a
//! start and an end), so each method is checked against a second solve of
//! another problem, on random bodies, ends and spins, by every method.

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::{angle_between, Rng};
use se3_motion::{solve, Motion, Problem};

/// Uniform in the ball of radius `r`.
fn ball(rng: &mut Rng, r: f64) -> [f64; 3] {
    loop {
        let v = [0, 1, 2].map(|_| 2.0 * rng.next_f64() - 1.0);
        if v.iter().map(|x| x * x).sum::<f64>() <= 1.0 {
            return v.map(|x| x * r);
        }
    }
}

fn rotation(m: &Motion, k: usize) -> Matrix3<f64> {
    let p = &m.poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn position(m: &Motion, k: usize) -> Vector3<f64> {
    Vector3::from_column_slice(&m.positions[3 * k..3 * k + 3])
}

const SAMPLES: usize = 21;

/// The problem from `a` to `b`, each end as (rotation vector, position, ω, ḋ).
fn problem(
    kind: &str,
    method: &str,
    g: [f64; 3],
    mass: f64,
    a: [[f64; 3]; 4],
    b: [[f64; 3]; 4],
) -> String {
    let end = |[s, d, w, v]: [[f64; 3]; 4]| {
        if kind == "geodesic" {
            format!(r#"{{ "rotation": {s:?}, "position": {d:?} }}"#)
        } else {
            format!(
                r#"{{ "rotation": {s:?}, "position": {d:?}, "angularVelocity": {w:?}, "velocity": {v:?} }}"#
            )
        }
    };
    format!(
        r#"{{ "kind": "{kind}", "method": "{method}", "body": {{ "inertia": {g:?}, "mass": {mass} }},
             "start": {}, "end": {}, "samples": {SAMPLES} }}"#,
        end(a),
        end(b)
    )
}

#[test]
fn every_method_run_backwards_is_the_reversed_problems_motion() {
    let mut rng = Rng(0x7E5E_2026_1217);
    let mut solved = [0usize; 3];
    for case in 0..1200 {
        let kind = ["geodesic", "minimum-acceleration"][case % 2];
        let method = ["auto", "relaxation", "projection", "closed-form"][(case / 2) % 4];
        // Box-like principal moments over four decades: isotropic, two equal, three different.
        let mut size = || 10f64.powf(4.0 * rng.next_f64() - 2.0);
        let (x, y, z) = (size(), size(), size());
        let (x, y, z) = match case % 5 {
            0 => (x, x, x),
            1 | 2 => (x, y, y),
            _ => (x, y, z),
        };
        let g = [y + z, x + z, x + y];
        let mass = 0.1 + 10.0 * rng.next_f64();
        let a = [
            ball(&mut rng, 3.1),
            ball(&mut rng, 5.0),
            ball(&mut rng, 15.0),
            ball(&mut rng, 5.0),
        ];
        let b = [
            ball(&mut rng, 3.1),
            ball(&mut rng, 10.0),
            ball(&mut rng, 15.0),
            ball(&mut rng, 5.0),
        ];
        let reversed = |[s, d, w, v]: [[f64; 3]; 4]| [s, d, w.map(|x| -x), v.map(|x| -x)];
        let run = |json: String| Problem::from_json(&json).and_then(|p| solve(&p));
        let forward = run(problem(kind, method, g, mass, a, b));
        let backward = run(problem(kind, method, g, mass, reversed(b), reversed(a)));
        let (f, r) = match (forward, backward) {
            (Ok(f), Ok(r)) => (f, r),
            // Unsupported method for the body, or no convergence: both ways or neither.
            (Err(_), Err(_)) => continue,
            (f, r) => panic!(
                "case {case} ({kind}, {method}): forward {:?}, backward {:?}",
                f.err(),
                r.err()
            ),
        };
        let label = format!("case {case} ({kind}, {method} → {:?})", f.method);
        assert_eq!((f.method, f.branch), (r.method, r.branch), "{label}");
        let scale = 1.0 + position(&f, SAMPLES - 1).norm() + position(&f, 0).norm();
        for k in 0..SAMPLES {
            let back = SAMPLES - 1 - k;
            let angle = angle_between(&rotation(&f, k), &rotation(&r, back));
            let distance = (position(&f, k) - position(&r, back)).norm();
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
    // Every method took part.
    assert!(
        solved.iter().all(|&n| n >= 100),
        "solved by method: {solved:?}"
    );
}
