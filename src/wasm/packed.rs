//! The result of `solveTape` / `solveIntoTape`, for the npm entry points: one
//! small `Float64Array` view of wasm memory (the header) instead of a JS
//! object built by about thirty wasm→JS calls.
//!
//! The header holds the scalar fields and the byte offsets of the motion's
//! seven arrays, which stay alive in wasm memory until the next call. npm/api.js
//! reads the header at once, copies each array out (the `Float64Array` copy
//! constructor: every field is an independent array with its own buffer, never
//! a view of wasm memory), and builds the object itself. For a 101-sample
//! motion in Node 20 this takes the result from about 11 µs (one JS call per
//! property and per array, from Rust) to about 6 µs, nearly all of it the
//! allocation of the seven buffers; one buffer shared by seven subarrays was
//! no faster in place (it must be zero-filled before the copies).
//!
//! The view is valid until wasm memory grows, i.e. until the next call into the
//! module; api.js uses it before returning. Field indices are the `H_*`
//! constants, mirrored in npm/api.js.

use crate::motion::{Branch, Kind, Method, Motion, MotionSummary};
use js_sys::Float64Array;
use std::cell::RefCell;

/// Header fields (indices into the `Float64Array`), as npm/api.js reads them.
pub const H_SAMPLES: usize = 0;
/// Index into [`KINDS`].
pub const H_KIND: usize = 1;
/// Index into [`METHODS`].
pub const H_METHOD: usize = 2;
/// The energy (11).
pub const H_ENERGY: usize = 3;
/// Solver iterations.
pub const H_ITERATIONS: usize = 4;
/// Final residual.
pub const H_RESIDUAL: usize = 5;
/// The relaxation's mesh size, −1 when the method has none.
pub const H_MESH: usize = 6;
/// Index into [`BRANCHES`], −1 when the method reports none.
pub const H_BRANCH: usize = 7;
/// The projection's singularity margin (valid when [`H_HAS_SINGULARITY_MARGIN`] is 1).
pub const H_SINGULARITY_MARGIN: usize = 8;
/// 1 when [`H_SINGULARITY_MARGIN`] holds a value, else 0.
pub const H_HAS_SINGULARITY_MARGIN: usize = 9;
/// Byte offsets in wasm memory of times, poses, positions, quaternions,
/// rotationVectors, angularVelocities and velocities (7 entries); for
/// `solveIntoTape` only the poses' ([`poses`]).
pub const H_ARRAYS: usize = 10;
/// Header length.
pub const HEADER_LEN: usize = H_ARRAYS + 7;

/// The variants in header-index order (their names are [`NAMES`]).
pub const KINDS: [Kind; 2] = [Kind::Geodesic, Kind::MinimumAcceleration];
/// See [`KINDS`].
pub const METHODS: [Method; 3] = [Method::ClosedForm, Method::Projection, Method::Relaxation];
/// See [`KINDS`].
pub const BRANCHES: [Branch; 2] = [Branch::Short, Branch::Long];

fn kind_index(kind: Kind) -> f64 {
    match kind {
        Kind::Geodesic => 0.0,
        Kind::MinimumAcceleration => 1.0,
    }
}

fn method_index(method: Method) -> f64 {
    match method {
        Method::ClosedForm => 0.0,
        Method::Projection => 1.0,
        Method::Relaxation => 2.0,
    }
}

fn branch_index(branch: Branch) -> f64 {
    match branch {
        Branch::Short => 0.0,
        Branch::Long => 1.0,
    }
}

/// The names of the header's kind, method and branch indices, in index order:
/// kinds, methods and branches separated by `;`, names by `,` (npm/api.js
/// splits it once). tests/wasm_tape.rs checks it against the core's `as_str`.
pub const NAMES: &str =
    "geodesic,minimum-acceleration;closed-form,projection,relaxation;short,long";

thread_local! {
    /// Static storage: its address never changes, so a view of it stays valid
    /// until memory grows.
    static HEADER: RefCell<[f64; HEADER_LEN]> = const { RefCell::new([0.0; HEADER_LEN]) };
    /// The last motion, whose arrays the header points at.
    static LAST: RefCell<Option<Motion>> = const { RefCell::new(None) };
}

/// Drops the previous call's motion, before solving the next one (so that two
/// motions are never held at once).
pub fn release() {
    LAST.with(|last| {
        if let Ok(mut last) = last.try_borrow_mut() {
            *last = None;
        }
    });
}

fn write(summary: &MotionSummary, samples: usize, arrays: [usize; 7]) -> Float64Array {
    HEADER.with(|header| {
        let mut header = match header.try_borrow_mut() {
            Ok(header) => header,
            // Unreachable (nothing borrows it across a call); a fresh view is still correct.
            Err(_) => return Float64Array::new_with_length(HEADER_LEN as u32),
        };
        let h = &mut *header;
        h[H_SAMPLES] = samples as f64;
        h[H_KIND] = kind_index(summary.kind);
        h[H_METHOD] = method_index(summary.method);
        h[H_ENERGY] = summary.energy;
        h[H_ITERATIONS] = summary.iterations as f64;
        h[H_RESIDUAL] = summary.residual;
        h[H_MESH] = summary.mesh.map_or(-1.0, |m| m as f64);
        h[H_BRANCH] = summary.branch.map_or(-1.0, branch_index);
        h[H_SINGULARITY_MARGIN] = summary.singularity_margin.unwrap_or(0.0);
        h[H_HAS_SINGULARITY_MARGIN] = f64::from(u8::from(summary.singularity_margin.is_some()));
        for (slot, offset) in h[H_ARRAYS..].iter_mut().zip(arrays) {
            *slot = offset as f64;
        }
        // SAFETY: static storage, and npm/api.js reads the view before it
        // calls into wasm again (nothing can grow memory in between).
        unsafe { Float64Array::view(&h[..]) }
    })
}

/// The header of a whole motion; the motion is kept until [`release`].
pub fn motion(motion: Motion) -> Float64Array {
    let summary = MotionSummary {
        kind: motion.kind,
        method: motion.method,
        energy: motion.energy,
        iterations: motion.iterations,
        residual: motion.residual,
        mesh: motion.mesh,
        branch: motion.branch,
        singularity_margin: motion.singularity_margin,
    };
    let offset = |v: &Vec<f64>| v.as_ptr() as usize;
    let arrays = [
        offset(&motion.times),
        offset(&motion.poses),
        offset(&motion.positions),
        offset(&motion.quaternions),
        offset(&motion.rotation_vectors),
        offset(&motion.angular_velocities),
        offset(&motion.velocities),
    ];
    let samples = motion.times.len();
    // Moving the Motion does not move its arrays' heap buffers.
    LAST.with(|last| {
        if let Ok(mut last) = last.try_borrow_mut() {
            *last = Some(motion);
        }
    });
    write(&summary, samples, arrays)
}

/// The header of `solveIntoTape`: the scalars and the byte offset of the
/// poses (the second of the seven offsets; the others 0), or, for `None` (the
/// caller's buffer did not fit, nothing was solved), only the samples, every
/// offset 0.
pub fn poses(solved: Option<(MotionSummary, usize)>, samples: usize) -> Float64Array {
    match solved {
        Some((summary, offset)) => write(&summary, samples, [0, offset, 0, 0, 0, 0, 0]),
        None => write(
            &MotionSummary::new(Kind::Geodesic, Method::ClosedForm),
            samples,
            [0; 7],
        ),
    }
}
