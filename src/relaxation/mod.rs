//! The relaxation method (section 4.1).

mod options;

pub use options::{Kinematics, RelaxationOptions};
