//! Command-line solver: reads a problem (file or stdin), prints the motion as JSON.

fn main() {}
