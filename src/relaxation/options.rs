//! Options of the relaxation solver.

/// How eq. (7) enters the ODE (23).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kinematics {
    /// The exact eq. (7), α(y) = (y/2)cot(y/2). The default.
    #[default]
    Exact,
    /// The paper's truncated series (25). Only to reproduce the paper: it
    /// misses the true geodesic by 3.6e-3 rad on the paper's slab case.
    TruncatedSeries,
}

/// Options of [`crate::relaxation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxationOptions {
    /// Number of mesh points M ≥ 3. `None`: chosen by the solver to meet its
    /// accuracy target (1e-6 rad at every output sample).
    pub mesh: Option<usize>,
    /// Newton stops when the max-norm of the collocation residual and of the
    /// last correction are below this.
    pub tolerance: f64,
    /// Newton iterations allowed in each Newton solve: each mesh, each branch and
    /// each continuation step (continuation steps allow at most 12).
    pub max_iterations: usize,
    /// Exact kinematics (7), or the paper's series (25).
    pub kinematics: Kinematics,
}

impl Default for RelaxationOptions {
    fn default() -> Self {
        RelaxationOptions {
            mesh: None,
            tolerance: 1e-10,
            max_iterations: 50,
            kinematics: Kinematics::Exact,
        }
    }
}
