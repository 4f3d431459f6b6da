//! The poses of `solveIntoTape`: solved into a scratch buffer in wasm memory,
//! reused between calls, which npm/api.js copies into the caller's
//! `Float64Array` with the typed-array intrinsics (so no user code runs, and a
//! `Float64Array` of another realm is accepted as it is).

use std::cell::RefCell;

thread_local! {
    /// Reused between calls, so that an animation loop calling `solveInto`
    /// every frame does not allocate in wasm.
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Solves `problem`'s poses ([`crate::solve_poses_into`]) into the scratch
/// buffer; returns the scalars and the byte offset of the poses in wasm
/// memory, valid until the next call into the module.
pub fn solve_poses(problem: &crate::Problem) -> crate::Result<(crate::MotionSummary, usize)> {
    let length = 16 * problem.samples();
    SCRATCH.with(|scratch| {
        let mut borrowed = scratch.try_borrow_mut();
        let buffer: &mut Vec<f64> = match borrowed.as_mut() {
            Ok(buffer) => buffer,
            // Unreachable (nothing borrows it across a call); refuse rather than trap.
            Err(_) => return Err(crate::Error::invalid("poses", "solveInto re-entered")),
        };
        // Do not keep a huge buffer alive after one huge call.
        if buffer.capacity() > 4 * length.max(1 << 14) {
            *buffer = Vec::new();
        }
        // The solver writes every number (or fails, and nothing is copied
        // out), so a buffer of the right length is reused as it is.
        if buffer.len() != length {
            buffer.clear();
            buffer.resize(length, 0.0);
        }
        let summary = crate::solve_poses_into(problem, buffer)?;
        Ok((summary, buffer.as_ptr() as usize))
    })
}
