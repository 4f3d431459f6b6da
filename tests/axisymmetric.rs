//! The relaxation against an independent exact solution: geodesics of an
//! axisymmetric body, found here without any of the crate's solvers.
//!
//! With principal moments b, b about two axes and a about the symmetry axis e,
//! every geodesic of SO(3) under the metric ωᵀGω (a free rigid body) is a
//! regular precession
//!
//!   R(t) = exp(tû) R0 exp(tkê),  ω(t) = R(t)ᵀu + k e,  k = β (R0ᵀu)·e,  β = b/a − 1:
//!
//! the spatial angular momentum R G ω = b u + (a k − (b − a)(R0ᵀu)·e) R e is
//! then the constant b u. R(1) = R1 makes u a logarithm of
//! Q(k) = R1 exp(−kê) R0ᵀ, so the geodesics from R0 to R1 are the roots of the
//! scalar g(k) = β (R0ᵀu(k))·e − k along each continuous branch u(k) of the
//! logarithm. Each has the constant energy E = ω(0)ᵀGω(0) (the crate's
//! convention, eq. 11: no ½) = b(|u|² + β p²), p = (R0ᵀu)·e, so a feasible
//! curve's energy E⁺ bounds the minimizer's |u| and k (see [`Search::new`]);
//! the test scans that finite range, refines every root by bisection and keeps
//! the cheapest. It uses only `so3::{exp, log}` of the crate, and checks the
//! precession itself against the RK4 shooting of tests/relaxation_support.
#![cfg(not(target_arch = "wasm32"))]

mod relaxation_support;

use nalgebra::{Matrix3, Vector3};
use relaxation_support::shoot_geodesic;
use se3_motion::closed_form::AxisymmetricGeodesic;
use se3_motion::{
    so3, solve, Body, BoundaryConditions, Branch, Endpoint, Motion, Problem, Trajectory,
};
use std::f64::consts::{PI, TAU};

/// The README's accuracy claim for the relaxation's rotations, rad.
const ROTATION_TOLERANCE: f64 = 1e-6;

/// Relative tolerance of the relaxation's energy. The README claims none; its
/// E is Simpson's rule on the collocated ω, whose error follows the rotations'
/// (δE/E ≈ 2δω·Gω/ωᵀGω), so the same 1e-6. Measured at most 5e-8.
const ENERGY_TOLERANCE: f64 = 1e-6;

/// A body with moments b, b and a about its symmetry axis `axis` (0, 1, 2).
#[derive(Clone, Copy, Debug)]
struct Axisymmetric {
    axis: usize,
    a: f64,
    b: f64,
}

impl Axisymmetric {
    fn inertia(&self) -> Vector3<f64> {
        let mut g = Vector3::repeat(self.b);
        g[self.axis] = self.a;
        g
    }
    fn e(&self) -> Vector3<f64> {
        Vector3::ith(self.axis, 1.0)
    }
    fn beta(&self) -> f64 {
        self.b / self.a - 1.0
    }
    /// ωᵀGω, the energy density of eq. (11) without the translation.
    fn density(&self, w: &Vector3<f64>) -> f64 {
        w.component_mul(&self.inertia()).dot(w)
    }
}

/// The precession R(t) = exp(tû) R0 exp(tkê) from `r0`.
#[derive(Clone, Copy, Debug)]
struct Precession {
    u: Vector3<f64>,
    k: f64,
    r0: Matrix3<f64>,
}

impl Precession {
    fn rotation(&self, body: &Axisymmetric, t: f64) -> Matrix3<f64> {
        so3::exp(&(self.u * t)) * self.r0 * so3::exp(&(body.e() * (self.k * t)))
    }
    fn omega(&self, body: &Axisymmetric, t: f64) -> Vector3<f64> {
        self.rotation(body, t).transpose() * self.u + body.e() * self.k
    }
    /// ∫ωᵀGω: the density is constant in t (|Rᵀu| = |u| and u·R(t)e = u·R0e),
    /// for any k, geodesic or not.
    fn energy(&self, body: &Axisymmetric) -> f64 {
        body.density(&self.omega(body, 0.0))
    }
}

/// The exhaustive search for the geodesics from R0 to R1.
struct Search {
    body: Axisymmetric,
    r0: Matrix3<f64>,
    r1: Matrix3<f64>,
    /// Every geodesic of energy up to this is among the roots found.
    bound: f64,
    k_max: f64,
    windings: i32,
}

/// A geodesic found: the precession and its energy.
#[derive(Clone, Copy, Debug)]
struct Geodesic {
    precession: Precession,
    energy: f64,
}

impl Search {
    /// The search for every geodesic up to (1 + `margin`) E⁺, E⁺ the energy of
    /// the cheapest of a few feasible curves.
    fn new(body: Axisymmetric, r0: Matrix3<f64>, r1: Matrix3<f64>, margin: f64) -> Search {
        let mut search = Search {
            body,
            r0,
            r1,
            bound: f64::INFINITY,
            k_max: 0.0,
            windings: 0,
        };
        let (b, beta, e) = (body.b, body.beta(), body.e());
        // E⁺: feasible curves from R0 to R1 bound the minimum from above. The
        // precession-shaped curves with u = log Q(k) reach R1 for every k; and
        // the bi-invariant curve R0 exp(t log(R0ᵀR1)) has ω = log(R0ᵀR1).
        let mut upper = body.density(&so3::log(&(r0.transpose() * r1)));
        for i in -512..=512 {
            let k = TAU * i as f64 / 256.0;
            let u0 = so3::log(&search.q(k));
            for j in -1..=1 {
                let u = winding(&u0, j);
                upper = upper.min(Precession { u, k, r0 }.energy(&body));
            }
        }
        // Beyond E⁺, so that the second-cheapest geodesic is known whenever it
        // costs less than (1 + margin) E⁺ (and otherwise the gap is at least that).
        search.bound = (1.0 + margin) * upper;
        // E = b(|u|² + β p²) ≥ b(1 + min(β, 0))|u|² since p² ≤ |u|², so |u| ≤ U;
        // and k = β p, |k| ≤ |β| U. For β > 0 also E ≥ b(ψ² + k²/β) with ψ the
        // angle from R0e to R1e (the axis must get there: |u| ≥ ψ).
        let u_max = (search.bound / (b * (1.0 + beta.min(0.0)))).sqrt();
        let (from, to) = (r0 * e, r1 * e);
        let psi = from.cross(&to).norm().atan2(from.dot(&to));
        search.k_max = beta.abs() * u_max;
        if beta > 0.0 {
            let k_max = (beta * (search.bound / b - psi * psi).max(0.0)).sqrt();
            search.k_max = search.k_max.min(k_max);
        }
        search.k_max = search.k_max * (1.0 + 1e-9) + 1e-9;
        // Logarithms n(θ − 2πj) with |θ − 2πj| ≤ U, and one more each way.
        search.windings = (u_max / TAU).ceil() as i32 + 1;
        search
    }

    fn q(&self, k: f64) -> Matrix3<f64> {
        self.r1 * so3::exp(&(self.body.e() * -k)) * self.r0.transpose()
    }

    /// The logarithm of Q(k) nearest `reference`. All logarithms lie on one line,
    /// n(θ − 2πj), so this is the continuation of the branch through `reference`;
    /// the principal one's switch of n at θ = π is then invisible.
    fn log_near(&self, k: f64, reference: &Vector3<f64>) -> Vector3<f64> {
        let u0 = so3::log(&self.q(k));
        let theta = u0.norm();
        if theta < 1e-300 {
            // Q = I exactly: the full turns keep the reference's direction.
            let r = reference.norm();
            return if r < PI {
                u0
            } else {
                reference * (TAU * (r / TAU).round() / r)
            };
        }
        let n = u0 / theta;
        let j = ((theta - n.dot(reference)) / TAU).round();
        n * (theta - TAU * j)
    }

    /// g(k) = β (R0ᵀu)·e − k: zero exactly on the geodesics.
    fn residual(&self, k: f64, u: &Vector3<f64>) -> f64 {
        self.body.beta() * (self.r0.transpose() * u).dot(&self.body.e()) - k
    }

    /// Every geodesic of energy ≤ `self.bound`, cheapest first.
    fn geodesics(&self) -> Vec<Geodesic> {
        let step = TAU / 1024.0;
        let start = -self.k_max;
        let u0 = so3::log(&self.q(start));
        let mut roots = Vec::new();
        for j in -self.windings..=self.windings + 1 {
            let (mut k, mut u) = (start, winding(&u0, j));
            let mut g = self.residual(k, &u);
            let mut h = step;
            while k < self.k_max {
                let next = (k + h).min(self.k_max);
                let u_next = self.log_near(next, &u);
                // A branch moves fast where Q(k) passes near the identity (its n
                // swings): shorter steps there, so that it is followed, not lost.
                if (u_next - u).norm() > 0.25 {
                    h *= 0.5;
                    assert!(h > 1e-12, "Q(k) passes through the identity near k = {k}");
                    continue;
                }
                let g_next = self.residual(next, &u_next);
                if (g < 0.0) != (g_next < 0.0) {
                    roots.push(self.bisect((k, u, g), (next, u_next, g_next)));
                }
                (k, u, g) = (next, u_next, g_next);
                h = (2.0 * h).min(step);
            }
        }
        let mut geodesics: Vec<Geodesic> = roots
            .into_iter()
            .map(|precession| Geodesic {
                precession,
                energy: precession.energy(&self.body),
            })
            .filter(|g| g.energy <= self.bound)
            .collect();
        geodesics.sort_by(|x, y| x.energy.total_cmp(&y.energy));
        for g in &geodesics {
            let landing = so3::angle_between(&g.precession.rotation(&self.body, 1.0), &self.r1);
            assert!(landing < 1e-12, "a root lands {landing:e} rad from R1");
        }
        geodesics
    }

    /// The cheapest geodesic and a lower bound for the energy of the next: the
    /// second root found, or the search's bound when there is none.
    fn minimizer(&self) -> (Geodesic, f64) {
        let geodesics = self.geodesics();
        let best = *geodesics
            .first()
            .expect("a geodesic below the feasible bound E⁺");
        let next = geodesics.get(1).map_or(self.bound, |g| g.energy);
        (best, next)
    }

    /// Bisection of g to adjacent doubles, following the branch from `lo`.
    fn bisect(
        &self,
        mut lo: (f64, Vector3<f64>, f64),
        mut hi: (f64, Vector3<f64>, f64),
    ) -> Precession {
        loop {
            let k = 0.5 * (lo.0 + hi.0);
            if k <= lo.0 || k >= hi.0 {
                break;
            }
            let u = self.log_near(k, &lo.1);
            let g = self.residual(k, &u);
            if (g < 0.0) == (lo.2 < 0.0) {
                lo = (k, u, g);
            } else {
                hi = (k, u, g);
            }
        }
        let (k, u, _) = if lo.2.abs() <= hi.2.abs() { lo } else { hi };
        Precession { u, k, r0: self.r0 }
    }
}

/// The j-th logarithm n(θ − 2πj) after the principal one u0 = θn.
fn winding(u0: &Vector3<f64>, j: i32) -> Vector3<f64> {
    let theta = u0.norm();
    if j == 0 || theta == 0.0 {
        return *u0;
    }
    u0 * (1.0 - TAU * j as f64 / theta)
}

/// A deterministic xorshift64* generator for the random cases.
struct XorShift(u64);

impl XorShift {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> Vector3<f64> {
        loop {
            let v =
                Vector3::new(self.next(), self.next(), self.next()) * 2.0 - Vector3::repeat(1.0);
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// The relaxation's geodesic from exp(σ0) at the origin to exp(σ1) at `d1`,
/// the way round `branch` when given.
fn relaxation(
    body: &Axisymmetric,
    mass: f64,
    s0: &Vector3<f64>,
    s1: &Vector3<f64>,
    d1: &Vector3<f64>,
    samples: usize,
    branch: Option<Branch>,
) -> se3_motion::Result<Motion> {
    let g = body.inertia();
    let branch = branch.map_or(String::new(), |b| {
        format!(r#", "branch": "{}""#, b.as_str())
    });
    let json = format!(
        r#"{{"kind": "geodesic", "method": "relaxation",
            "body": {{"inertia": [{:?}, {:?}, {:?}], "mass": {mass:?}}},
            "start": {{"rotation": [{:?}, {:?}, {:?}], "position": [0, 0, 0]}},
            "end": {{"rotation": [{:?}, {:?}, {:?}], "position": [{:?}, {:?}, {:?}]}},
            "samples": {samples}{branch}}}"#,
        g.x, g.y, g.z, s0.x, s0.y, s0.z, s1.x, s1.y, s1.z, d1.x, d1.y, d1.z
    );
    solve(&Problem::from_json(&json).expect("a valid problem"))
}

fn rotation_at(motion: &Motion, k: usize) -> Matrix3<f64> {
    let p = &motion.poses[16 * k..16 * k + 16];
    Matrix3::new(p[0], p[4], p[8], p[1], p[5], p[9], p[2], p[6], p[10])
}

/// The largest angle between the motion's rotations and the precession's.
fn rotation_error(motion: &Motion, body: &Axisymmetric, exact: &Precession) -> f64 {
    let last = (motion.samples() - 1) as f64;
    (0..motion.samples())
        .map(|k| {
            let expected = exact.rotation(body, k as f64 / last);
            so3::angle_between(&rotation_at(motion, k), &expected)
        })
        .fold(0.0, f64::max)
}

/// The motion's rotational energy: E (11) less the straight line's m‖d1 − d0‖².
fn rotational_energy(motion: &Motion, mass: f64, d1: &Vector3<f64>) -> f64 {
    motion.energy - mass * d1.norm_squared()
}

#[test]
fn a_regular_precession_is_a_free_rigid_body() {
    // The formula above, checked before it is trusted: ω(t) = R(t)ᵀu + k e with
    // k = β (R0ᵀu)·e solves Euler's equation Gω̇ = (Gω) × ω (central differences),
    // RᵀṘ = ω̂ (differences of R), and R(t) is RK4 shooting's from (R0, ω(0)).
    // Measured: the differences agree to 1.4e-11 and 6e-10 relative (their own
    // truncation and rounding), the shooting to 8.5e-14 rad.
    let mut rng = XorShift(0x5EED_0FA7_15EE_D001);
    for case in 0..12 {
        let beta = if case % 2 == 0 {
            10f64.powf(3.0 * rng.next())
        } else {
            -0.5 * rng.next()
        };
        let body = Axisymmetric {
            axis: case % 3,
            a: 2.0 / (1.0 + beta),
            b: 2.0,
        };
        let r0 = so3::exp(&(rng.unit() * (PI * rng.next())));
        let u = rng.unit() * (3.0 * rng.next());
        let k = body.beta() * (r0.transpose() * u).dot(&body.e());
        let exact = Precession { u, k, r0 };
        let g = body.inertia();
        let scale = 1.0 + k.abs() + u.norm();
        for t in [0.1, 0.5, 0.9] {
            let h = 1e-5 / scale;
            let w = exact.omega(&body, t);
            let w_dot = (exact.omega(&body, t + h) - exact.omega(&body, t - h)) / (2.0 * h);
            let euler = w_dot.component_mul(&g) - w.component_mul(&g).cross(&w);
            assert!(
                euler.norm() < 1e-8 * g.max() * scale * scale,
                "case {case}, t {t}: Euler's equation off by {euler:e}"
            );
            let r = exact.rotation(&body, t);
            let r_dot = (exact.rotation(&body, t + h) - exact.rotation(&body, t - h)) / (2.0 * h);
            let w_fd = so3::vee(&(r.transpose() * r_dot));
            assert!(
                (w_fd - w).norm() < 1e-8 * scale,
                "case {case}, t {t}: RᵀṘ ≠ ω̂"
            );
        }
        // RK4 from (R0, ω(0)) with h = 1/(2000⌈1 + |ω|⌉).
        let steps = 200 * (1.0 + exact.omega(&body, 0.0).norm()).ceil() as usize;
        let shot = shoot_geodesic(&g, &r0, &exact.omega(&body, 0.0), 11, steps);
        for (i, r) in shot.iter().enumerate() {
            let error = so3::angle_between(r, &exact.rotation(&body, i as f64 / 10.0));
            assert!(
                error < 1e-10,
                "case {case}, t {}: {error:e} rad from RK4",
                i as f64 / 10.0
            );
        }
    }
}

#[test]
fn the_slab_of_figure_3_is_the_exact_minimizer() {
    // G = diag(52, 4, 52): symmetric about y, a = 4, b = 52 (β = 12); m = 12.
    let body = Axisymmetric {
        axis: 1,
        a: 4.0,
        b: 52.0,
    };
    let (s0, s1) = (Vector3::zeros(), Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0));
    let d1 = Vector3::new(8.0, 10.0, 12.0);
    // Up to 4E⁺ there are three geodesics (measured: rotational energies 132.914,
    // 221.409 and 353.857, with k = 1.216, −4.466, 6.897).
    let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 3.0);
    let (best, next) = search.minimizer();
    assert!(next > 1.5 * best.energy, "{next} vs {}", best.energy);
    let motion = relaxation(&body, 12.0, &s0, &s1, &d1, 101, None).expect("the slab converges");
    // Measured: 1.6e-8 rad, and 4.9e-9 relative in the energy.
    let error = rotation_error(&motion, &body, &best.precession);
    assert!(
        error < ROTATION_TOLERANCE,
        "{error:e} rad from the exact geodesic"
    );
    let energy = rotational_energy(&motion, 12.0, &d1);
    assert!(
        (energy - best.energy).abs() < ENERGY_TOLERANCE * best.energy,
        "relaxation {energy}, exact {}",
        best.energy
    );
}

/// A random case: body, end rotations (relative angle up to 3 rad), end position.
struct Case {
    body: Axisymmetric,
    s0: Vector3<f64>,
    s1: Vector3<f64>,
    d1: Vector3<f64>,
}

fn random_case(rng: &mut XorShift, prolate: bool) -> Case {
    let beta = if prolate {
        10f64.powf(3.0 * rng.next())
    } else {
        // a up to 2b (the triangle inequality's limit): β ∈ [−1/2, −0.01].
        -0.5 * (1.0 - 0.98 * rng.next())
    };
    let b = 10f64.powf(2.0 * rng.next() - 1.0);
    let body = Axisymmetric {
        axis: ((3.0 * rng.next()) as usize).min(2),
        a: b / (1.0 + beta),
        b,
    };
    let s0 = rng.unit() * (PI * rng.next());
    let relative = rng.unit() * (3.0 * rng.next());
    let s1 = so3::log(&(so3::exp(&s0) * so3::exp(&relative)));
    Case {
        body,
        s0,
        s1,
        d1: rng.unit() * 2.0,
    }
}

#[test]
fn random_axisymmetric_bodies_take_the_exact_minimizer() {
    // 15 prolate bodies (β from 1 to 1e3) alternating with 15 oblate ones.
    // Measured: all 30 have a unique minimizer (nothing else within 1% of E⁺);
    // the relaxation is at most 9.5e-8 rad from it, with the energy within
    // 3.4e-8 relative, always the short way round on mesh 25. With the bound at
    // 4E⁺ the search finds up to 16 geodesics (β = 281), the next one at least
    // 2.6% dearer. A wider one-off sweep (2,000 cases, relative angles up to
    // 3.14159 rad, β up to 1e6) found no case where the relaxation missed the
    // minimizer; its energy came out below the exact one by up to 3.8e-8 relative
    // (Simpson on the collocated ω, not a missed geodesic: the rotations agreed).
    let mut rng = XorShift(0x00A5_1C0F_FEE5_2026);
    let mut checked = 0;
    for case in 0..30 {
        let Case { body, s0, s1, d1 } = random_case(&mut rng, case % 2 == 0);
        let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 0.01);
        let (best, next) = search.minimizer();
        let motion = relaxation(&body, 1.0, &s0, &s1, &d1, 51, None)
            .unwrap_or_else(|e| panic!("case {case} ({body:?}): {e}"));
        let energy = rotational_energy(&motion, 1.0, &d1);
        // (b) Below the exact minimum would be a geodesic the search missed.
        assert!(
            energy > best.energy * (1.0 - ENERGY_TOLERANCE),
            "case {case} ({body:?}): relaxation {energy} below the exact minimum {}",
            best.energy
        );
        // (a) Where the minimizer is unique by a clear margin, it is the motion.
        if next < best.energy * (1.0 + 1e-6) {
            continue;
        }
        checked += 1;
        let error = rotation_error(&motion, &body, &best.precession);
        assert!(
            error < ROTATION_TOLERANCE,
            "case {case} ({body:?}): {error:e} rad from the exact minimizer"
        );
        assert!(
            (energy - best.energy).abs() < ENERGY_TOLERANCE * best.energy,
            "case {case} ({body:?}): relaxation {energy}, exact {}",
            best.energy
        );
    }
    assert!(
        checked >= 25,
        "only {checked} cases with a unique minimizer"
    );
}

#[test]
fn a_symmetric_needle_takes_the_exact_minimizer() {
    // G = diag(1e-6, 1, 1): β ≈ 1e6, spinning about the axis costs nearly
    // nothing, so geodesics differing by axial turns (k by about 2π) differ in
    // energy by only about a(2π)². Measured: 15 to 91 geodesics within 1% of
    // E⁺, up to 9 of them within 1e-4 of the minimum; the next one 2.8e-6
    // (the near half-turn, case 6) to 1.5e-4 dearer. The relaxation converged
    // on all 7, each time to the minimizer: at most 3.5e-8 rad from it, the
    // energy within 1e-8 relative. (In a one-off sweep of 600 random needles it
    // never failed, and took the cheapest even where the gap was below 1e-6;
    // about 1 in 8,000 random needles ends in a "raise maxIterations" error.)
    let body = Axisymmetric {
        axis: 0,
        a: 1e-6,
        b: 1.0,
    };
    let cases = [
        (Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0)),
        (Vector3::zeros(), Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0)),
        (Vector3::new(0.3, -0.2, 0.5), Vector3::new(1.2, -0.4, 0.9)),
        (Vector3::new(-1.0, 0.5, 0.2), Vector3::new(0.4, 2.0, -0.3)),
        (Vector3::new(0.0, 0.0, 1.0), Vector3::new(2.5, 0.5, 0.5)),
        (Vector3::new(0.7, 0.7, 0.0), Vector3::new(0.1, 0.2, 0.3)),
        (Vector3::new(0.2, 0.1, 0.0), Vector3::new(0.3, 3.0, 0.4)),
    ];
    let d1 = Vector3::new(1.0, 0.0, 0.0);
    for (case, (s0, s1)) in cases.iter().enumerate() {
        let search = Search::new(body, so3::exp(s0), so3::exp(s1), 0.01);
        let (best, next) = search.minimizer();
        let gap = next - best.energy;
        assert!(gap > 1e-6 * best.energy, "case {case}: no clear minimizer");
        let motion = relaxation(&body, 1.0, s0, s1, &d1, 51, None)
            .unwrap_or_else(|e| panic!("needle case {case}: the relaxation fails: {e}"));
        let error = rotation_error(&motion, &body, &best.precession);
        assert!(
            error < ROTATION_TOLERANCE,
            "case {case}: {error:e} rad from the exact minimizer"
        );
        // Nearer the minimum than the next geodesic, as well as accurate.
        let energy = rotational_energy(&motion, 1.0, &d1);
        assert!(
            (energy - best.energy).abs() < (ENERGY_TOLERANCE * best.energy).min(0.5 * gap),
            "case {case}: relaxation {energy}, exact {}, next {next}",
            best.energy
        );
    }
}

/// The crate's axisymmetric closed form for the body and ends of a case.
fn closed_form(
    body: &Axisymmetric,
    s0: &Vector3<f64>,
    s1: &Vector3<f64>,
    branch: Option<Branch>,
) -> AxisymmetricGeodesic {
    let g = body.inertia();
    let body = Body::from_inertia([g.x, g.y, g.z], 1.0).expect("a body");
    let bc = BoundaryConditions {
        start: Endpoint::at_rest(so3::exp(s0), Vector3::zeros()),
        end: Endpoint::at_rest(so3::exp(s1), Vector3::zeros()),
    };
    AxisymmetricGeodesic::new(&body, &bc, branch).expect("the closed form")
}

/// The largest angle between the closed form's rotations and the precession's.
fn closed_form_error(
    geodesic: &mut AxisymmetricGeodesic,
    body: &Axisymmetric,
    exact: &Precession,
) -> f64 {
    (0..=100)
        .map(|i| {
            let t = f64::from(i) / 100.0;
            so3::angle_between(&geodesic.state(t).rotation, &exact.rotation(body, t))
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_closed_form_is_the_exact_minimizer() {
    let mut rng = XorShift(0x0C10_5ED0_F0E5_2026);
    let slab = Axisymmetric {
        axis: 1,
        a: 4.0,
        b: 52.0,
    };
    let needle = Axisymmetric {
        axis: 0,
        a: 1e-6,
        b: 1.0,
    };
    let mut cases = vec![(
        slab,
        Vector3::zeros(),
        Vector3::new(PI / 6.0, PI / 3.0, PI / 2.0),
    )];
    for case in 0..60 {
        let Case { body, s0, s1, .. } = random_case(&mut rng, case % 2 == 0);
        cases.push((body, s0, s1));
    }
    for _ in 0..10 {
        let s0 = rng.unit() * (PI * rng.next());
        cases.push((needle, s0, rng.unit() * (PI * rng.next())));
    }
    let mut worst = (0.0_f64, 0.0_f64);
    for (case, (body, s0, s1)) in cases.iter().enumerate() {
        let search = Search::new(*body, so3::exp(s0), so3::exp(s1), 0.01);
        let (best, next) = search.minimizer();
        let mut geodesic = closed_form(body, s0, s1, None);
        let energy = geodesic.energy();
        assert!(
            energy <= best.energy * (1.0 + 1e-12),
            "case {case} ({body:?}): {energy} above the exact minimum {}",
            best.energy
        );
        assert!(
            energy >= best.energy * (1.0 - 1e-12),
            "case {case} ({body:?}): {energy} below the exact minimum {}: a root missed by the test",
            best.energy
        );
        if next > best.energy * (1.0 + 1e-6) {
            let error = closed_form_error(&mut geodesic, body, &best.precession);
            worst = (
                worst.0.max(error),
                worst.1.max((energy - best.energy).abs() / best.energy),
            );
            assert!(error < 1e-10, "case {case} ({body:?}): {error:e} rad");
        }
    }
    eprintln!("worst {worst:?}");
}

/// The unit quaternion [x, y, z, w] of exp(v̂), continuous in v (not sign-normalized).
fn quaternion_of(v: &Vector3<f64>) -> [f64; 4] {
    let angle = v.norm();
    let s = if angle > 0.0 {
        (0.5 * angle).sin() / angle
    } else {
        0.5
    };
    [v.x * s, v.y * s, v.z * s, (0.5 * angle).cos()]
}

fn quaternion_product(p: [f64; 4], q: [f64; 4]) -> [f64; 4] {
    let (pv, qv) = (
        Vector3::new(p[0], p[1], p[2]),
        Vector3::new(q[0], q[1], q[2]),
    );
    let v = qv * p[3] + pv * q[3] + pv.cross(&qv);
    [v.x, v.y, v.z, p[3] * q[3] - pv.dot(&qv)]
}

/// The way round of a precession: its quaternion lift exp(u/2)·q0·exp(ke/2)
/// ends at q0·c for the short way (c the quaternion of R0ᵀR1 with w ≥ 0), at −q0·c
/// for the long way.
fn way_round(
    body: &Axisymmetric,
    precession: &Precession,
    s0: &Vector3<f64>,
    s1: &Vector3<f64>,
) -> Branch {
    let q0 = quaternion_of(s0);
    let lifted = quaternion_product(
        quaternion_product(quaternion_of(&precession.u), q0),
        quaternion_of(&(body.e() * precession.k)),
    );
    let c = so3::to_quaternion(&(so3::exp(s0).transpose() * so3::exp(s1)));
    let short = quaternion_product(q0, c);
    let dot: f64 = (0..4).map(|i| lifted[i] * short[i]).sum();
    if dot > 0.0 {
        Branch::Short
    } else {
        Branch::Long
    }
}

/// The cheapest of `geodesics` (cheapest first) the way round `branch`, and a
/// lower bound for the next of that class: its second, or the search's bound.
fn cheapest_way_round(
    search: &Search,
    geodesics: &[Geodesic],
    s0: &Vector3<f64>,
    s1: &Vector3<f64>,
    branch: Branch,
) -> Option<(Geodesic, f64)> {
    let mut of_class = geodesics
        .iter()
        .filter(|g| way_round(&search.body, &g.precession, s0, s1) == branch);
    let best = *of_class.next()?;
    Some((best, of_class.next().map_or(search.bound, |g| g.energy)))
}

#[test]
fn the_closed_form_takes_each_way_round_at_its_exact_minimum() {
    let mut rng = XorShift(0x0B4A_2C4E_5EED_2026);
    let mut compared = 0;
    for case in 0..40 {
        let Case { body, s0, s1, .. } = random_case(&mut rng, case % 2 == 0);
        let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 3.0);
        let geodesics = search.geodesics();
        for branch in [Branch::Short, Branch::Long] {
            let Some((best, next)) = cheapest_way_round(&search, &geodesics, &s0, &s1, branch)
            else {
                continue; // none below the search's bound
            };
            let mut geodesic = closed_form(&body, &s0, &s1, Some(branch));
            assert_eq!(geodesic.branch(), branch);
            let energy = geodesic.energy();
            assert!(
                (energy - best.energy).abs() <= 1e-12 * best.energy,
                "case {case} {branch:?}: {energy} vs the exact {}",
                best.energy
            );
            if next > best.energy * (1.0 + 1e-6) {
                let error = closed_form_error(&mut geodesic, &body, &best.precession);
                assert!(error < 1e-10, "case {case} {branch:?}: {error:e} rad");
                compared += 1;
            }
        }
    }
    assert!(compared >= 60, "{compared}");
}

/// Each way round asked of the relaxation is that class's cheapest geodesic,
/// as this file's own search finds it (not the crate's closed form).
///
/// Regression (review of the numerics, session 13): `"branch": "long"` on a body
/// with two equal moments returned a long-class geodesic that was not the
/// cheapest, in 17 of 400 random problems (up to 3.5× dearer): none of the
/// relaxation's candidates starts near a loop that spins about the symmetry axis.
/// Without the seeding of src/relaxation/seed.rs, case 6 gives 6.93 against 1.78.
/// Measured with it: 67 ways round compared, none failed.
#[test]
fn regression_each_way_round_of_the_relaxation_is_its_cheapest_geodesic() {
    let mut rng = XorShift(0x5EED_0013_A71C_2026);
    let (mut compared, mut failed) = (0, 0);
    for case in 0..40 {
        let Case { body, s0, s1, d1 } = random_case(&mut rng, case % 2 == 0);
        // Up to 30 E⁺: the long way can cost many times the short one.
        let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 30.0);
        let geodesics = search.geodesics();
        for branch in [Branch::Short, Branch::Long] {
            let Some((best, next)) = cheapest_way_round(&search, &geodesics, &s0, &s1, branch)
            else {
                continue; // none below the search's bound
            };
            let motion = match relaxation(&body, 1.0, &s0, &s1, &d1, 51, Some(branch)) {
                Ok(m) => m,
                // An honest failure (the loop leaves the chart of (7)) is not a wrong answer.
                Err(se3_motion::Error::NotConverged { .. }) => {
                    failed += 1;
                    continue;
                }
                Err(e) => panic!("case {case} {branch:?} ({body:?}): {e}"),
            };
            assert_eq!(motion.branch, Some(branch));
            let energy = rotational_energy(&motion, 1.0, &d1);
            assert!(
                (energy - best.energy).abs() < ENERGY_TOLERANCE * best.energy,
                "case {case} {branch:?} ({body:?}): relaxation {energy}, cheapest of the class {}",
                best.energy
            );
            if next > best.energy * (1.0 + 1e-6) {
                let error = rotation_error(&motion, &body, &best.precession);
                assert!(
                    error < ROTATION_TOLERANCE,
                    "case {case} {branch:?}: {error:e} rad"
                );
            }
            compared += 1;
        }
    }
    assert!(
        compared >= 60 && failed <= 10,
        "{compared} compared, {failed} failed"
    );
}

/// The review's case: G = diag(4.784, 4.784, 1.605), long E = 121.07 against the
/// cheapest long loop's 63.28 (rotational parts; the crate's closed form agrees with
/// the test's search).
#[test]
fn regression_the_long_way_of_a_reviewed_axisymmetric_case_is_its_cheapest_loop() {
    let body = Axisymmetric {
        axis: 2,
        a: 1.6051571674354663,
        b: 4.7842879393567195,
    };
    let s0 = Vector3::new(1.2253544055660808, -1.711696808769848, 1.64837227260807);
    let s1 = Vector3::new(0.141972734540593, -0.7558573525326158, 1.6650759758373515);
    let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 30.0);
    let (best, _) = cheapest_way_round(&search, &search.geodesics(), &s0, &s1, Branch::Long)
        .expect("a long-way geodesic");
    let motion = relaxation(
        &body,
        1.0,
        &s0,
        &s1,
        &Vector3::zeros(),
        101,
        Some(Branch::Long),
    )
    .expect("solves");
    let energy = rotational_energy(&motion, 1.0, &Vector3::zeros());
    assert!((best.energy - 63.2833).abs() < 1e-3, "{}", best.energy);
    assert!(
        (energy - best.energy).abs() < ENERGY_TOLERANCE * best.energy,
        "{energy}"
    );
    assert!(rotation_error(&motion, &body, &best.precession) < ROTATION_TOLERANCE);
}

/// Where R(0)ᵀR(1) is a turn about the symmetry axis (or none), every axis is
/// the axis of a full loop: an oblate body's long way round is then partly about
/// a transverse axis, cheaper than spinning the long way about e.
#[test]
fn an_oblate_body_loops_the_long_way_partly_about_a_transverse_axis() {
    let disc = Axisymmetric {
        axis: 0,
        a: 2.0,
        b: 1.0,
    };
    let s0 = Vector3::new(0.3, -0.2, 0.5);
    // Between coinciding ends (within 1e-6 rad) every full turn about a transverse axis
    // is a cheapest long way round: none to choose, an error on `branch`.
    for delta in [0.0, 1e-9, 5e-7] {
        let s1 = so3::log(&(so3::exp(&s0) * so3::exp(&(Vector3::new(0.0, 0.6, 0.8) * delta))));
        let g = disc.inertia();
        let body = Body::from_inertia([g.x, g.y, g.z], 1.0).expect("a body");
        let bc = BoundaryConditions {
            start: Endpoint::at_rest(so3::exp(&s0), Vector3::zeros()),
            end: Endpoint::at_rest(so3::exp(&s1), Vector3::zeros()),
        };
        let error =
            AxisymmetricGeodesic::new(&body, &bc, Some(Branch::Long)).expect_err("coinciding");
        assert_eq!(error.field(), "branch", "{error}");
        assert!(error.to_string().contains("no long way round"), "{error}");
    }
    for kappa in [0.0, 1.0, -2.5] {
        // Exactly a turn about e, then off it by δ about a transverse axis: the
        // loop's axis is then fixed by the ends, and its energy within about δ.
        // For κ = 0 the exact loop is a full turn about a transverse axis, E = b(2π)².
        let mut exact = if kappa == 0.0 {
            disc.b * TAU * TAU
        } else {
            f64::NAN
        };
        let deltas: &[f64] = if kappa == 0.0 {
            &[1e-5, 1e-3]
        } else {
            &[0.0, 1e-9, 1e-6, 1e-3]
        };
        for &delta in deltas {
            let tilt = so3::exp(&(Vector3::new(0.0, 0.6, 0.8) * delta));
            let s1 = so3::log(&(so3::exp(&s0) * so3::exp(&(disc.e() * kappa)) * tilt));
            let case = format!("κ {kappa}, δ {delta}");
            let mut geodesic = closed_form(&disc, &s0, &s1, Some(Branch::Long));
            assert_eq!(geodesic.branch(), Branch::Long);
            let energy = geodesic.energy();
            let spin = disc.a * (TAU - kappa.abs()).powi(2);
            assert!(
                energy < spin,
                "{case}: {energy} not below the long spin's {spin}"
            );
            if delta == 0.0 {
                exact = energy;
            } else {
                assert!(
                    (energy - exact).abs() < 100.0 * delta * exact,
                    "{case}: {energy} against {exact} at δ = 0"
                );
            }
            // It ends at R(1), and it is a free motion: RK4 from (R(0), ω(0)).
            let w0 = geodesic.angular_velocity();
            let shot = shoot_geodesic(&disc.inertia(), &so3::exp(&s0), &w0, 11, 4000);
            for (i, r) in shot.iter().enumerate() {
                let t = i as f64 / 10.0;
                let error = so3::angle_between(r, &geodesic.state(t).rotation);
                assert!(error < 1e-10, "{case}, t {t}: {error:e} rad from RK4");
            }
            let end = so3::angle_between(&geodesic.state(1.0).rotation, &so3::exp(&s1));
            assert!(end < 1e-12, "{case}: ends {end:e} rad from R(1)");
            // The constant ωᵀGω is the energy.
            assert!(
                (disc.density(&w0) - energy).abs() < 1e-12 * energy,
                "{case}"
            );
            // The short way is (about) the spin about e through κ.
            let short = closed_form(&disc, &s0, &s1, None);
            assert_eq!(short.branch(), Branch::Short);
            let spun = disc.a * kappa * kappa;
            assert!(
                (short.energy() - spun).abs() <= 1e-12 + 100.0 * delta * (1.0 + spun),
                "{case}: short {} against {spun}",
                short.energy()
            );
        }
    }
}

/// Oblate bodies whose ends differ by nearly a turn about the symmetry axis:
/// (body, log R0, log R1, δ), δ the turn's distance from one about e.
fn near_turn_cases() -> Vec<(Axisymmetric, Vector3<f64>, Vector3<f64>, f64)> {
    let mut rng = XorShift(0x0B1A_7E5E_ED00_2026);
    (0..24)
        .map(|case| {
            let body = Axisymmetric {
                axis: case % 3,
                a: 1.0 + rng.next(),
                b: 1.0,
            };
            let s0 = rng.unit() * (PI * rng.next());
            let kappa = PI * (2.0 * rng.next() - 1.0);
            let delta = 10f64.powf(-2.0 - rng.next());
            let s1 = so3::log(
                &(so3::exp(&s0) * so3::exp(&(body.e() * kappa)) * so3::exp(&(rng.unit() * delta))),
            );
            (body, s0, s1, delta)
        })
        .collect()
}

/// Near ends a turn about e apart, against the exhaustive search, both ways round.
#[test]
fn near_turns_about_the_axis_take_the_exact_minimizer_both_ways_round() {
    let (mut compared, mut worst) = (0, 0.0_f64);
    for (case, (body, s0, s1, delta)) in near_turn_cases().into_iter().enumerate() {
        let search = Search::new(body, so3::exp(&s0), so3::exp(&s1), 3.0);
        let geodesics = search.geodesics();
        for branch in [Branch::Short, Branch::Long] {
            let Some(best) = geodesics
                .iter()
                .find(|g| way_round(&body, &g.precession, &s0, &s1) == branch)
            else {
                continue;
            };
            let mut geodesic = closed_form(&body, &s0, &s1, Some(branch));
            let energy = geodesic.energy();
            assert!(
                (energy - best.energy).abs() <= 1e-10 * best.energy,
                "case {case} {branch:?} ({body:?}, δ {delta}): {energy} vs {}",
                best.energy
            );
            let error = closed_form_error(&mut geodesic, &body, &best.precession);
            worst = worst.max(error);
            // Measured 5.4e-14 rad (6.2e-8 before the polish widened its bracket).
            assert!(error < 1e-12, "case {case} {branch:?}: {error:e} rad");
            compared += 1;
        }
    }
    assert!(compared >= 24, "{compared}");
    eprintln!("near turns: worst {worst:e} rad over {compared}");
}

/// How far ω(0) → ω(1) is from a free motion of the body: Euler's equations
/// keep ω·e and turn the rest of ω about e at the rate −(1 − a/b) ω·e. The
/// angle is resolved to ε/|ω⊥|, so |ω⊥|/|ω| scales it. Returns (residual,
/// the angle turned, the rate).
fn euler_residual(body: &Axisymmetric, w0: &Vector3<f64>, w1: &Vector3<f64>) -> (f64, f64, f64) {
    let e = body.e();
    let (n0, n1) = (w0 - e * w0.dot(&e), w1 - e * w1.dot(&e));
    let turned = e.dot(&n0.cross(&n1)).atan2(n0.dot(&n1));
    let rate = -(1.0 - body.a / body.b) * w0.dot(&e);
    let miss = (turned - rate + PI).rem_euclid(TAU) - PI;
    (miss.abs() * n0.norm() / w0.norm().max(1.0), turned, rate)
}

/// Regression: near a turn about the axis the energy can be nearly flat along
/// the family, and the search's point then lay up to 3.5e-5 in k from the
/// geodesic, outside the polish's bracket; the closed form returned a curve
/// that reaches R1 but is not a free motion (6.2e-8 rad from the minimizer).
/// Checked here by Euler's equations alone: for moments a about e and b
/// normal to it, Gω̇ = Gω × ω makes ω·e constant and turns the rest of ω about
/// e at the rate −(1 − a/b) ω·e.
#[test]
fn regression_near_turn_flat_energy_is_polished_to_a_free_motion() {
    let mut worst = 0.0_f64;
    for (case, (body, s0, s1, _)) in near_turn_cases().into_iter().enumerate() {
        for branch in [None, Some(Branch::Short), Some(Branch::Long)] {
            let g = body.inertia();
            let crate_body = Body::from_inertia([g.x, g.y, g.z], 1.0).expect("a body");
            let bc = BoundaryConditions {
                start: Endpoint::at_rest(so3::exp(&s0), Vector3::zeros()),
                end: Endpoint::at_rest(so3::exp(&s1), Vector3::zeros()),
            };
            let Ok(mut geodesic) = AxisymmetricGeodesic::new(&crate_body, &bc, branch) else {
                continue;
            };
            let end = so3::angle_between(&geodesic.state(1.0).rotation, &so3::exp(&s1));
            assert!(end < 1e-13, "case {case} {branch:?}: misses R1 by {end:e}");
            let (w0, w1) = (
                geodesic.state(0.0).angular_velocity,
                geodesic.state(1.0).angular_velocity,
            );
            let (residual, turned, rate) = euler_residual(&body, &w0, &w1);
            worst = worst.max(residual);
            assert!(
                residual < 1e-12,
                "case {case} {branch:?}: ω turns by {turned}, Euler's equations {rate}"
            );
        }
    }
    eprintln!("near turns, Euler residual: worst {worst:e}");
}

/// Regression: a disc or square plate (moments in the ratio a/b = 2) whose ends
/// differ by a half-turn about its axis missed the end pose by up to 3e-4 rad
/// under `auto`. Its geodesic, the spin exp(tπê) = exp(2πtê)exp(−πtê), lies
/// where C exp(−kê) = ±I, and w was rebuilt there from two forms of C exp(−kê)
/// that differ relatively by ε/|v⃗|. And within 1e-8 rad of such a half-turn
/// (any ratio), where E is flat in k, the search's point was no root of the
/// consistency condition: a curve that reaches R1 but is no free motion (Euler
/// residual 7e-8). Checked: the end pose, Euler's equations, and, for an exact
/// half-turn about e, the pure spin's energy aπ², which no geodesic undercuts
/// (every other one about e turns π + 2πj, and the loops through
/// C exp(−kê) = ±I are consistent only at that spin).
#[test]
fn regression_half_turns_about_the_axis_reach_the_end_pose_as_free_motions() {
    let mut rng = XorShift(0xD15C_0A11_7E5E_2026);
    let (mut worst_end, mut worst_energy, mut worst_residual) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (axis, ratio) in [
        (2, 2.0),
        (0, 2.0),
        (1, 2.0),
        (2, 2.0 - 1e-6),
        (0, 1.5),
        (1, 0.5),
    ] {
        let body = Axisymmetric {
            axis,
            a: 3.0 * ratio,
            b: 3.0,
        };
        let e = body.e();
        let transverse = Vector3::ith((axis + 1) % 3, 1.0);
        for tilt in [0.0, 1e-14, 1e-12, 1e-8, 1e-4] {
            let turn = (e + transverse * tilt).normalize() * PI;
            for trial in 0..4 {
                let s0 = if trial == 0 {
                    Vector3::zeros()
                } else {
                    rng.unit() * (PI * rng.next())
                };
                let s1 = if trial == 0 {
                    turn
                } else {
                    so3::log(&(so3::exp(&s0) * so3::exp(&turn)))
                };
                for branch in [None, Some(Branch::Short), Some(Branch::Long)] {
                    let mut geodesic = closed_form(&body, &s0, &s1, branch);
                    let end = so3::angle_between(&geodesic.state(1.0).rotation, &so3::exp(&s1));
                    worst_end = worst_end.max(end);
                    // Measured 2.6e-15 (3e-4 before).
                    assert!(
                        end < 1e-13,
                        "{body:?} tilt {tilt} trial {trial} {branch:?}: misses R1 by {end:e}"
                    );
                    let (w0, w1) = (
                        geodesic.state(0.0).angular_velocity,
                        geodesic.state(1.0).angular_velocity,
                    );
                    let (residual, turned, rate) = euler_residual(&body, &w0, &w1);
                    worst_residual = worst_residual.max(residual);
                    assert!(
                        residual < 1e-12,
                        "{body:?} tilt {tilt} {branch:?}: ω turns by {turned}, Euler {rate}"
                    );
                    if tilt == 0.0 && ratio == 2.0 {
                        let spin = body.a * PI * PI;
                        let excess = (geodesic.energy() - spin).abs() / spin;
                        worst_energy = worst_energy.max(excess);
                        assert!(excess < 1e-12, "{body:?} {branch:?}: {}", geodesic.energy());
                    }
                }
            }
        }
    }
    // The user's path: `auto` on a thin square plate given as a box.
    let s0 = Vector3::new(
        0.2916803563558019,
        -0.03379043476737232,
        -0.44114520276218416,
    );
    let s1 = so3::log(&(so3::exp(&s0) * so3::exp(&Vector3::new(0.0, 0.0, PI))));
    let json = format!(
        r#"{{"kind": "geodesic", "body": {{"box": [1, 1, 1e-9], "mass": 1}},
            "start": {{"rotation": [{:?}, {:?}, {:?}], "position": [0, 0, 0]}},
            "end": {{"rotation": [{:?}, {:?}, {:?}], "position": [1, 2, 3]}}}}"#,
        s0.x, s0.y, s0.z, s1.x, s1.y, s1.z
    );
    let motion = solve(&Problem::from_json(&json).expect("a valid problem")).expect("a motion");
    let end = so3::angle_between(&rotation_at(&motion, motion.samples() - 1), &so3::exp(&s1));
    assert!(end < 1e-13, "auto, plate: misses R1 by {end:e}");
    eprintln!(
        "half-turns about the axis: end {worst_end:e} rad, Euler {worst_residual:e}, energy {worst_energy:e}"
    );
}
