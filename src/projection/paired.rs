//! The forward and the backward sweep of the projection's sampling advanced
//! together, one pose each, in the two lanes of [`super::lanes`].
//!
//! This is the scalar fast path of `Chain::fast_pose` (predictor, one Newton
//! step applied to first order or corrected to second order, ω, the σ_min
//! bound) done on both poses at once. Whenever either lane would leave that
//! path (short history, a large step, an indefinite Hessian, the periodic
//! re-orthonormalization) nothing is changed and the caller evaluates both
//! poses by the scalar code, so the two paths give the same poses to rounding.

use super::lanes::{SpdInverse2, Sym3, M3, V3, X2};
use super::{
    Chain, Curve, Exactness, CUBIC_STEP_TOLERANCE, DEFINITENESS_TOLERANCE, NEWTON_STEP_TOLERANCE,
    REORTHONORMALIZE_EVERY,
};
use crate::motion::State;

/// Whether the last three times allow the full third-order predictor, as in
/// `WarmStart::predicted_step`.
#[inline(always)]
fn full_history(t_prev: f64, t1: f64, t2: f64, dt: f64) -> bool {
    let h1 = t_prev - t1;
    h1 * dt > 0.0
        && dt.abs() <= 4.0 * h1.abs()
        && (t1 - t2) * h1 > 0.0
        && (t_prev - t2).abs() <= 3.0 * h1.abs()
}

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

/// The states at `ti` (forward sweep) and `tj` (backward sweep), or `None`
/// with both chains untouched when either pose needs the scalar path.
#[inline]
pub(super) fn paired_states(
    forward: &mut Chain,
    backward: &mut Chain,
    curve: &Curve,
    ti: f64,
    tj: f64,
    exactness: Exactness,
) -> Option<(State, State)> {
    let (wf, wb) = (&forward.warm, &backward.warm);
    if wf.since_reorthonormalized + 1 >= REORTHONORMALIZE_EVERY
        || wb.since_reorthonormalized + 1 >= REORTHONORMALIZE_EVERY
    {
        return None;
    }
    let (tf, rf, omega_f) = wf.previous?;
    let (tb, rb, omega_b) = wb.previous?;
    let ((tf1, wf1), (tf2, wf2)) = (wf.history[0]?, wf.history[1]?);
    let ((tb1, wb1), (tb2, wb2)) = (wb.history[0]?, wb.history[1]?);
    if !(full_history(tf, tf1, tf2, ti - tf) && full_history(tb, tb1, tb2, tj - tb)) {
        return None;
    }

    // The predictor (Magnus, third order), as `WarmStart::predicted_step`.
    let t = X2::new(ti, tj);
    let t_prev = X2::new(tf, tb);
    let t1 = X2::new(tf1, tb1);
    let t2 = X2::new(tf2, tb2);
    let dt = t - t_prev;
    let h1 = t_prev - t1;
    let w_prev = V3::from_lanes(&omega_f, &omega_b);
    let w1 = V3::from_lanes(&wf1, &wb1);
    let w2 = V3::from_lanes(&wf2, &wb2);
    let d01 = w_prev.sub(&w1).scale(h1.recip());
    let d12 = w1.sub(&w2).scale((t1 - t2).recip());
    let d012 = d01.sub(&d12).scale((t_prev - t2).recip());
    let w_dot = d01.add(&d012.scale(h1));
    let w_ddot = d012.scale(X2::splat(2.0));
    let dt2 = dt * dt;
    let third = w_ddot
        .scale(X2::splat(1.0 / 6.0))
        .add(&w_prev.cross(&w_dot).scale(X2::splat(1.0 / 12.0)));
    let step = w_prev
        .scale(dt)
        .add(&w_dot.scale(dt2 * 0.5))
        .add(&third.scale(dt2 * dt));
    if !step.norm_squared().all_lt(X2::splat(0.16)) {
        return None;
    }

    // One Newton step for max tr(RᵀA), as `Chain::fast_pose`.
    let degree = if curve.cubic { 4 } else { 2 };
    let a = M3::polynomial(&curve.a[..degree], t);
    let a_dot = if curve.cubic {
        M3::polynomial(&curve.a_dot, t)
    } else {
        M3::splat(&curve.a[1])
    };
    let mut r = M3::from_lanes(&rf, &rb).mul(&rotation_of(&step));
    let s = r.tr_mul(&a);
    let s_sym = s.symmetric_part();
    let h = SpdInverse2::new(&s_sym.hessian(), DEFINITENESS_TOLERANCE)?;
    let k = s.vee();
    let phi1 = h.solve(&k.scale(X2::splat(2.0)));
    let step2 = phi1.norm_squared();
    let (p, h) = if step2.all_le(X2::splat(NEWTON_STEP_TOLERANCE * NEWTON_STEP_TOLERANCE)) {
        r = r.add(&r.skew_product(&phi1));
        let p = symmetric_part_after_step(&s, &phi1);
        match exactness {
            Exactness::Full => (p, SpdInverse2::new(&p.hessian(), DEFINITENESS_TOLERANCE)?),
            Exactness::Rotation => (p, h),
        }
    } else if step2.all_le(X2::splat(CUBIC_STEP_TOLERANCE * CUBIC_STEP_TOLERANCE)) {
        let quadratic = phi1
            .cross(&k)
            .scale(X2::splat(-1.0))
            .add(&s_sym.mul_vec(&phi1).cross(&phi1).scale(X2::splat(0.5)));
        let phi = h.solve(&k.scale(X2::splat(2.0)).add(&quadratic));
        r = r.mul(&cayley(&phi));
        let p = r.tr_mul(&a).symmetric_part();
        (p, SpdInverse2::new(&p.hessian(), DEFINITENESS_TOLERANCE)?)
    } else {
        return None;
    };
    let w = h.solve(&skew_of_tr_mul(&r, &a_dot));
    let bound = p.above(X2::new(
        forward.min_singular_value,
        backward.min_singular_value,
    ));

    // Nothing fails from here on: commit both lanes.
    let commit = |chain: &mut Chain, lane: usize, time: f64| -> State {
        let rotation = r.lane(lane);
        let angular_velocity = w.lane(lane);
        if !bound[lane] {
            chain.account(&p.lane(lane), true);
        }
        chain.warm.remember(time, rotation, angular_velocity, true);
        chain.warm.since_reorthonormalized += 1;
        State {
            rotation,
            angular_velocity,
            position: curve.d(time),
            velocity: curve.d_dot(time),
        }
    };
    let first = commit(forward, 0, ti);
    let second = commit(backward, 1, tj);
    Some((first, second))
}
