//! Relaxation benchmarks (criterion, native only): the paper's slab geodesic,
//! cube minimum-acceleration motion and slab minimum-acceleration motion (G ≠ αI)
//! at the default (automatic) mesh,
//! fixed meshes of 100, 1,000 and 10,000 points (linear growth), and the same
//! slab solve with the dense O((MN)³) Newton step of the paper's section 6.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use se3_motion::paper::boundary as paper_boundary;
use se3_motion::{relaxation, Body, Kind, RelaxationOptions};

fn bench(c: &mut Criterion) {
    let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).unwrap();
    let cube = Body::from_inertia([4.0, 4.0, 4.0], 12.0).unwrap();
    let boundary = paper_boundary();
    let default = RelaxationOptions::default();

    c.bench_function("relaxation/slab-geodesic/default", |b| {
        b.iter(|| relaxation::solve(Kind::Geodesic, &slab, black_box(&boundary), &default).unwrap())
    });
    c.bench_function("relaxation/cube-minimum-acceleration/default", |b| {
        b.iter(|| {
            relaxation::solve(
                Kind::MinimumAcceleration,
                &cube,
                black_box(&boundary),
                &default,
            )
            .unwrap()
        })
    });

    // G ≠ αI: the Euler–Lagrange equations of `minimum_acceleration` (beyond the paper).
    c.bench_function("relaxation/slab-minimum-acceleration/default", |b| {
        b.iter(|| {
            relaxation::solve(
                Kind::MinimumAcceleration,
                &slab,
                black_box(&boundary),
                &default,
            )
            .unwrap()
        })
    });

    let mut group = c.benchmark_group("relaxation/slab-geodesic/mesh");
    group.sample_size(10);
    for m in [100, 1_000, 10_000] {
        let options = RelaxationOptions {
            mesh: Some(m),
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::from_parameter(m), &options, |b, o| {
            b.iter(|| relaxation::solve(Kind::Geodesic, &slab, black_box(&boundary), o).unwrap())
        });
    }
    group.finish();

    let mut group = c.benchmark_group("relaxation/cube-minimum-acceleration/mesh");
    group.sample_size(10);
    for m in [100, 1_000, 10_000] {
        let options = RelaxationOptions {
            mesh: Some(m),
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::from_parameter(m), &options, |b, o| {
            b.iter(|| {
                relaxation::solve(Kind::MinimumAcceleration, &cube, black_box(&boundary), o)
                    .unwrap()
            })
        });
    }
    group.finish();

    // The paper's approach: the same solve, each Newton step by dense Gaussian
    // elimination on the whole (M−1)N × (M−1)N system.
    let mut group = c.benchmark_group("relaxation/slab-geodesic/dense-newton");
    group.sample_size(10);
    for m in [100, 200] {
        let options = RelaxationOptions {
            mesh: Some(m),
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::new("dense", m), &options, |b, o| {
            b.iter(|| {
                relaxation::solve_dense(Kind::Geodesic, &slab, black_box(&boundary), o).unwrap()
            })
        });
        group.bench_with_input(BenchmarkId::new("block-banded", m), &options, |b, o| {
            b.iter(|| relaxation::solve(Kind::Geodesic, &slab, black_box(&boundary), o).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
