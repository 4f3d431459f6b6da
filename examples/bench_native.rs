//! Native companion of `npm run bench` (scripts/bench.mjs): reads the same
//! benchmark cases as JSON on stdin, `[{ "name": …, "problem": {…} }, …]`, and
//! prints the median time of `solve` and `solve_poses_into` for each, and of
//! parsing the problem's JSON text and solving it (what the wasm `solve` does
//! from a JS object), as JSON.
//!
//!     cargo run --release --example bench_native < cases.json

use se3_motion::{solve, solve_poses_into, Problem};
use std::hint::black_box;
use std::io::Read;
use std::time::{Duration, Instant};

/// Median seconds per call of `f`, from batches that each take about 2 ms,
/// over about `budget` of wall time after a warm-up.
fn median_seconds(budget: Duration, mut f: impl FnMut()) -> f64 {
    let warm = Instant::now();
    let mut calls = 0u64;
    while warm.elapsed() < budget / 4 || calls < 3 {
        f();
        calls += 1;
    }
    let per_call = warm.elapsed().as_secs_f64() / calls as f64;
    let batch = ((2e-3 / per_call).ceil() as u64).max(1);
    let mut samples = Vec::new();
    let start = Instant::now();
    while start.elapsed() < budget || samples.len() < 5 {
        let t = Instant::now();
        for _ in 0..batch {
            f();
        }
        samples.push(t.elapsed().as_secs_f64() / batch as f64);
    }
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
    let mut out = serde_json::Map::new();
    for case in &cases {
        let name = case["name"].as_str().ok_or("case without a name")?;
        let text = case["problem"].to_string();
        let problem = Problem::from_json(&text)?;
        let mut poses = vec![0.0; 16 * problem.samples()];
        let solve_s = median_seconds(budget, || {
            black_box(solve(black_box(&problem)).ok());
        });
        let into_s = median_seconds(budget, || {
            black_box(solve_poses_into(black_box(&problem), &mut poses).ok());
        });
        let parse_solve_s = median_seconds(budget, || {
            black_box(
                Problem::from_json(black_box(&text))
                    .and_then(|p| solve(&p))
                    .ok(),
            );
        });
        out.insert(
            name.to_string(),
            serde_json::json!({ "solve": solve_s, "solveInto": into_s, "parseAndSolve": parse_solve_s }),
        );
    }
    println!("{}", serde_json::Value::Object(out));
    Ok(())
}
