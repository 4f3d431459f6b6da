//! The problem format: parsing and validation with field paths.
