//! Per-pose cost of sampling the projection method (section 4.2) on the
//! paper's section-5 cases: the slab geodesic and the cube minimum-acceleration
//! motion (and the slab minimum-acceleration motion, the anisotropic case only
//! the projection covers), at 101, 1001 and 10001 samples.
//!
//! Each iteration starts from a fresh projection and evaluates it at
//! t_k = k/(samples − 1) with `Trajectory::sample_uniform`, what `solve` uses
//! (two interleaved sweeps), and, for comparison, with one forward sweep of
//! `Trajectory::state`. Criterion's throughput is per pose. Target: ≤ 100 ns
//! per pose natively.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use se3_motion::paper::boundary as paper_boundary;
use se3_motion::projection::Projection;
use se3_motion::{Body, Trajectory};

fn sample(projection: &Projection, samples: usize) -> f64 {
    let mut p = projection.clone();
    let mut acc = 0.0;
    p.sample_uniform(samples, &mut |_, _, s| {
        acc += s.rotation[(0, 0)] + s.angular_velocity.x + s.position.x;
    });
    acc + p.singularity_margin()
}

/// The single forward sweep of `Trajectory::state`, for comparison.
fn sample_forward(projection: &Projection, samples: usize) -> f64 {
    let mut p = projection.clone();
    let step = 1.0 / (samples - 1) as f64;
    let mut acc = 0.0;
    for k in 0..samples {
        let s = p.state(k as f64 * step);
        acc += s.rotation[(0, 0)] + s.angular_velocity.x + s.position.x;
    }
    acc + p.singularity_margin()
}

fn bench(c: &mut Criterion) {
    let bc = paper_boundary();
    let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0).expect("valid slab");
    let cube = Body::from_inertia([4.0, 4.0, 4.0], 12.0).expect("valid cube");
    let cases = [
        (
            "slab-geodesic",
            Projection::geodesic(&slab, &bc).expect("slab geodesic"),
        ),
        (
            "cube-minimum-acceleration",
            Projection::minimum_acceleration(&cube, &bc).expect("cube minimum acceleration"),
        ),
        (
            "slab-minimum-acceleration",
            Projection::minimum_acceleration(&slab, &bc).expect("slab minimum acceleration"),
        ),
    ];
    let mut group = c.benchmark_group("projection-per-pose");
    for (name, projection) in &cases {
        for samples in [101usize, 1001, 10001] {
            group.throughput(Throughput::Elements(samples as u64));
            group.bench_with_input(BenchmarkId::new(*name, samples), &samples, |b, &n| {
                b.iter(|| sample(black_box(projection), n))
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("projection-per-pose-one-sweep");
    for (name, projection) in &cases {
        for samples in [101usize, 1001] {
            group.throughput(Throughput::Elements(samples as u64));
            group.bench_with_input(BenchmarkId::new(*name, samples), &samples, |b, &n| {
                b.iter(|| sample_forward(black_box(projection), n))
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("projection-energy");
    for (name, projection) in &cases {
        group.bench_function(*name, |b| b.iter(|| black_box(projection).energy()));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
