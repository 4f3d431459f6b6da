//! The forward and the backward sweep of the projection's sampling advanced
//! together, one pose each, in the two lanes of [`super::lanes`].
//!
//! The common case of `newton_polar` (a predicted rotation and one Newton
//! step, applied to first order or corrected to second order), ω and the
//! margin bound, done on both poses at once, with the sweeps' last poses kept
//! in lanes between steps. Whenever either lane would leave that path (a
//! large step, an indefinite Hessian) nothing is changed: the poses go back
//! to the chains and both are evaluated by the scalar code, which converges
//! to the same maximizer.

use super::lanes::{SpdInverse2, Sym3, M3, V3, X2};
use super::polar::{CUBIC_STEP_TOLERANCE, DEFINITENESS_TOLERANCE, NEWTON_STEP_TOLERANCE};
use super::warm_start::REORTHONORMALIZE_EVERY;
use super::{Chain, Curve, Exactness, Sink};
use crate::motion::State;

/// The rotation matrix of the quaternion (x, y, z, w) scaled by s = 2/|q|².
#[inline(always)]
fn quaternion_matrix(x: X2, y: X2, z: X2, w: X2, s: X2) -> M3 {
    let one = X2::splat(1.0);
    // Columns of the row-major form used by the scalar code.
    M3 {
        c: [
            [
                one - s * (y * y + z * z),
                s * (x * y + z * w),
                s * (x * z - y * w),
            ],
            [
                s * (x * y - z * w),
                one - s * (x * x + z * z),
                s * (y * z + x * w),
            ],
            [
                s * (x * z + y * w),
                s * (y * z - x * w),
                one - s * (x * x + y * y),
            ],
        ],
    }
}

/// exp(φ̂) for ‖φ‖² < 0.16 in both lanes, by the series of `super::rotation_of`.
#[inline(always)]
fn rotation_of(phi: &V3) -> M3 {
    let x2 = phi.norm_squared() * 0.25;
    let one = X2::splat(1.0);
    let c = one
        - x2 * (1.0 / 2.0)
            * (one - x2 * (1.0 / 12.0) * (one - x2 * (1.0 / 30.0) * (one - x2 * (1.0 / 56.0))));
    let sx = one
        - x2 * (1.0 / 6.0)
            * (one - x2 * (1.0 / 20.0) * (one - x2 * (1.0 / 42.0) * (one - x2 * (1.0 / 72.0))));
    let k = sx * 0.5;
    let [x, y, z] = phi.scale(k).0;
    let n = x * x + y * y + z * z + c * c;
    let s = (X2::splat(2.0) - n) * 2.0;
    quaternion_matrix(x, y, z, c, s)
}

/// The rotation of the quaternion (φ/2, 1), as `super::cayley`.
#[inline(always)]
fn cayley(phi: &V3) -> M3 {
    let [x, y, z] = phi.scale(X2::splat(0.5)).0;
    let s = (X2::splat(1.0) + x * x + y * y + z * z).recip() * 2.0;
    quaternion_matrix(x, y, z, X2::splat(1.0), s)
}

/// sym((I − φ̂)S), as `super::symmetric_part_after_step`.
#[inline(always)]
fn symmetric_part_after_step(s: &M3, phi: &V3) -> Sym3 {
    let [x, y, z] = phi.0;
    let m = |i: usize, j: usize| -> X2 {
        match i {
            0 => -z * s.at(1, j) + y * s.at(2, j),
            1 => z * s.at(0, j) - x * s.at(2, j),
            _ => -y * s.at(0, j) + x * s.at(1, j),
        }
    };
    let sym = |i: usize, j: usize| ((s.at(i, j) + s.at(j, i)) - (m(i, j) + m(j, i))) * 0.5;
    Sym3([
        sym(0, 0),
        sym(1, 1),
        sym(2, 2),
        sym(0, 1),
        sym(0, 2),
        sym(1, 2),
    ])
}

/// vee(RᵀM − MᵀR), as `super::skew_of_tr_mul`.
#[inline(always)]
fn skew_of_tr_mul(r: &M3, m: &M3) -> V3 {
    let col = |a: &M3, j: usize| V3(a.c[j]);
    let (r0, r1, r2) = (col(r, 0), col(r, 1), col(r, 2));
    let (m0, m1, m2) = (col(m, 0), col(m, 1), col(m, 2));
    V3([
        r2.dot(&m1) - r1.dot(&m2),
        r0.dot(&m2) - r2.dot(&m0),
        r1.dot(&m0) - r0.dot(&m1),
    ])
}

/// H = tr(P)I − P at the poses of paired steps that were not proven above their
/// sweep's running minimum of the margin λ_min(H) (per lane), both lanes together: the paired form
/// of [`Chain::deferring`], resolved two at a time.
#[derive(Debug, Default)]
pub(super) struct PairCandidates(Vec<(Sym3, [bool; 2])>);

impl PairCandidates {
    pub fn with_capacity(capacity: usize) -> Self {
        PairCandidates(Vec::with_capacity(capacity))
    }

    /// Lowers each chain's running minimum to its candidates' margins, latest
    /// first (see [`Chain::deferring`]): each is proven above the minimum by
    /// Sylvester's criterion in both lanes at once, or computed.
    #[inline(never)]
    pub fn resolve(self, forward: &mut Chain, backward: &mut Chain) {
        for (h, unproven) in self.0.iter().rev() {
            let floor = X2::new(forward.min_margin, backward.min_margin);
            let proved = h.above(floor);
            if unproven[0] && !proved[0] {
                forward.account_unproven_now(&h.lane(0));
            }
            if unproven[1] && !proved[1] {
                backward.account_unproven_now(&h.lane(1));
            }
        }
    }
}

/// One paired step's results, handed to the chains and the visitor.
struct Step {
    r: M3,
    w: V3,
    position: V3,
    velocity: V3,
    /// H = tr(P)I − P, where `bound` is false.
    h: Sym3,
    /// Whether H − mI ≻ 0 was proven, per lane.
    bound: [bool; 2],
}

impl Step {
    /// Lane by lane with constant indices, so that each extraction is one
    /// instruction, and out of line: inlined into the step, it made the
    /// compiler spill the step's registers (200 instructions a pair more).
    #[inline(never)]
    fn deliver(
        &self,
        pairs: &mut PairCandidates,
        (i, ti): (usize, f64),
        (j, tj): (usize, f64),
        sink: &mut Sink<'_, '_>,
    ) {
        if self.bound != [true, true] {
            pairs.0.push((self.h, self.bound.map(|b| !b)));
        }
        match sink {
            Sink::States(visit) => {
                let state = |lane: usize| State {
                    rotation: self.r.lane(lane),
                    angular_velocity: self.w.lane(lane),
                    position: self.position.lane(lane),
                    velocity: self.velocity.lane(lane),
                };
                visit(i, ti, &state(0));
                visit(j, tj, &state(1));
            }
            Sink::Poses(writer) => {
                writer.write(i, ti, &self.pose(0));
                writer.write(j, tj, &self.pose(1));
            }
        }
    }

    /// The pose [R d; 0 1] of a lane, column-major.
    #[inline(always)]
    fn pose(&self, lane: usize) -> [f64; 16] {
        let (c, d) = (&self.r.c, &self.position.0);
        let x = |v: X2| v.0[lane];
        [
            x(c[0][0]),
            x(c[0][1]),
            x(c[0][2]),
            0.0, //
            x(c[1][0]),
            x(c[1][1]),
            x(c[1][2]),
            0.0, //
            x(c[2][0]),
            x(c[2][1]),
            x(c[2][2]),
            0.0, //
            x(d[0]),
            x(d[1]),
            x(d[2]),
            1.0,
        ]
    }
}

/// The two sweeps' last poses, held in lanes between steps: lane 0 is the
/// forward sweep, lane 1 the backward one.
#[derive(Debug, Clone, Copy)]
pub(super) struct PairedSweep {
    t: X2,
    r: M3,
    w: V3,
    /// t and ω one and two poses back.
    t1: X2,
    w1: V3,
    t2: X2,
    w2: V3,
    since_reorthonormalized: u32,
}

/// Steps of one sweep must agree to this (relative) for the uniform-step
/// predictor; t_k = k/(samples − 1) differ by rounding only.
const UNIFORM_STEPS: f64 = 1e-9;

fn uniform(t: f64, t1: f64, t2: f64) -> bool {
    let (h1, h2) = (t - t1, t1 - t2);
    h1 * h2 > 0.0 && (h1 - h2).abs() <= UNIFORM_STEPS * h1.abs()
}

impl PairedSweep {
    /// Both chains' last three poses, if both have them, uniformly spaced.
    pub fn from_chains(forward: &Chain, backward: &Chain) -> Option<Self> {
        let (wf, wb) = (&forward.warm, &backward.warm);
        let (tf, rf, omega_f) = wf.previous?;
        let (tb, rb, omega_b) = wb.previous?;
        let ((tf1, wf1), (tf2, wf2)) = (wf.history[0]?, wf.history[1]?);
        let ((tb1, wb1), (tb2, wb2)) = (wb.history[0]?, wb.history[1]?);
        if !(uniform(tf, tf1, tf2) && uniform(tb, tb1, tb2)) {
            return None;
        }
        Some(PairedSweep {
            t: X2::new(tf, tb),
            r: M3::from_lanes(&rf, &rb),
            w: V3::from_lanes(&omega_f, &omega_b),
            t1: X2::new(tf1, tb1),
            w1: V3::from_lanes(&wf1, &wb1),
            t2: X2::new(tf2, tb2),
            w2: V3::from_lanes(&wf2, &wb2),
            since_reorthonormalized: wf.since_reorthonormalized.max(wb.since_reorthonormalized),
        })
    }

    /// Hands the last poses back to the chains, for their scalar steps.
    pub fn write_back(&self, forward: &mut Chain, backward: &mut Chain) {
        for (lane, chain) in [(0, forward), (1, backward)] {
            let warm = &mut chain.warm;
            warm.previous = Some((self.t.0[lane], self.r.lane(lane), self.w.lane(lane)));
            warm.history = [
                Some((self.t1.0[lane], self.w1.lane(lane))),
                Some((self.t2.0[lane], self.w2.lane(lane))),
                None,
            ];
            warm.since_reorthonormalized = self.since_reorthonormalized;
        }
    }

    /// Visits the states of samples `i` at `ti` (forward) and `j` at `tj`
    /// (backward), one uniform step on; or returns `None` with nothing changed
    /// and nothing visited when either needs the scalar path.
    // The states are visited from here, by reference: returning them by value
    // cost a memcpy call per pose (15% of the sweep).
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    pub fn advance(
        &mut self,
        forward: &mut Chain,
        backward: &mut Chain,
        curve: &Curve,
        (i, ti): (usize, f64),
        (j, tj): (usize, f64),
        exactness: Exactness,
        pairs: &mut PairCandidates,
        sink: &mut Sink<'_, '_>,
    ) -> Option<()> {
        let t = X2::new(ti, tj);
        let h = t - self.t;
        // Uniform steps: R(t + h) ≈ R(t) exp(Ω̂) with, from the Magnus expansion
        // of `WarmStart::predicted_step` and ω̇, ω̈ by backward differences,
        // Ω = h(23ω − 16ω₁ + 5ω₂)/12 + (h²/24) ω × (ω₂ − 4ω₁): third order.
        let step = self
            .w
            .scale(X2::splat(23.0 / 12.0))
            .add(&self.w1.scale(X2::splat(-4.0 / 3.0)))
            .add(&self.w2.scale(X2::splat(5.0 / 12.0)))
            .scale(h)
            .add(
                &self
                    .w
                    .cross(&self.w2.sub(&self.w1.scale(X2::splat(4.0))))
                    .scale(h * h * (1.0 / 24.0)),
            );
        if !step.norm_squared().all_lt(X2::splat(0.16)) {
            return None;
        }
        let mut r_prev = self.r;
        let mut since = self.since_reorthonormalized + 1;
        if since >= REORTHONORMALIZE_EVERY {
            // R ← R(3I − RᵀR)/2: one Newton–Schulz step back onto O(3).
            let rtr = r_prev.tr_mul(&r_prev);
            let mut c = rtr.c;
            for (j, column) in c.iter_mut().enumerate() {
                for (i, x) in column.iter_mut().enumerate() {
                    *x = *x * -0.5 + if i == j { 1.5 } else { 0.0 };
                }
            }
            r_prev = r_prev.mul(&M3 { c });
            since = 0;
        }

        // One Newton step for max tr(RᵀA), as `newton_polar`.
        // Fixed-length coefficient arrays, so that each Horner loop unrolls.
        let ([a0, a1, ..], [d0, d1, ..]) = (curve.a, curve.d);
        let (a, a_dot, position) = if curve.cubic {
            (
                M3::polynomial(&curve.a, t),
                M3::polynomial(&curve.a_dot, t),
                V3::polynomial(&curve.d, t),
            )
        } else {
            (
                M3::polynomial(&[a0, a1], t),
                M3::polynomial(&[a1], t),
                V3::polynomial(&[d0, d1], t),
            )
        };
        let mut r = r_prev.mul(&rotation_of(&step));
        let s = r.tr_mul(&a);
        let s_sym = s.symmetric_part();
        let h_inv = SpdInverse2::new(&s_sym.hessian(), DEFINITENESS_TOLERANCE)?;
        let k = s.vee();
        let phi1 = h_inv.solve(&k.scale(X2::splat(2.0)));
        let step2 = phi1.norm_squared();
        let floor = X2::new(forward.min_margin, backward.min_margin);
        let (bound, hessian, h_inv) =
            if step2.all_le(X2::splat(NEWTON_STEP_TOLERANCE * NEWTON_STEP_TOLERANCE)) {
                r = r.add(&r.skew_product(&phi1));
                let hessian = symmetric_part_after_step(&s, &phi1).hessian();
                match exactness {
                    Exactness::Full => {
                        let h_inv = SpdInverse2::new(&hessian, DEFINITENESS_TOLERANCE)?;
                        (hessian.above(floor), hessian, h_inv)
                    }
                    Exactness::Rotation => (hessian.above(floor), hessian, h_inv),
                }
            } else if step2.all_le(X2::splat(CUBIC_STEP_TOLERANCE * CUBIC_STEP_TOLERANCE)) {
                let quadratic = phi1
                    .cross(&k)
                    .scale(X2::splat(-1.0))
                    .add(&s_sym.mul_vec(&phi1).cross(&phi1).scale(X2::splat(0.5)));
                let phi = h_inv.solve(&k.scale(X2::splat(2.0)).add(&quadratic));
                r = r.mul(&cayley(&phi));
                let hessian = r.tr_mul(&a).symmetric_part().hessian();
                let h_inv = SpdInverse2::new(&hessian, DEFINITENESS_TOLERANCE)?;
                (hessian.above(floor), hessian, h_inv)
            } else {
                return None;
            };
        let w = h_inv.solve(&skew_of_tr_mul(&r, &a_dot));

        // Nothing fails from here on: commit both lanes.
        // Field by field: a whole-struct assignment compiles to a memcpy call.
        self.t2 = self.t1;
        self.w2 = self.w1;
        self.t1 = self.t;
        self.w1 = self.w;
        self.t = t;
        self.w = w;
        self.r = r;
        self.since_reorthonormalized = since;
        let velocity = match exactness {
            Exactness::Full if curve.cubic => V3::polynomial(&curve.d_dot, t),
            Exactness::Full => V3::polynomial(&[d1], t),
            Exactness::Rotation => V3::default(), // unused (sample_poses_uniform)
        };
        let step = Step {
            r,
            w,
            position,
            velocity,
            h: hessian,
            bound,
        };
        step.deliver(pairs, (i, ti), (j, tj), sink);
        Some(())
    }
}
