//! The wasm build prints the floats of its messages through JS's
//! `Number.prototype.toString` (src/value.rs, `Plain`), so that core's float
//! printer is not linked. Here, under Node, against core's own `{}` and `{:e}`
//! (linked into this test binary only), so native and wasm messages agree.
#![cfg(target_arch = "wasm32")]

use se3_motion::value::{format_exponential, format_number, format_plain, Plain};
use wasm_bindgen_test::wasm_bindgen_test;

/// Special values, every power of ten in range with a few mantissas, and a
/// deterministic spread over all bit patterns.
fn values() -> Vec<f64> {
    let mut values = vec![
        0.0, -0.0, 1.0, -1.0, 0.1, 0.3, 1.5e-7, 123.45, 1e300, -2.5e20,
    ];
    values.extend([f64::MIN_POSITIVE, 5e-324, f64::MAX, f64::MIN, f64::EPSILON]);
    values.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e21, 1e-7, 1e-6]);
    for k in -324..=308 {
        for m in [1.0, 1.5, 9.999_999_999_999_999, 1.234_567_890_123_456_7] {
            values.push(format!("{m}e{k}").parse().expect("a decimal literal"));
        }
    }
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    for _ in 0..20_000 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        values.push(f64::from_bits(state));
    }
    values
}

/// The significant digits of a plain or exponential decimal.
fn significant(text: &str) -> String {
    let mantissa = text.split('e').next().unwrap_or(text);
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits
        .trim_start_matches('0')
        .trim_end_matches('0')
        .to_owned()
}

/// Both write the shortest digits that read back as `x`. When 16 or 17 digits
/// are needed, more than one such string can exist: JS picks the one closest
/// to `x`, core's printer may pick a neighbour. Those differ in the last digit.
fn agrees(ours: &str, rust: &str, x: f64) -> bool {
    if ours == rust {
        return true;
    }
    let (a, b) = (significant(ours), significant(rust));
    let n = a.len();
    ours.parse::<f64>().ok() == Some(x) && n >= 16 && b.len() == n && a[..n - 1] == b[..n - 1]
}

#[wasm_bindgen_test]
fn plain_writes_what_rust_display_writes() {
    let mut last_digit = 0;
    for x in values() {
        let bits = x.to_bits();
        let (ours, rust) = (format_plain(x), format!("{x}"));
        assert!(agrees(&ours, &rust, x), "bits {bits:x}: {ours} vs {rust}");
        assert_eq!(Plain(x).to_string(), ours, "bits {bits:x}");
        last_digit += usize::from(ours != rust);
    }
    // The ties are rare: almost every one of the ~22,500 values prints identically.
    assert!(
        last_digit < 200,
        "{last_digit} values differ in the 17th digit"
    );
}

#[wasm_bindgen_test]
fn exponential_writes_what_rust_lower_exp_writes() {
    for x in values() {
        let (ours, rust) = (format_exponential(x), format!("{x:e}"));
        let same = x.is_nan() || ours.parse::<f64>().ok() == Some(x);
        assert!(
            same && agrees(&ours, &rust, x),
            "bits {:x}: {ours} vs {rust}",
            x.to_bits()
        );
    }
}

#[wasm_bindgen_test]
fn numbers_in_messages_are_written_as_users_write_them() {
    assert_eq!(format_number(1e300), "1e300");
    assert_eq!(format_number(-1.5e-7), "-1.5e-7");
    assert_eq!(format_number(0.25), "0.25");
    assert_eq!(format_number(f64::NAN), "NaN");
    assert_eq!(format_number(f64::NEG_INFINITY), "-Infinity");
}
