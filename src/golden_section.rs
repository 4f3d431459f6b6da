//! Golden-section search: the minimum of a unimodal function on an interval,
//! for the projection's dip of tr(P)I − P and the precession's search in k.

/// (√5 − 1)/2.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// Shrinks [lo, hi] around the minimum of `f` until it is at most `relative`
/// of its first width, or within a few ulps; returns the middle of what is left.
/// A NaN moves the bracket away from itself.
#[inline(never)]
pub(crate) fn golden_section(
    f: &dyn Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    relative: f64,
) -> f64 {
    let width = hi - lo;
    let mut x1 = hi - GOLDEN * (hi - lo);
    let mut x2 = lo + GOLDEN * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..100 {
        if f1 < f2 || f2.is_nan() {
            (hi, x2, f2) = (x2, x1, f1);
            x1 = hi - GOLDEN * (hi - lo);
            f1 = f(x1);
        } else {
            (lo, x1, f1) = (x1, x2, f2);
            x2 = lo + GOLDEN * (hi - lo);
            f2 = f(x2);
        }
        if hi - lo <= relative * width || hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::golden_section;

    #[test]
    fn finds_the_minimum_to_the_tolerance_asked() {
        let f = |x: f64| (x - 0.3).powi(2) + 1.0;
        // To about √ε: f is flat to rounding within that of its minimum.
        assert!((golden_section(&f, -1.0, 2.0, 0.0) - 0.3).abs() < 1e-7);
        assert!((golden_section(&f, -1.0, 2.0, 1e-3) - 0.3).abs() < 3e-3);
        // A NaN region is left behind, not converged on.
        let g = |x: f64| if x < 0.0 { f64::NAN } else { (x - 0.5).powi(2) };
        assert!((golden_section(&g, -1.0, 1.0, 0.0) - 0.5).abs() < 1e-8);
    }
}
