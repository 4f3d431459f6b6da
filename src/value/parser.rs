//! A JSON text → [`Value`] parser, with one explicit extension: the bare
//! tokens `NaN`, `Infinity` and `-Infinity` ([`NonFinite::Accept`]).
//!
//! The npm entry points encode a JS problem as one string (npm/encode.js),
//! so that it crosses into wasm in one call instead of hundreds. JSON cannot
//! spell a non-finite number (`JSON.stringify` writes `null`, which would
//! change the error messages), so the encoder writes the bare tokens and the
//! wasm bindings parse with [`NonFinite::Accept`]. Everything else stays
//! strict ([`NonFinite::Reject`]): `Problem::from_json` and the CLI do not
//! accept the tokens.
//!
//! Beyond RFC 8259's grammar, which this follows exactly:
//! - numbers are read exactly (correctly rounded, see [`super::decimal`]), `-0`
//!   is negative zero (as in JS), and a number too large for `f64` is an error;
//! - an escaped lone surrogate (`"\ud800"`, which `JSON.stringify` writes for a
//!   lone surrogate in a JS string) becomes U+FFFD, as the `TextEncoder` that
//!   carries every other JS string into wasm makes it;
//! - object keys keep their order and duplicates, as [`Value`] does.

use super::{decimal, Value};
use crate::error::{Error, Result};

/// Whether [`parse`] accepts the bare tokens `NaN`, `Infinity` and `-Infinity`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NonFinite {
    /// Strict JSON: the tokens are a syntax error.
    Reject,
    /// The npm encoder's dialect: the tokens are the numbers JS spells so.
    Accept,
}

/// Deepest nesting of arrays and objects (serde_json's limit): the parser
/// recurses, and a hostile text must not exhaust the stack.
const MAX_DEPTH: usize = 128;

/// Parses one JSON value (surrounded by optional whitespace) from `text`.
///
/// A syntax error is an [`Error::InvalidInput`] on field `problem`:
/// `invalid JSON: <what> at line L column C` (C counts characters).
///
/// ```
/// use se3_motion::value::{parse, NonFinite};
/// use se3_motion::Value;
/// let v = parse(r#"{"samples": NaN}"#, NonFinite::Accept).unwrap();
/// assert!(matches!(v.get("samples"), Some(Value::Number(x)) if x.is_nan()));
/// assert!(parse(r#"{"samples": NaN}"#, NonFinite::Reject).is_err());
/// ```
pub fn parse(text: &str, non_finite: NonFinite) -> Result<Value> {
    let mut parser = Parser {
        text,
        bytes: text.as_bytes(),
        at: 0,
        non_finite,
        depth: 0,
    };
    parser.whitespace();
    let value = parser.value()?;
    parser.whitespace();
    if parser.at < parser.bytes.len() {
        return Err(parser.error("trailing characters"));
    }
    Ok(value)
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    /// Byte offset of the next unread byte; always on a character boundary.
    at: usize,
    non_finite: NonFinite,
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }

    fn whitespace(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.peek() {
            self.at += 1;
        }
    }

    // Out of line: inlined at each of its call sites it would grow the wasm binary by kilobytes.
    #[cold]
    #[inline(never)]
    fn error(&self, what: &str) -> Error {
        let (mut line, mut column) = (1, 1);
        for &b in self.bytes.get(..self.at).unwrap_or(self.bytes) {
            if b == b'\n' {
                (line, column) = (line + 1, 1);
            } else if b & 0xC0 != 0x80 {
                column += 1; // count characters, not UTF-8 continuation bytes
            }
        }
        Error::invalid(
            "problem",
            format!("invalid JSON: {what} at line {line} column {column}"),
        )
    }

    /// Consumes `word` (a literal such as `true`) and yields `value`.
    fn literal(&mut self, word: &str, value: Value) -> Result<Value> {
        if self.bytes.get(self.at..self.at + word.len()) == Some(word.as_bytes()) {
            self.at += word.len();
            Ok(value)
        } else {
            Err(self.error("expected value"))
        }
    }

    fn value(&mut self) -> Result<Value> {
        let accept = self.non_finite == NonFinite::Accept;
        match self.peek() {
            None => Err(self.error("EOF while parsing a value")),
            Some(b'{') => self.object(),
            Some(b'[') => self.array(),
            Some(b'"') => self.string().map(Value::String),
            Some(b't') => self.literal("true", Value::Bool(true)),
            Some(b'f') => self.literal("false", Value::Bool(false)),
            Some(b'n') => self.literal("null", Value::Null),
            Some(b'N') if accept => self.literal("NaN", Value::Number(f64::NAN)),
            Some(b'I') if accept => self.literal("Infinity", Value::Number(f64::INFINITY)),
            Some(b'-') if accept && self.bytes.get(self.at + 1) == Some(&b'I') => {
                self.literal("-Infinity", Value::Number(f64::NEG_INFINITY))
            }
            Some(b'-' | b'0'..=b'9') => self.number(),
            Some(_) => Err(self.error("expected value")),
        }
    }

    fn digits(&mut self) -> usize {
        let start = self.at;
        while let Some(b'0'..=b'9') = self.peek() {
            self.at += 1;
        }
        self.at - start
    }

    /// `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`, read exactly.
    #[inline(never)]
    fn number(&mut self) -> Result<Value> {
        let negative = self.peek() == Some(b'-');
        if negative {
            self.at += 1;
        }
        let integer = self.at;
        match self.peek() {
            Some(b'0') => self.at += 1,
            Some(b'1'..=b'9') => {
                self.digits();
            }
            _ => return Err(self.error("invalid number")),
        }
        let integer = self.bytes.get(integer..self.at).unwrap_or_default();
        let mut fraction: &[u8] = &[];
        if self.peek() == Some(b'.') {
            self.at += 1;
            let start = self.at;
            if self.digits() == 0 {
                return Err(self.error("invalid number"));
            }
            fraction = self.bytes.get(start..self.at).unwrap_or_default();
        }
        let mut exponent: i64 = 0;
        if let Some(b'e' | b'E') = self.peek() {
            self.at += 1;
            let sign = match self.peek() {
                Some(b'-') => -1,
                Some(b'+') => 1,
                _ => 0,
            };
            if sign != 0 {
                self.at += 1;
            }
            let start = self.at;
            if self.digits() == 0 {
                return Err(self.error("invalid number"));
            }
            // Saturated: far beyond ±10^400 the value is ∞ or 0 anyway.
            for &d in self.bytes.get(start..self.at).unwrap_or_default() {
                exponent = (exponent * 10 + i64::from(d - b'0')).min(1 << 40);
            }
            if sign < 0 {
                exponent = -exponent;
            }
        }
        let x = decimal::to_f64(negative, integer, fraction, exponent);
        if x.is_finite() {
            Ok(Value::Number(x))
        } else {
            Err(self.error("number out of range"))
        }
    }

    fn hex4(&mut self) -> Result<u32> {
        let mut unit = 0;
        for _ in 0..4 {
            match self.peek().and_then(|b| char::from(b).to_digit(16)) {
                Some(digit) => unit = unit * 16 + digit,
                None => return Err(self.error("invalid \\u escape")),
            }
            self.at += 1;
        }
        Ok(unit)
    }

    /// After `\u`: one UTF-16 unit, or a surrogate pair written as two escapes.
    fn unicode_escape(&mut self) -> Result<char> {
        let unit = self.hex4()?;
        if (0xD800..0xDC00).contains(&unit) {
            let resume = self.at;
            if self.bytes.get(self.at..self.at + 2) == Some(b"\\u") {
                self.at += 2;
                let low = self.hex4()?;
                if (0xDC00..0xE000).contains(&low) {
                    let code = 0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00);
                    return Ok(char::from_u32(code).unwrap_or(char::REPLACEMENT_CHARACTER));
                }
                // Not a low surrogate: it is read on its own, next.
                self.at = resume;
            }
            return Ok(char::REPLACEMENT_CHARACTER);
        }
        // A lone low surrogate is not a `char` either.
        Ok(char::from_u32(unit).unwrap_or(char::REPLACEMENT_CHARACTER))
    }

    fn string(&mut self) -> Result<String> {
        self.at += 1; // the opening quote
        let mut out = String::new();
        loop {
            // A run without escapes, copied at once. It ends at an ASCII byte
            // (or the end), so both ends are character boundaries.
            let start = self.at;
            while let Some(b) = self.peek() {
                if b == b'"' || b == b'\\' || b < 0x20 {
                    break;
                }
                self.at += 1;
            }
            match self.text.get(start..self.at) {
                Some(run) => out.push_str(run),
                None => return Err(self.error("invalid UTF-8")),
            }
            match self.peek() {
                None => return Err(self.error("EOF while parsing a string")),
                Some(b'"') => {
                    self.at += 1;
                    return Ok(out);
                }
                Some(b'\\') => {
                    self.at += 1;
                    let escaped = self.peek();
                    self.at += 1;
                    out.push(match escaped {
                        Some(b'"') => '"',
                        Some(b'\\') => '\\',
                        Some(b'/') => '/',
                        Some(b'b') => '\u{8}',
                        Some(b'f') => '\u{c}',
                        Some(b'n') => '\n',
                        Some(b'r') => '\r',
                        Some(b't') => '\t',
                        Some(b'u') => self.unicode_escape()?,
                        _ => {
                            self.at -= 1;
                            return Err(self.error("invalid escape"));
                        }
                    });
                }
                Some(_) => {
                    return Err(self.error("control character (\\u0000-\\u001F) in a string"))
                }
            }
        }
    }

    fn enter(&mut self) -> Result<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error("nested more than 128 levels deep"));
        }
        self.at += 1; // the opening bracket
        self.whitespace();
        Ok(())
    }

    fn array(&mut self) -> Result<Value> {
        self.enter()?;
        let mut items = Vec::new();
        if self.peek() == Some(b']') {
            self.at += 1;
        } else {
            loop {
                items.push(self.value()?);
                self.whitespace();
                match self.peek() {
                    Some(b',') => {
                        self.at += 1;
                        self.whitespace();
                    }
                    Some(b']') => {
                        self.at += 1;
                        break;
                    }
                    None => return Err(self.error("EOF while parsing a list")),
                    Some(_) => return Err(self.error("expected `,` or `]`")),
                }
            }
        }
        self.depth -= 1;
        Ok(Value::Array(items))
    }

    fn object(&mut self) -> Result<Value> {
        self.enter()?;
        let mut entries = Vec::new();
        if self.peek() == Some(b'}') {
            self.at += 1;
        } else {
            loop {
                match self.peek() {
                    Some(b'"') => {}
                    None => return Err(self.error("EOF while parsing an object")),
                    Some(_) => return Err(self.error("key must be a string")),
                }
                let key = self.string()?;
                self.whitespace();
                if self.peek() != Some(b':') {
                    return Err(self.error("expected `:`"));
                }
                self.at += 1;
                self.whitespace();
                entries.push((key, self.value()?));
                self.whitespace();
                match self.peek() {
                    Some(b',') => {
                        self.at += 1;
                        self.whitespace();
                    }
                    Some(b'}') => {
                        self.at += 1;
                        break;
                    }
                    None => return Err(self.error("EOF while parsing an object")),
                    Some(_) => return Err(self.error("expected `,` or `}`")),
                }
            }
        }
        self.depth -= 1;
        Ok(Value::Object(entries))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn accept(text: &str) -> Value {
        parse(text, NonFinite::Accept).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn message(text: &str, non_finite: NonFinite) -> String {
        match parse(text, non_finite) {
            Ok(v) => panic!("{text}: parsed as {v:?}"),
            Err(e) => {
                assert_eq!(e.field(), "problem");
                e.to_string()
            }
        }
    }

    #[test]
    fn non_finite_tokens_only_when_asked() {
        let v = accept("[NaN, Infinity, -Infinity, -0, 1e+21, 5e-324]");
        let Value::Array(items) = v else {
            panic!("not an array");
        };
        let numbers: Vec<f64> = items
            .iter()
            .map(|v| match v {
                Value::Number(x) => *x,
                other => panic!("{other:?}"),
            })
            .collect();
        assert!(numbers[0].is_nan());
        assert_eq!(numbers[1], f64::INFINITY);
        assert_eq!(numbers[2], f64::NEG_INFINITY);
        assert!(numbers[3] == 0.0 && numbers[3].is_sign_negative());
        assert_eq!(numbers[4], 1e21);
        assert_eq!(numbers[5].to_bits(), 1);
        for token in [
            "NaN",
            "Infinity",
            "-Infinity",
            "[1, NaN]",
            r#"{"a": -Infinity}"#,
        ] {
            let text = message(token, NonFinite::Reject);
            assert!(text.starts_with("problem: invalid JSON: "), "{text}");
            assert!(serde_json::from_str::<Value>(token).is_err(), "{token}");
        }
        for bad in [
            "nan",
            "inf",
            "-inf",
            "Infinit",
            "NaNa",
            "-Infinityx",
            "+1",
            "- Infinity",
        ] {
            message(bad, NonFinite::Accept);
        }
    }

    #[test]
    fn errors_name_the_place() {
        assert_eq!(
            message("{\n  \"a\": [1, 2,]\n}", NonFinite::Reject),
            "problem: invalid JSON: expected value at line 2 column 14"
        );
        assert_eq!(
            message("\"é\u{1}\"", NonFinite::Reject),
            "problem: invalid JSON: control character (\\u0000-\\u001F) in a string at line 1 column 3"
        );
        assert!(message("1e400", NonFinite::Accept).contains("number out of range"));
        assert!(message("[1] 2", NonFinite::Accept).contains("trailing characters"));
        assert!(message("", NonFinite::Accept).contains("EOF while parsing a value"));
        assert!(message(r#""\x""#, NonFinite::Accept).contains("invalid escape"));
        assert!(message(r#""\u12g4""#, NonFinite::Accept).contains("invalid \\u escape"));
        assert!(message("{1: 2}", NonFinite::Accept).contains("key must be a string"));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let ok = format!("{}{}", "[".repeat(MAX_DEPTH), "]".repeat(MAX_DEPTH));
        accept(&ok);
        let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
        assert!(message(&deep, NonFinite::Accept).contains("nested more than 128"));
        let objects = "{\"a\":".repeat(100_000);
        assert!(message(&objects, NonFinite::Accept).contains("nested more than 128"));
    }

    #[test]
    fn lone_surrogates_become_replacement_characters() {
        let cases = [
            (r#""\ud800""#, "\u{FFFD}"),
            (r#""\udc00""#, "\u{FFFD}"),
            (r#""\ud83d\ude00""#, "😀"),
            (r#""\ude00\ud83d""#, "\u{FFFD}\u{FFFD}"),
            (r#""\ud800\u0041""#, "\u{FFFD}A"),
            (r#""\ud800\ud83d\ude00x""#, "\u{FFFD}😀x"),
            (r#""a\ud800""#, "a\u{FFFD}"),
            (r#""\u00e9\n\t\"\\\/\b\f\r""#, "é\n\t\"\\/\u{8}\u{c}\r"),
        ];
        for (text, expected) in cases {
            assert_eq!(accept(text), Value::String(expected.into()), "{text}");
            // The same in keys, which are strings too.
            let object = format!("{{{text}: 1}}");
            assert_eq!(
                accept(&object),
                Value::Object(vec![(expected.into(), Value::Number(1.0))])
            );
        }
        assert!(message(r#""\ud800\u12""#, NonFinite::Accept).contains("\\u escape"));
    }

    #[test]
    fn numbers_are_read_exactly() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut values = vec![5e-324, f64::MIN_POSITIVE, f64::MAX, 1e21, 1e-7, 0.1, -0.0];
        for _ in 0..50_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            values.push(f64::from_bits(state));
        }
        for x in values.into_iter().filter(|x| x.is_finite()) {
            // Rust's shortest digits, plain and exponential, and JS's `1e+21` form.
            let exponential = format!("{x:e}");
            let js = if exponential.contains("e-") {
                exponential.clone()
            } else {
                exponential.replace('e', "e+")
            };
            for text in [format!("{x}"), exponential, js] {
                match accept(&text) {
                    Value::Number(y) => assert_eq!(y.to_bits(), x.to_bits(), "{text}"),
                    other => panic!("{text}: {other:?}"),
                }
            }
        }
    }

    fn surrogate_escape(text: &str) -> bool {
        text.to_ascii_lowercase()
            .split("\\u")
            .skip(1)
            .any(|rest| matches!(rest.as_bytes(), [b'd', b'8'..=b'9' | b'a'..=b'f', ..]))
    }

    /// Strict mode accepts exactly what serde_json accepts, with the same tree,
    /// over random edits of JSON texts (lone surrogates aside: serde_json rejects them).
    #[test]
    fn strict_mode_agrees_with_serde_json() {
        let seeds = [
            r#"{"kind": "geodesic", "body": {"inertia": [52, 4, 52], "mass": 12}, "samples": 21}"#,
            r#"[0.5235987755982988, -1.5e-7, 1E+300, 0, -0.0, 18446744073709551615, "a\"b\\c\u00e9"]"#,
            r#"{"a": [true, false, null, {}], "b": [], "a": {"c": "\ud83d\ude00 é"}}"#,
        ];
        let alphabet = b" \t\n{}[],:\"\\-+.eE0123456789aeflnrstuNI/x";
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        let (mut agreed_ok, mut agreed_err) = (0, 0);
        for round in 0..40_000 {
            let mut bytes = seeds[round % seeds.len()].as_bytes().to_vec();
            for _ in 0..1 + next(3) {
                let at = next(bytes.len() + 1);
                let b = alphabet[next(alphabet.len())];
                match next(3) {
                    0 => bytes.insert(at, b),
                    1 if at < bytes.len() => {
                        bytes.remove(at);
                    }
                    _ if at < bytes.len() => bytes[at] = b,
                    _ => bytes.push(b),
                }
            }
            let Ok(text) = String::from_utf8(bytes) else {
                continue;
            };
            let ours = parse(&text, NonFinite::Reject);
            let theirs = serde_json::from_str::<Value>(&text);
            match (&ours, &theirs) {
                (Ok(a), Ok(b)) => {
                    assert_eq!(a, b, "{text}");
                    agreed_ok += 1;
                }
                (Err(_), Err(_)) => agreed_err += 1,
                (Ok(_), Err(_)) if surrogate_escape(&text) => {}
                _ => panic!("{text}: ours {ours:?}, serde_json {theirs:?}"),
            }
        }
        assert!(
            agreed_ok > 5_000 && agreed_err > 5_000,
            "{agreed_ok} {agreed_err}"
        );
    }
}
