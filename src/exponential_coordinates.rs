//! Exponential coordinates σ of SO(3) and their kinematics, eq. (7).
