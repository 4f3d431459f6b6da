//! A JSON-like value tree that keeps NaN and infinities, for precise input errors.
