//! The projection method (section 4.2).
