//! The energy (11) and the acceleration functional (19) of a motion under metric (8).
