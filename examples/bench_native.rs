//! Native companion of `npm run bench` (scripts/bench.mjs): reads the same
//! benchmark cases as JSON on stdin, `[{ "name": …, "problem": {…} }, …]`, and
//! prints the median time of `solve` and `solve_poses_into` for each, and of
//! parsing the problem's JSON text and solving it (the native counterpart of
//! the wasm `solve`, which reads a JS object), as JSON; over three interleaved
//! rounds, as the Node side.
//!
//!     cargo run --release --example bench_native < cases.json

use se3_motion::{solve, solve_poses_into, Problem};
use std::hint::black_box;
use std::io::Read;
use std::time::{Duration, Instant};

/// Rounds over all cases, as in scripts/bench.mjs: each figure is the median
/// of its batches from every round, so that a slow phase of the machine
/// touches all figures alike.
const ROUNDS: u32 = 3;

/// Appends to `samples` the per-call seconds of `f` from batches that each
/// take about 2 ms, over about `budget` of wall time after a warm-up.
fn time_batches(budget: Duration, samples: &mut Vec<f64>, mut f: impl FnMut()) {
    let warm = Instant::now();
    let mut calls = 0u64;
    while warm.elapsed() < budget / 4 || calls < 3 {
        f();
        calls += 1;
    }
    let per_call = warm.elapsed().as_secs_f64() / calls as f64;
    let batch = ((2e-3 / per_call).ceil() as u64).max(1);
    let start = Instant::now();
    let mut taken = 0;
    while start.elapsed() < budget || taken < 5 {
        let t = Instant::now();
        for _ in 0..batch {
            f();
        }
        samples.push(t.elapsed().as_secs_f64() / batch as f64);
        taken += 1;
    }
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut input = String::new();
    std::io::stdin().read_to_string(&mut input)?;
    let cases: Vec<serde_json::Value> = serde_json::from_str(&input)?;
    let budget = Duration::from_millis(
        std::env::var("SE3_MOTION_BENCH_MS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(600),
    );
    let mut problems = Vec::new();
    for case in &cases {
        let name = case["name"].as_str().ok_or("case without a name")?;
        let text = case["problem"].to_string();
        let problem = Problem::from_json(&text)?;
        problems.push((name.to_string(), text, problem));
    }
    // [solve, solve_poses_into, parse + solve] batches per case.
    let mut batches = vec![[Vec::new(), Vec::new(), Vec::new()]; problems.len()];
    for _ in 0..ROUNDS {
        for ((_, text, problem), [solve_b, into_b, parse_b]) in problems.iter().zip(&mut batches) {
            let round = budget / ROUNDS;
            let mut poses = vec![0.0; 16 * problem.samples()];
            time_batches(round, solve_b, || {
                black_box(solve(black_box(problem)).ok());
            });
            time_batches(round, into_b, || {
                black_box(solve_poses_into(black_box(problem), &mut poses).ok());
            });
            time_batches(round, parse_b, || {
                black_box(
                    Problem::from_json(black_box(text))
                        .and_then(|p| solve(&p))
                        .ok(),
                );
            });
        }
    }
    let mut out = serde_json::Map::new();
    for ((name, _, _), [solve_b, into_b, parse_b]) in problems.iter().zip(batches) {
        out.insert(
            name.clone(),
            serde_json::json!({
                "solve": median(solve_b),
                "solveInto": median(into_b),
                "parseAndSolve": median(parse_b),
            }),
        );
    }
    println!("{}", serde_json::Value::Object(out));
    Ok(())
}
