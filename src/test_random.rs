//! A deterministic pseudo-random stream for the unit tests: xorshift64, so
//! that every run draws the same cases.

/// Marsaglia's xorshift64 (13, 7, 17).
pub(crate) struct Xorshift(u64);

impl Xorshift {
    /// A stream from a nonzero seed.
    pub(crate) fn new(seed: u64) -> Self {
        Xorshift(seed)
    }

    /// The next 64 bits.
    pub(crate) fn bits(&mut self) -> u64 {
        let mut s = self.0;
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        self.0 = s;
        s
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.bits() >> 11) as f64 / (1u64 << 53) as f64
    }
}
