//! The geodesic of an axisymmetric body, beyond the paper's closed form
//! (15)–(18), which needs G = αI: moments a about the symmetry axis e and b
//! about the two axes normal to it.
//!
//! Such a body's torque-free motions (12) are the regular precessions
//! R(t) = R(0) exp(tŵ) exp(tkê), ω(t) = exp(−tkê)w + ke, with k = β (w·e),
//! β = b/a − 1 (the spatial angular momentum b·R(0)w is then constant).
//! R(1) = R(0)C makes w a logarithm of C exp(−kê). For every k and every
//! logarithm the curve is feasible, of constant energy density
//! E(k) = a(w·e + k)² + b(|w|² − (w·e)²). The minimizer of (11) is a geodesic,
//! hence one of these curves, and no feasible curve costs less, so it is the
//! minimum of E over k and over the logarithms: a search in one variable.
//!
//! With c = (α, c⃗) the quaternion of C (α ≥ 0), γ = c⃗·e, ρ = |(α, γ)| and
//! φ₀ = atan2(γ, α), C exp(−kê) has the quaternion (ρ cos ψ, v⃗), ψ = k/2 − φ₀,
//! v⃗·e = −ρ sin ψ and |v⃗|² = 1 − ρ²cos²ψ. Its logarithms are
//! w = (θ + 2πm) v⃗/|v⃗|, θ = 2 atan2(|v⃗|, ρ cos ψ); with f = (θ + 2πm)/|v⃗|,
//! E(k) = a(f v⃗·e + k)² + b f²(1 − ρ²). Even m turn the short way round
//! (the quaternion lift ends at q(0)c), odd m the long way.
//!
//! Where C is near a turn about e (1 − ρ² small), the axis v⃗/|v⃗| sweeps round
//! near ψ = jπ within a change of k of about √(1 − ρ²), which a grid in k misses
//! and, below about 1e-8, a double of k does not resolve. An oblate body's
//! cheapest loops lie there (a full turn partly about a transverse axis), so
//! they are also found by their axis component n_e = v⃗·e/|v⃗| instead of by k.

use crate::body::Body;
use crate::boundary::BoundaryConditions;
use crate::error::{Error, Result};
use crate::golden_section::golden_section;
use crate::motion::{Branch, State, Trajectory};
use crate::so3;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{PI, TAU};

/// The geodesic R(t) = R(0) exp(tŵ) exp(tkê), d(t) linear, of an axisymmetric body.
#[derive(Debug, Clone)]
pub struct AxisymmetricGeodesic {
    start_rotation: Matrix3<f64>,
    start_position: Vector3<f64>,
    /// w: ω(0) − ke, in the body frame.
    precession: Vector3<f64>,
    /// k, the spin about the symmetry axis relative to the precession.
    spin: f64,
    axis: usize,
    displacement: Vector3<f64>,
    energy: f64,
    branch: Branch,
}

/// E(k) along the logarithms of C exp(−kê); see the module documentation.
struct Family {
    a: f64,
    b: f64,
    /// β = b/a − 1.
    beta: f64,
    /// (α, c⃗) and e.
    c: (f64, Vector3<f64>),
    e: Vector3<f64>,
    rho: f64,
    phi0: f64,
    /// 1 − ρ², |v⃗|² − (v⃗·e)², the part of v⃗ normal to e, squared.
    normal2: f64,
}

/// One point of the family: the logarithm w and the energy density of its curve.
struct Point {
    w: Vector3<f64>,
    energy: f64,
}

impl Family {
    /// (f, v⃗·e) at k on the logarithm m; `None` where |v⃗| = 0 (C exp(−kê) = ±I,
    /// no axis) unless m gives the identity itself. Out of line, as [`minimizer`]
    /// and [`golden_section`]: inlined at each use, they were 8 KB of the `.wasm`.
    #[inline(never)]
    fn factor(&self, m: i32, k: f64) -> Option<(f64, f64)> {
        let psi = 0.5 * k - self.phi0;
        let (sin, cos) = crate::trig::sin_cos(psi);
        let s = self.rho * cos;
        let v_e = -self.rho * sin;
        let norm = (self.normal2 + v_e * v_e).sqrt();
        // θ + 2πm, for m = −1 as −2 atan2(|v|, −s): no cancellation near θ = 2π.
        let theta = match m {
            -1 => -2.0 * norm.atan2(-s),
            _ => 2.0 * norm.atan2(s) + TAU * f64::from(m),
        };
        if norm > 0.0 {
            Some((theta / norm, v_e))
        } else if theta == 0.0 {
            Some((2.0 / s.abs(), v_e)) // the limit θ/|v| → 2/|s|
        } else {
            None
        }
    }

    #[inline(never)]
    fn energy(&self, m: i32, k: f64) -> f64 {
        match self.factor(m, k) {
            Some((f, v_e)) => {
                let p = f * v_e;
                self.a * (p + k) * (p + k) + self.b * f * f * self.normal2
            }
            None => f64::INFINITY,
        }
    }

    /// w at k on the logarithm m, and the energy density of its curve.
    ///
    /// w is taken from the quaternion (s, v⃗) = c ⊗ (cos(k/2), −sin(k/2)e) itself, as
    /// (θ + 2πm)v⃗/|v⃗| with θ = 2 atan2(|v⃗|, s), not as f·v⃗ with [`Family::factor`]'s
    /// f: near ψ = jπ, where |v⃗| is small, f's ρ sin ψ and this v⃗ differ relatively
    /// by ε/|v⃗|, which f·v⃗ turns into an error of |w| and so into a missed end
    /// pose (the geodesic of a ratio a/b = 2 lies there: a half-turn about e is
    /// the spin exp(2πê)exp(−πê)). This w reproduces the quaternion, so
    /// exp(ŵ)exp(kê) = C to rounding wherever k lies.
    fn point(&self, m: i32, k: f64) -> Option<Point> {
        let (sin, cos) = crate::trig::sin_cos(0.5 * k);
        let (alpha, cv) = self.c;
        let v = cv * cos - (self.e * alpha + cv.cross(&self.e)) * sin;
        let s = alpha * cos + cv.dot(&self.e) * sin;
        let norm = v.norm();
        // θ + 2πm, for m = −1 as −2 atan2(|v|, −s) (see `factor`).
        let theta = match m {
            -1 => -2.0 * norm.atan2(-s),
            _ => 2.0 * norm.atan2(s) + TAU * f64::from(m),
        };
        let w = if norm > 0.0 {
            v * (theta / norm)
        } else if theta == 0.0 {
            Vector3::zeros()
        } else {
            return None; // C exp(−kê) = −I or a winding of I: no axis
        };
        let along = w.dot(&self.e);
        let energy =
            self.a * (along + k) * (along + k) + self.b * (w.norm_squared() - along * along);
        Some(Point { w, energy })
    }

    /// Near k = 2(φ₀ + jπ), the point of logarithm m whose axis has the component
    /// n_e along e: |v⃗| = √(1 − ρ²)/√(1 − n_e²), then ψ = jπ + ε with
    /// sin ε = ∓v⃗·e/ρ. Returns (k, E, w, θ + 2πm).
    #[inline(never)]
    fn near_loop(&self, m: i32, j: f64, n_e: f64) -> (f64, f64, Vector3<f64>, f64) {
        let transverse = (1.0 - n_e * n_e).max(0.0).sqrt();
        let norm = self.normal2.sqrt() / transverse;
        let parity = if j == 0.0 { 1.0 } else { -1.0 };
        let sin = -parity * n_e * norm / self.rho;
        let epsilon = sin.atan2((1.0 - sin * sin).max(0.0).sqrt());
        let k = 2.0 * (self.phi0 + j * PI + epsilon);
        let s = parity * self.rho * (1.0 - sin * sin).max(0.0).sqrt();
        let theta = match m {
            -1 => -2.0 * norm.atan2(-s),
            _ => 2.0 * norm.atan2(s) + TAU * f64::from(m),
        };
        let energy =
            self.a * (theta * n_e + k).powi(2) + self.b * theta * theta * transverse * transverse;
        // The transverse direction of v⃗ at k: c⃗'s, turned about e by −k/2.
        let (sk, ck) = crate::trig::sin_cos(0.5 * k);
        let (_, cv) = self.c;
        let normal = (cv - self.e * cv.dot(&self.e)) * ck - cv.cross(&self.e) * sk;
        let direction = if normal.norm() > 0.0 {
            normal.normalize()
        } else {
            Vector3::ith((self.e.iamax() + 1) % 3, 1.0)
        };
        (
            k,
            energy,
            (self.e * n_e + direction * transverse) * theta,
            theta,
        )
    }

    /// Whether k on logarithm m is a root of [`Family::consistency`], to rounding.
    fn is_geodesic(&self, m: i32, k: f64) -> bool {
        self.consistency(m, k).abs() <= 1e-12 * (1.0 + k.abs())
    }

    /// β(w·e) − k: zero on the geodesics (the consistency of k with w).
    fn consistency(&self, m: i32, k: f64) -> f64 {
        match self.factor(m, k) {
            Some((f, v_e)) => self.beta * f * v_e - k,
            None => f64::NAN,
        }
    }
}

/// Grid step of the search in k, 2π/32: E(k) varies on the scale of ψ = k/2
/// except near ψ = jπ, where C exp(−kê) comes nearest to ±I; those are grid points.
const STEP: f64 = TAU / 32.0;

impl AxisymmetricGeodesic {
    /// The minimizing geodesic, or with `branch` the cheapest one that way round.
    ///
    /// Where the minimizer is not unique the one returned is the search's first:
    /// for an oblate body (moment about e the larger) whose ends differ by exactly
    /// a turn about e, the cheapest long loops form a circle (each one's
    /// conjugate by a turn about e is another).
    ///
    /// Errors: `Unsupported` (field `method`) unless exactly two principal
    /// moments are equal; `InvalidInput` for bad boundary data (field of the end),
    /// on field `branch` for the long way between coinciding end rotations
    /// (within 1e-6 rad: the cheapest full turns are many), and on field
    /// `end.rotation` when no geodesic is found (not expected; a bug report is
    /// welcome).
    pub fn new(body: &Body, boundary: &BoundaryConditions, branch: Option<Branch>) -> Result<Self> {
        boundary.validate(true)?;
        let Some(axis) = body.symmetry_axis() else {
            return Err(Error::unsupported(
                "method",
                "the axisymmetric closed form needs exactly two equal principal moments",
            ));
        };
        let g = body.inertia();
        let e = Vector3::ith(axis, 1.0);
        let (j, l) = ((axis + 1) % 3, (axis + 2) % 3);
        let (a, b) = (g[axis], 0.5 * (g[j] + g[l]));
        let relative = boundary.start.rotation.transpose() * boundary.end.rotation;
        if branch == Some(Branch::Long) && so3::log(&relative).norm() < super::COINCIDING_ENDS {
            return Err(super::coinciding_ends());
        }
        let q = so3::to_quaternion(&relative);
        let (alpha, cv) = (q[3], Vector3::new(q[0], q[1], q[2]));
        let gamma = cv[axis];
        // |α|, |γ| ≤ 1: no overflow, and no libm hypot in the .wasm.
        let rho = (alpha * alpha + gamma * gamma).sqrt().min(1.0);
        let family = Family {
            a,
            b,
            beta: b / a - 1.0,
            c: (alpha, cv),
            e,
            rho,
            phi0: gamma.atan2(alpha),
            normal2: (cv - e * gamma).norm_squared(),
        };
        let logarithms: &[i32] = match branch {
            None => &[-1, 0, -2, 1],
            Some(Branch::Short) => &[0, -2],
            Some(Branch::Long) => &[-1, 1],
        };
        let Some((m, k)) = minimizer(&family, logarithms) else {
            return Err(Error::invalid(
                "end.rotation",
                "no geodesic found by the axisymmetric closed form (please report this problem)",
            ));
        };
        let mut point = family.point(m, k).unwrap_or(Point {
            w: Vector3::zeros(),
            energy: f64::INFINITY,
        });
        let (mut m, mut k) = (m, k);
        if !family.is_geodesic(m, k) {
            // A spin about e, where E is flat in k: the same curve on every k of the
            // flat stretch, and (12) holds only where it splits as k = (1 − a/b)ω·e.
            let spin = point.w.dot(&e) + k;
            let split = (1.0 - a / b) * spin;
            for &winding in logarithms {
                let root = polish(&family, winding, split);
                if family.is_geodesic(winding, root) {
                    if let Some(p) = family.point(winding, root) {
                        if p.energy <= point.energy * (1.0 + 1e-12) {
                            (point, m, k) = (p, winding, root);
                            break;
                        }
                    }
                }
            }
        }
        if a > b && family.normal2 < 1e-2 {
            // C near a turn about e: an oblate body's loops, by their axis (module docs).
            for &winding in logarithms {
                for j in [-1.0, 0.0, 1.0] {
                    // The geodesic's n_e = k/(βθ), by fixed-point iteration (k and θ
                    // depend on n_e only through √(1 − ρ²)); |n_e| ≤ ρ keeps |v⃗| ≤ 1,
                    // ψ within jπ ± π/2.
                    let limit = family.rho;
                    let mut n_e = 0.0;
                    for _ in 0..8 {
                        let (spin, _, _, theta) = family.near_loop(winding, j, n_e);
                        n_e = (spin / (family.beta * theta)).clamp(-limit, limit);
                    }
                    let (spin, energy, w, theta) = family.near_loop(winding, j, n_e);
                    // Only a geodesic (where the iteration converged) is taken; within
                    // rounding of the search's point it is the same one, which the
                    // search resolves only to ε/√(1 − ρ²) in its axis.
                    let geodesic =
                        (spin - family.beta * theta * n_e).abs() <= 1e-12 * (1.0 + spin.abs());
                    if geodesic && energy <= point.energy * (1.0 + 1e-12) {
                        point = Point { w, energy };
                        (m, k) = (winding, spin);
                    }
                }
            }
        }
        let displacement = boundary.end.position - boundary.start.position;
        Ok(AxisymmetricGeodesic {
            start_rotation: boundary.start.rotation,
            start_position: boundary.start.position,
            precession: point.w,
            spin: k,
            axis,
            displacement,
            energy: point.energy + body.mass() * displacement.norm_squared(),
            branch: if m % 2 == 0 {
                Branch::Short
            } else {
                Branch::Long
            },
        })
    }

    /// E, eq. (11): the constant ωᵀGω plus m‖d(1) − d(0)‖².
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The way round the motion turns.
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// ω(0) in the body frame.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        self.precession + Vector3::ith(self.axis, self.spin)
    }

    /// exp(τê) for the symmetry axis, and the rotation of ω's precession part.
    fn about_axis(&self, angle: f64) -> (Matrix3<f64>, f64, f64) {
        let (s, c) = crate::trig::sin_cos(angle);
        let (j, l) = ((self.axis + 1) % 3, (self.axis + 2) % 3);
        let mut r = Matrix3::identity();
        r[(j, j)] = c;
        r[(l, l)] = c;
        r[(l, j)] = s;
        r[(j, l)] = -s;
        (r, s, c)
    }
}

impl Trajectory for AxisymmetricGeodesic {
    fn state(&mut self, t: f64) -> State {
        let (spin, s, c) = self.about_axis(t * self.spin);
        let rotation = self.start_rotation * so3::exp(&(self.precession * t)) * spin;
        // ω(t) = exp(−tkê)w + ke.
        let (j, l) = ((self.axis + 1) % 3, (self.axis + 2) % 3);
        let w = self.precession;
        let mut omega = w;
        omega[j] = c * w[j] + s * w[l];
        omega[l] = -s * w[j] + c * w[l];
        omega[self.axis] += self.spin;
        State {
            rotation,
            angular_velocity: omega,
            position: self.start_position + self.displacement * t,
            velocity: self.displacement,
        }
    }
}

/// The (m, k) of least E: a grid in k outwards from 2φ₀ on each logarithm,
/// until E's lower bound a(|k| − P)² + bψ² (P ≥ |w·e|, ψ the angle that e
/// turns through, which |w|² − (w·e)² ≥ ψ² bounds) passes the least E found;
/// then at each local minimum of the grid the root of the consistency condition
/// between its neighbours ([`seed_root`]), or where they bracket none a
/// golden-section search and the root near its point ([`polish`]).
#[inline(never)]
fn minimizer(family: &Family, logarithms: &[i32]) -> Option<(i32, f64)> {
    let turn = 2.0 * family.normal2.sqrt().atan2(family.rho);
    // Grid points only bound the search (`least`); the answer is a refined point,
    // where rounding cannot leave a neighbour of the geodesic the cheaper.
    let mut best = (0, 0.0, f64::INFINITY);
    let mut least = f64::INFINITY;
    let probe = |m: i32, k: f64, least: &mut f64| {
        let energy = family.energy(m, k);
        *least = least.min(energy);
        energy
    };
    for &m in logarithms {
        // |w|² − (w·e)² = f²(1 − ρ²) ≥ (θ + 2πm)²(1 − ρ²): windings cost b(2π)²(1 − ρ²) at least.
        let least_turn = TAU * f64::from(m.abs().min((m + 1).abs()));
        let floor = family.b * (turn * turn).max(least_turn * least_turn * family.normal2);
        if floor > least {
            continue;
        }
        let reach = TAU * f64::from(m.abs().max((m + 1).abs()));
        // Both ways from k = 2φ₀, where C exp(−kê) turns e to Ce about e × Ce
        // (w·e = 0, E ≤ a(2φ₀)² + bψ²): the grid meets every ψ = jπ, where C exp(−kê)
        // comes nearest to ±I and E can have a narrow minimum.
        let mut seeds = Vec::new();
        for direction in [-1.0, 1.0] {
            let (mut previous, mut before) = (f64::INFINITY, f64::INFINITY);
            for i in 0..1 << 20 {
                let k = 2.0 * family.phi0 + direction * STEP * f64::from(i);
                let excess = (k.abs() - reach).max(0.0);
                if i > 4 && family.a * excess * excess + floor > least * (1.0 + 1e-9) {
                    break;
                }
                let energy = probe(m, k, &mut least);
                if previous <= before && previous <= energy {
                    seeds.push(k - direction * STEP);
                }
                (before, previous) = (previous, energy);
            }
        }
        for seed in seeds {
            let k = seed_root(family, m, seed).unwrap_or_else(|| {
                let k = golden_section(&|k| family.energy(m, k), seed - STEP, seed + STEP, 1e-9);
                polish(family, m, k)
            });
            let energy = probe(m, k, &mut least);
            if energy < best.2 {
                best = (m, k, energy);
            }
        }
    }
    best.2.is_finite().then_some((best.0, best.1))
}

/// The geodesic at a local minimum of the grid straight away: the root of the
/// consistency condition between the seed's neighbours, when they bracket one
/// no dearer than the seed (E′ and the condition change sign together where E
/// is smooth). `None` sends the seed to the golden-section search instead.
#[inline(never)]
fn seed_root(family: &Family, m: i32, seed: f64) -> Option<f64> {
    consistency_root(family, m, seed - STEP, seed + STEP)
        .filter(|&root| family.energy(m, root) <= family.energy(m, seed))
}

/// The minimum of E is found only to about √ε, and where E is nearly flat along
/// the family (near a turn about e) much less finely; the geodesic there is the
/// root of the consistency condition, to full precision. Brackets of growing
/// width around the search's point, each solved where it brackets a root that
/// is no dearer than that point (it is then the same geodesic, or one as cheap;
/// a wider bracket than a narrow feature's may hold a root elsewhere, or a pole).
#[inline(never)]
fn polish(family: &Family, m: i32, k: f64) -> f64 {
    let limit = family.energy(m, k) * (1.0 + 1e-9);
    [1e-6, 1e-5, 1e-4, 1e-3]
        .into_iter()
        .find_map(|width| {
            let delta = width * (1.0 + k.abs());
            consistency_root(family, m, k - delta, k + delta)
                .filter(|&root| family.energy(m, root) <= limit)
        })
        .unwrap_or(k)
}

/// The root of the consistency condition on logarithm m in [lo, hi], if its
/// values there have opposite signs ([`bracketed_root`]).
fn consistency_root(family: &Family, m: i32, lo: f64, hi: f64) -> Option<f64> {
    let (g_lo, g_hi) = (family.consistency(m, lo), family.consistency(m, hi));
    let product = g_lo * g_hi;
    if product.is_nan() || product >= 0.0 {
        return None;
    }
    Some(bracketed_root(
        &|k| family.consistency(m, k),
        (lo, g_lo),
        (hi, g_hi),
    ))
}

/// The root of g in a bracket (lo, g(lo)), (hi, g(hi)) of opposite signs, to
/// rounding: false position with the Illinois modification (superlinear, about
/// ten evaluations where bisection takes fifty), which keeps the bracket, and
/// bisects where the interpolated point falls outside it. A pole in the
/// bracket is converged on too; the caller tells it by its energy.
#[inline(never)]
fn bracketed_root(g: &dyn Fn(f64) -> f64, lo: (f64, f64), hi: (f64, f64)) -> f64 {
    let ((mut a, mut g_a), (mut b, mut g_b)) = (lo, hi);
    // The values at a and b; g_a and g_b are the Illinois-scaled ones.
    let (mut at_a, mut at_b) = (g_a, g_b);
    let mut kept = 0; // which end stayed put last: −1 a, 1 b
    for _ in 0..200 {
        let mut x = (a * g_b - b * g_a) / (g_b - g_a);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
            if !(x > a && x < b) {
                break; // a and b are neighbouring doubles
            }
        }
        let g_x = g(x);
        if g_x == 0.0 {
            return x;
        }
        if g_x.is_nan() {
            break;
        }
        if (g_x < 0.0) == (g_a < 0.0) {
            (a, g_a, at_a) = (x, g_x, g_x);
            if kept == 1 {
                g_b *= 0.5; // b stayed twice: pull the next point towards it
            }
            kept = 1;
        } else {
            (b, g_b, at_b) = (x, g_x, g_x);
            if kept == -1 {
                g_a *= 0.5;
            }
            kept = -1;
        }
    }
    // The end of the final bracket nearer the root (at a pole, both are at the pole).
    if at_a.abs() <= at_b.abs() {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::bracketed_root;

    /// Evaluations of `g` that `bracketed_root` makes, and its root.
    fn root_of(g: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, usize) {
        let calls = std::cell::Cell::new(0);
        let counted = |x: f64| {
            calls.set(calls.get() + 1);
            g(x)
        };
        let root = bracketed_root(&counted, (lo, g(lo)), (hi, g(hi)));
        (root, calls.get())
    }

    #[test]
    fn bracketed_root_converges_to_rounding_in_few_evaluations() {
        // cos x = x at 0.739085133215160641655312087673873404...
        let (x, calls) = root_of(|x| x.cos() - x, 0.0, 1.0);
        assert!((x - 0.739_085_133_215_160_6).abs() <= 2e-16, "{x}");
        assert!(calls <= 12, "{calls} evaluations");
        // A root near one end, where plain false position would creep.
        let (x, calls) = root_of(|x| x.powi(9) - 1e-9, 0.0, 1.0);
        assert!((x - 0.1).abs() <= 1e-16, "{x}");
        assert!(calls <= 80, "{calls} evaluations");
        // A sign change at a pole is converged on as well (the caller rejects it by its energy).
        let (x, _) = root_of(|x| 1.0 / (x - 0.3), 0.0, 1.0);
        assert!((x - 0.3).abs() <= 1e-15, "{x}");
        // Decreasing functions and exact zeros.
        let (x, _) = root_of(|x| 2.0 - x * x, 1.0, 2.0);
        assert!((x - std::f64::consts::SQRT_2).abs() <= 3e-16, "{x}");
        let (x, calls) = root_of(|x| 0.5 - x, 0.0, 1.0);
        assert_eq!((x, calls), (0.5, 1));
    }
}
