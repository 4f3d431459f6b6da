//! End-to-end `solve` per method at samples 101, 1,001 and 10,001: the cost a
//! user of the CLI or the JS API pays, solver plus output sampling. The
//! poses-only path (`solve_poses_into`, the JS `solveInto`) is measured too.
//!
//! The problems are the paper's section-5 cases (cube G = 4I, slab
//! G = diag(52, 4, 52), m = 12, the paper's boundary conditions).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use se3_motion::{solve, solve_poses_into, Problem};
use std::hint::black_box;

const SAMPLES: [usize; 3] = [101, 1_001, 10_001];

fn paper(kind: &str, inertia: &str, method: &str) -> Problem {
    let json = format!(
        r#"{{ "kind": "{kind}", "method": "{method}",
  "body": {{ "inertia": {inertia}, "mass": 12 }},
  "start": {{ "rotation": [0, 0, 0], "position": [0, 0, 0],
             "angularVelocity": [1, 2, 3], "velocity": [1, 1, 1] }},
  "end": {{ "rotation": [0.5235987755982988, 1.0471975511965976, 1.5707963267948966],
           "position": [8, 10, 12], "angularVelocity": [2, 1, 1], "velocity": [1, 5, 3] }} }}"#
    );
    match Problem::from_json(&json) {
        Ok(p) => p,
        Err(e) => panic!("benchmark problem is invalid: {e}"),
    }
}

/// (name, problem) for each method of the issue's benchmark list.
fn cases() -> Vec<(&'static str, Problem)> {
    vec![
        (
            "closed-form/cube-geodesic",
            paper("geodesic", "[4, 4, 4]", "closed-form"),
        ),
        (
            "projection/slab-geodesic",
            paper("geodesic", "[52, 4, 52]", "projection"),
        ),
        (
            "projection/cube-minimum-acceleration",
            paper("minimum-acceleration", "[4, 4, 4]", "projection"),
        ),
        (
            "relaxation/slab-geodesic",
            paper("geodesic", "[52, 4, 52]", "relaxation"),
        ),
        (
            "relaxation/cube-minimum-acceleration",
            paper("minimum-acceleration", "[4, 4, 4]", "relaxation"),
        ),
    ]
}

fn with_samples(p: &Problem, n: usize) -> Problem {
    match p.clone().with_samples(n) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn bench_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve");
    for (name, problem) in cases() {
        for n in SAMPLES {
            let p = with_samples(&problem, n);
            group.throughput(Throughput::Elements(n as u64));
            group.bench_with_input(BenchmarkId::new(name, n), &p, |b, p| {
                b.iter(|| solve(black_box(p)).map(|m| m.energy))
            });
        }
    }
    group.finish();
}

fn bench_poses_into(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve_poses_into");
    for (name, problem) in cases() {
        for n in SAMPLES {
            let p = with_samples(&problem, n);
            let mut out = vec![0.0; 16 * n];
            group.throughput(Throughput::Elements(n as u64));
            group.bench_with_input(BenchmarkId::new(name, n), &p, |b, p| {
                b.iter(|| solve_poses_into(black_box(p), &mut out).map(|s| s.energy))
            });
        }
    }
    group.finish();
}

fn bench_parse(c: &mut Criterion) {
    let json = include_str!("../examples/paper-fig2-cube.json");
    c.bench_function("problem/from_json", |b| {
        b.iter(|| Problem::from_json(black_box(json)).map(|p| p.samples()))
    });
}

criterion_group!(benches, bench_solve, bench_poses_into, bench_parse);
criterion_main!(benches);
