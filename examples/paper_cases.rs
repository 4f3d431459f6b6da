//! The paper's section-5 cases solved by every method that applies, with the
//! builder API: `cargo run --release --example paper_cases`.
//!
//! For each case it prints the functional of every method, the solver figures,
//! and the largest rotation difference from the relaxation over the samples
//! (the paper's "no noticeable difference between the true and the projected
//! motions", in radians).

use se3_motion::paper::boundary as paper_boundary;
use se3_motion::{so3, solve, Body, Kind, Method, MethodChoice, Motion, Problem};

fn rotation_at(m: &Motion, k: usize) -> nalgebra::Matrix3<f64> {
    let p = &m.poses[16 * k..16 * k + 16];
    nalgebra::Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

fn run() -> se3_motion::Result<()> {
    // Inertias in the paper's convention (m/24): the cube G = 4I, the slab diag(52, 4, 52).
    let cube = Body::from_inertia([4.0, 4.0, 4.0], 12.0)?;
    let slab = Body::from_inertia([52.0, 4.0, 52.0], 12.0)?;
    let cases = [
        (
            "Fig. 2, cube, minimum acceleration",
            Kind::MinimumAcceleration,
            cube,
        ),
        ("Fig. 3, slab, geodesic", Kind::Geodesic, slab),
        ("cube, geodesic", Kind::Geodesic, cube),
    ];
    for (title, kind, body) in cases {
        println!("{title}");
        let base = Problem::new(kind, body, paper_boundary())?.with_samples(1001)?;
        let reference = solve(&base.clone().with_method(MethodChoice::Relaxation)?)?;
        for method in [
            MethodChoice::ClosedForm,
            MethodChoice::Relaxation,
            MethodChoice::Projection,
        ] {
            let problem = match base.clone().with_method(method) {
                Ok(p) => p,
                Err(e) => {
                    println!("  {:<12} not applicable: {e}", method.as_str());
                    continue;
                }
            };
            let m = solve(&problem)?;
            let difference = (0..m.samples())
                .map(|k| so3::angle_between(&rotation_at(&m, k), &rotation_at(&reference, k)))
                .fold(0.0, f64::max);
            let figures = match m.method {
                Method::Relaxation => format!(
                    "{} Newton iterations, residual {:.1e}, mesh {}, {} branch",
                    m.iterations,
                    m.residual,
                    m.mesh.unwrap_or(0),
                    m.branch.map_or("?", |b| b.as_str())
                ),
                Method::Projection => format!(
                    "singularity margin {:.4}",
                    m.singularity_margin.unwrap_or(f64::NAN)
                ),
                Method::ClosedForm => "eqs. (15)-(18)".to_owned(),
            };
            println!(
                "  {:<12} functional {:>12.6}  max |ΔR| vs relaxation {:.2e} rad  ({figures})",
                m.method.as_str(),
                m.energy,
                difference
            );
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("{e}");
        std::process::exit(2);
    }
}
