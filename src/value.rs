//! A JSON-like value tree that keeps NaN and infinities, for precise input errors.
//!
//! [`crate::problem::Problem`] is parsed from a [`Value`] rather than by a derived
//! `Deserialize`, so that every error can name the field path and say what was
//! expected and what was found. Unlike `serde_json::Value`, a [`Value`] keeps
//! non-finite numbers (a JS `NaN` read by the wasm bindings stays `NaN` instead
//! of becoming `null`), keeps object keys in input order and keeps
//! duplicate keys, so that the problem parser can reject them.
//!
//! The `Deserialize` implementation only calls `deserialize_any`, so it works
//! with any self-describing format such as `serde_json`.
//!
//! ```
//! use se3_motion::Value;
//! let v: Value = serde_json::from_str(r#"{"samples": 3.5, "end": [1, 2]}"#).unwrap();
//! assert_eq!(v.get("samples").map(Value::describe).as_deref(), Some("3.5"));
//! assert_eq!(v.get("end").map(Value::describe).as_deref(), Some("an array of 2"));
//! ```

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;

mod tape;

pub use tape::{decode, encode, VOCABULARY};

/// A JSON value, with numbers as `f64` (NaN and ±∞ allowed) and objects as
/// ordered key–value lists (duplicates kept).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Value {
    /// `null`, `undefined`, or a unit.
    #[default]
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// Any number; integers are converted to `f64`.
    Number(f64),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Value>),
    /// An object, its entries in input order.
    Object(Vec<(String, Value)>),
}

impl Value {
    /// The value of the first entry named `key`, if `self` is an object.
    pub fn get(&self, key: &str) -> Option<&Value> {
        match self {
            Value::Object(entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// A short English description for error messages: `null`, `true`,
    /// `3.5`, `NaN`, `Infinity`, `a string "…"`, `an array of 2`, `an object`.
    pub fn describe(&self) -> String {
        match self {
            Value::Null => "null".to_owned(),
            Value::Bool(b) => b.to_string(),
            Value::Number(x) => format_number(*x),
            Value::String(s) => {
                const MAX: usize = 24;
                format!("the string {}", quote_at_most(s, MAX))
            }
            Value::Array(items) if items.is_empty() => "an empty array".to_owned(),
            Value::Array(items) => format!("an array of {}", items.len()),
            Value::Object(_) => "an object".to_owned(),
        }
    }
}

/// An `f64` shown as Rust's `{}` shows it (`0.0000001`, `-0`, `inf`), for messages.
///
/// On wasm the digits come from JS's `Number.prototype.toString`, which writes
/// the same shortest round-trip digits, so core's float printer (about 15 KiB of
/// wasm) is not linked. Every message formats its floats through this.
#[derive(Clone, Copy)]
pub struct Plain(pub f64);

impl fmt::Display for Plain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&format_plain(self.0))
    }
}

/// [`Plain`] as a `String`.
#[cfg(not(target_arch = "wasm32"))]
pub fn format_plain(x: f64) -> String {
    x.to_string()
}

#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
extern "C" {
    /// A JS number, typed so that its own methods can be called.
    type NumberValue;
    // Both with no argument: the shortest digits that read back as the number.
    #[wasm_bindgen(method, js_name = toString)]
    fn to_string_shortest(this: &NumberValue) -> js_sys::JsString;
    #[wasm_bindgen(method, js_name = toExponential)]
    fn to_exponential_shortest(this: &NumberValue) -> js_sys::JsString;
}

#[cfg(target_arch = "wasm32")]
fn js_number(x: f64) -> NumberValue {
    use wasm_bindgen::JsCast;
    wasm_bindgen::JsValue::from_f64(x).unchecked_into()
}

/// `s` split around its first byte `b` (ASCII), without `str::split_once`'s
/// pattern searcher, which the wasm inlined at each call.
#[cfg(target_arch = "wasm32")]
fn split_at_ascii(s: &str, b: u8) -> Option<(&str, &str)> {
    let (head, tail) = s.split_at_checked(s.bytes().position(|c| c == b)?)?;
    Some((head, tail.get(1..)?))
}

/// `out.push_str(s)`, kept out of line for the messages' string building:
/// inlined, each call carried its own growth code into the wasm.
#[inline(never)]
pub(crate) fn append(out: &mut String, s: &str) {
    out.push_str(s);
}

#[cfg(target_arch = "wasm32")]
fn append_zeros(out: &mut String, count: i32) {
    for _ in 0..count {
        append(out, "0");
    }
}

/// [`Plain`] as a `String`.
#[cfg(target_arch = "wasm32")]
pub fn format_plain(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_owned();
    }
    let mut out = String::from(if x.is_sign_negative() { "-" } else { "" });
    if x.is_infinite() {
        append(&mut out, "inf");
        return out;
    }
    let js = String::from(js_number(x.abs()).to_string_shortest());
    // JS writes 1e+21 and 1.5e-7 in exponent form, with one digit before the point.
    let Some((mantissa, exponent)) = split_at_ascii(&js, b'e') else {
        append(&mut out, &js);
        return out;
    };
    // JS writes the exponent as e+21 or e-7; read by hand (str::parse links a
    // generic integer parser for this one use).
    let magnitude = exponent
        .bytes()
        .filter(u8::is_ascii_digit)
        .fold(0i32, |n, d| n * 10 + i32::from(d - b'0'));
    let point = if exponent.starts_with('-') {
        -magnitude
    } else {
        magnitude
    } + 1; // digits before the point
           // One digit before the point, then `fraction`; joined from slices, as
           // pushing each digit as a char took 0.8 KB of the wasm.
    let (lead, fraction) = split_at_ascii(mantissa, b'.').unwrap_or((mantissa, ""));
    if point <= 0 {
        append(&mut out, "0.");
        append_zeros(&mut out, -point);
        append(&mut out, lead);
        append(&mut out, fraction);
    } else {
        let whole = (point as usize).saturating_sub(lead.len());
        let (before, after) = fraction.split_at_checked(whole).unwrap_or((fraction, ""));
        append(&mut out, lead);
        append(&mut out, before);
        append_zeros(&mut out, (whole - before.len()) as i32);
        if !after.is_empty() {
            append(&mut out, ".");
            append(&mut out, after);
        }
    }
    out
}

/// Formats a number the way a JSON or JS user would write it: `3.5`, `1e300`,
/// `NaN`, `Infinity`, `-Infinity`. Rust's `{}` would print 1e300 with 300 digits.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "Infinity" } else { "-Infinity" }.to_owned()
    } else if x != 0.0 && (x.abs() >= 1e16 || x.abs() < 1e-6) {
        format_exponential(x)
    } else {
        format_plain(x)
    }
}

/// `x` as Rust's `{:e}` writes it (`1e300`, `-1.5e-7`, `-0e0`).
#[cfg(not(target_arch = "wasm32"))]
pub fn format_exponential(x: f64) -> String {
    format!("{x:e}")
}

/// `x` as Rust's `{:e}` writes it (`1e300`, `-1.5e-7`, `-0e0`), from JS's
/// `Number.prototype.toExponential()`, which writes the same shortest
/// round-trip digits (as `1e+300`): `{:e}` would link a second set of Rust's
/// float-printing routines into the wasm binary.
#[cfg(target_arch = "wasm32")]
pub fn format_exponential(x: f64) -> String {
    if !x.is_finite() {
        return format_plain(x);
    }
    // The sign apart: JS writes -0 as 0e+0.
    let mut out = String::from(if x.is_sign_negative() { "-" } else { "" });
    let digits = String::from(js_number(x.abs()).to_exponential_shortest());
    match split_at_ascii(&digits, b'+') {
        Some((mantissa, exponent)) => {
            append(&mut out, mantissa);
            append(&mut out, exponent);
        }
        None => append(&mut out, &digits),
    }
    out
}

/// `x` rounded to `digits` significant digits, in the style of [`format_number`].
///
/// Messages use this instead of `{:.3e}`: Rust's fixed-precision float formatting
/// pulls a second float-printing algorithm into the wasm binary.
pub fn format_significant(x: f64, digits: i32) -> String {
    if !x.is_finite() || x == 0.0 {
        return format_number(x);
    }
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    let rounded = (x * scale).round() / scale;
    format_number(if rounded.is_finite() { rounded } else { x })
}

/// `s` in double quotes with JSON escapes, for error messages. (Rust's `{:?}` would
/// pull Unicode printability tables into the wasm binary.)
pub fn quote(s: &str) -> String {
    quote_at_most(s, usize::MAX)
}

/// [`quote`] of the first `max` characters of `s`, followed by `…` when `s` is
/// longer: one pass (counting the characters first, then collecting the head,
/// took 1 KB of the wasm).
pub fn quote_at_most(s: &str, max: usize) -> String {
    let mut out = String::with_capacity(s.len().min(max) + 2);
    append(&mut out, "\"");
    let mut chars = s.chars();
    for c in chars.by_ref().take(max) {
        let escape = match c {
            '"' => "\\\"",
            '\\' => "\\\\",
            '\n' => "\\n",
            '\t' => "\\t",
            '\r' => "\\r",
            _ => "",
        };
        if !escape.is_empty() {
            append(&mut out, escape);
        } else if (c as u32) < 0x20 || c == '\u{7f}' {
            const HEX: &str = "0123456789abcdef";
            let digit = |d: usize| HEX.get(d..d + 1).unwrap_or_default();
            append(&mut out, "\\u00");
            append(&mut out, digit((c as usize >> 4) & 15));
            append(&mut out, digit(c as usize & 15));
        } else {
            append(&mut out, c.encode_utf8(&mut [0; 4]));
        }
    }
    append(&mut out, "\"");
    if chars.next().is_some() {
        append(&mut out, "…");
    }
    out
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe())
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::String(s.to_owned())
    }
}

impl From<bool> for Value {
    fn from(b: bool) -> Self {
        Value::Bool(b)
    }
}

impl<T: Into<Value>> From<Vec<T>> for Value {
    fn from(items: Vec<T>) -> Self {
        Value::Array(items.into_iter().map(Into::into).collect())
    }
}

struct ValueVisitor;

impl<'de> Visitor<'de> for ValueVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Ok(Value::Number(v))
    }

    fn visit_char<E: de::Error>(self, v: char) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<Value, E> {
        // A typed array of bytes: keep it as the array of numbers it is.
        Ok(Value::Array(
            v.iter().map(|&b| Value::Number(f64::from(b))).collect(),
        ))
    }

    fn visit_none<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Value::deserialize(d)
    }

    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Value::deserialize(d)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        // Cap the pre-allocation: a size hint is not a promise.
        let mut items = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        while let Some(item) = seq.next_element::<Value>()? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut entries = Vec::with_capacity(map.size_hint().unwrap_or(0).min(64));
        while let Some(key) = map.next_key::<Value>()? {
            let key = match key {
                Value::String(s) => s,
                // Non-string keys (a JS Map, a CBOR map) are named by their description.
                other => other.describe(),
            };
            let value = map.next_value::<Value>()?;
            entries.push((key, value));
        }
        Ok(Value::Object(entries))
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(ValueVisitor)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn format_exponential_matches_rust_lower_exp() {
        let mut values = vec![0.0, -0.0, 1.0, -1.0, 0.1, 1.5e-7, 123.45, 1e300, -2.5e20];
        values.extend([
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::EPSILON,
            1e16,
            1e-6,
        ]);
        values.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        // A deterministic spread over every decade, with all 17 digits in play.
        let mut random = crate::test_random::Xorshift::new(0x9e37_79b9_7f4a_7c15);
        for _ in 0..20_000 {
            let x = f64::from_bits(random.bits());
            if x.is_finite() {
                values.push(x);
            }
        }
        for x in values {
            assert_eq!(
                super::format_exponential(x),
                format!("{x:e}"),
                "bits {:x}",
                x.to_bits()
            );
        }
    }

    use super::*;
    use serde::de::value::{Error as DeError, F64Deserializer, U8Deserializer, UnitDeserializer};

    #[test]
    fn parses_json_with_order_and_duplicates() {
        let v: Value = serde_json::from_str(r#"{"b": 1, "a": [true, null, "x"], "b": -2.5}"#)
            .expect("valid JSON");
        let Value::Object(entries) = &v else {
            panic!("expected an object, got {v:?}");
        };
        let keys: Vec<&str> = entries.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["b", "a", "b"]);
        assert_eq!(v.get("b"), Some(&Value::Number(1.0)));
        assert_eq!(
            v.get("a"),
            Some(&Value::Array(vec![
                Value::Bool(true),
                Value::Null,
                Value::String("x".into())
            ]))
        );
    }

    #[test]
    fn keeps_non_finite_numbers() {
        let nan = Value::deserialize(F64Deserializer::<DeError>::new(f64::NAN)).expect("f64");
        assert!(matches!(nan, Value::Number(x) if x.is_nan()));
        assert_eq!(nan.describe(), "NaN");
        let inf =
            Value::deserialize(F64Deserializer::<DeError>::new(f64::NEG_INFINITY)).expect("f64");
        assert_eq!(inf.describe(), "-Infinity");
        let unit = Value::deserialize(UnitDeserializer::<DeError>::new()).expect("unit");
        assert_eq!(unit, Value::Null);
        let int = Value::deserialize(U8Deserializer::<DeError>::new(7)).expect("u8");
        assert_eq!(int, Value::Number(7.0));
    }

    #[test]
    fn large_integers_and_exponents() {
        let v: Value = serde_json::from_str("[18446744073709551615, -9223372036854775808, 1e300]")
            .expect("valid JSON");
        assert_eq!(
            v,
            Value::Array(vec![
                Value::Number(18446744073709551615.0),
                Value::Number(-9223372036854775808.0),
                Value::Number(1e300),
            ])
        );
        assert_eq!(Value::Number(1e300).describe(), "1e300");
        assert_eq!(Value::Number(3.5).describe(), "3.5");
        assert_eq!(Value::Number(-2.0).describe(), "-2");
        assert_eq!(Value::Number(0.0).describe(), "0");
    }

    #[test]
    fn describes_every_variant() {
        assert_eq!(Value::Null.describe(), "null");
        assert_eq!(Value::Bool(false).describe(), "false");
        assert_eq!(Value::from("auto").describe(), "the string \"auto\"");
        assert_eq!(Value::Array(vec![]).describe(), "an empty array");
        assert_eq!(Value::from(vec![1.0, 2.0]).describe(), "an array of 2");
        assert_eq!(Value::Object(vec![]).describe(), "an object");
        let long = "x".repeat(100);
        assert!(Value::from(long.as_str()).describe().ends_with('…'));
    }

    #[test]
    fn quotes_with_json_escapes_and_shortens_by_characters() {
        assert_eq!(quote("a\"b\\c\n\t\r"), r#""a\"b\\c\n\t\r""#);
        assert_eq!(quote("\u{0}\u{1f}\u{7f}é"), r#""\u0000\u001f\u007fé""#);
        assert_eq!(quote_at_most("ééé", 3), "\"ééé\"");
        assert_eq!(quote_at_most("éééé", 3), "\"ééé\"…");
        assert_eq!(quote_at_most("", 0), "\"\"");
        assert_eq!(quote_at_most("a", 0), "\"\"…");
    }
}
