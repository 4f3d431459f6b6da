//! Dispatch of a problem to its method.
