//! The npm encoder's text → [`Value`] parser: JSON's grammar, except that
//! every number is the placeholder `#` and its value comes, in order, from a
//! separate `f64` array.
//!
//! npm/encode.js walks a JS problem once and hands it to wasm as one string
//! plus one `Float64Array` (one crossing instead of hundreds). Keeping the
//! numbers out of the text means no decimal conversion on either side (JS's
//! `String(x)` and a correctly rounded decimal reader, about 5 KiB of wasm),
//! and NaN, ±Infinity and −0 travel as themselves: JSON cannot spell them.
//!
//! Beyond RFC 8259's grammar, which this follows exactly otherwise:
//! - a number is `#` (no digits, no sign); a `#` beyond the array, or a number
//!   left over at the end, is an error;
//! - an escaped lone surrogate (`"\ud800"`, which `JSON.stringify` writes for a
//!   lone surrogate in a JS string) becomes U+FFFD, as the `TextEncoder` that
//!   carries every other JS string into wasm makes it;
//! - object keys keep their order and duplicates, as [`Value`] does.
//!
//! [`encode`] is the Rust twin of npm/encode.js's output format, for tests and
//! for native callers that want to feed the wasm entry points.

use super::Value;
use crate::error::{Error, Result};

/// The number placeholder.
pub const PLACEHOLDER: u8 = b'#';

/// Deepest nesting of arrays and objects (serde_json's limit): the parser
/// recurses, and a hostile text must not exhaust the stack.
const MAX_DEPTH: usize = 128;

/// Parses one value (surrounded by optional whitespace) from `text`, taking
/// the numbers from `numbers` in order.
///
/// A syntax error is an [`Error::InvalidInput`] on field `problem`:
/// `invalid encoding: <what> at line L column C` (C counts characters).
///
/// ```
/// use se3_motion::value::parse;
/// use se3_motion::Value;
/// let v = parse(r#"{"samples": #, "end": [#, #]}"#, &[f64::NAN, -0.0, 1e300]).unwrap();
/// assert!(matches!(v.get("samples"), Some(Value::Number(x)) if x.is_nan()));
/// assert!(parse(r#"{"samples": 3}"#, &[]).is_err());
/// ```
pub fn parse(text: &str, numbers: &[f64]) -> Result<Value> {
    let mut parser = Parser {
        text,
        bytes: text.as_bytes(),
        at: 0,
        numbers: numbers.iter(),
        depth: 0,
    };
    parser.whitespace();
    let value = parser.value()?;
    parser.whitespace();
    if parser.at < parser.bytes.len() {
        return Err(parser.error("trailing characters"));
    }
    if parser.numbers.len() > 0 {
        return Err(parser.error("more numbers than placeholders"));
    }
    Ok(value)
}

/// `value` as the text and numbers [`parse`] reads back (the format of
/// npm/encode.js): `parse(&text, &numbers) == Ok(value.clone())`, NaN aside
/// (NaN ≠ NaN), and −0 kept.
pub fn encode(value: &Value) -> (String, Vec<f64>) {
    fn walk(value: &Value, text: &mut String, numbers: &mut Vec<f64>) {
        match value {
            Value::Null => text.push_str("null"),
            Value::Bool(b) => text.push_str(if *b { "true" } else { "false" }),
            Value::Number(x) => {
                text.push(char::from(PLACEHOLDER));
                numbers.push(*x);
            }
            Value::String(s) => text.push_str(&super::quote(s)),
            Value::Array(items) => {
                text.push('[');
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        text.push(',');
                    }
                    walk(item, text, numbers);
                }
                text.push(']');
            }
            Value::Object(entries) => {
                text.push('{');
                for (i, (key, item)) in entries.iter().enumerate() {
                    if i > 0 {
                        text.push(',');
                    }
                    text.push_str(&super::quote(key));
                    text.push(':');
                    walk(item, text, numbers);
                }
                text.push('}');
            }
        }
    }
    let (mut text, mut numbers) = (String::new(), Vec::new());
    walk(value, &mut text, &mut numbers);
    (text, numbers)
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    /// Byte offset of the next unread byte; always on a character boundary.
    at: usize,
    /// The numbers not yet taken by a placeholder.
    numbers: std::slice::Iter<'a, f64>,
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
            format!("invalid encoding: {what} at line {line} column {column}"),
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
        match self.peek() {
            None => Err(self.error("EOF while parsing a value")),
            Some(b'{') => self.object(),
            Some(b'[') => self.array(),
            Some(b'"') => self.string().map(Value::String),
            Some(b't') => self.literal("true", Value::Bool(true)),
            Some(b'f') => self.literal("false", Value::Bool(false)),
            Some(b'n') => self.literal("null", Value::Null),
            Some(PLACEHOLDER) => match self.numbers.next() {
                Some(&x) => {
                    self.at += 1;
                    Ok(Value::Number(x))
                }
                None => Err(self.error("more placeholders than numbers")),
            },
            Some(_) => Err(self.error("expected value")),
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

    fn ok(text: &str, numbers: &[f64]) -> Value {
        parse(text, numbers).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn message(text: &str, numbers: &[f64]) -> String {
        match parse(text, numbers) {
            Ok(v) => panic!("{text}: parsed as {v:?}"),
            Err(e) => {
                assert_eq!(e.field(), "problem");
                e.to_string()
            }
        }
    }

    fn bits(v: &Value) -> Vec<u64> {
        match v {
            Value::Number(x) => vec![x.to_bits()],
            Value::Array(items) => items.iter().flat_map(bits).collect(),
            Value::Object(entries) => entries.iter().flat_map(|(_, v)| bits(v)).collect(),
            _ => vec![],
        }
    }

    #[test]
    fn numbers_come_from_the_array_bit_for_bit() {
        let numbers = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            1e21,
            5e-324,
        ];
        let v = ok("[#, #,#\n,# ,#,#]", &numbers);
        let expected: Vec<u64> = numbers.iter().map(|x| x.to_bits()).collect();
        assert_eq!(bits(&v), expected);
        // The count must match exactly.
        assert_eq!(
            message("[#, #]", &[1.0]),
            "problem: invalid encoding: more placeholders than numbers at line 1 column 5"
        );
        assert_eq!(
            message("[#]", &[1.0, 2.0]),
            "problem: invalid encoding: more numbers than placeholders at line 1 column 4"
        );
        // A `#` inside a string is a character, not a number.
        assert_eq!(ok(r##""#""##, &[]), Value::String("#".into()));
        // Digits, signs and the JS spellings of non-finite numbers are not numbers here.
        for bad in [
            "1",
            "-1",
            "[0]",
            "-#",
            "#1",
            "#.5",
            "#e3",
            "NaN",
            "Infinity",
            "-Infinity",
        ] {
            message(bad, &[1.0]);
        }
    }

    #[test]
    fn errors_name_the_place() {
        assert_eq!(
            message("{\n  \"a\": [#, #,]\n}", &[1.0, 2.0]),
            "problem: invalid encoding: expected value at line 2 column 14"
        );
        assert_eq!(
            message("\"é\u{1}\"", &[]),
            "problem: invalid encoding: control character (\\u0000-\\u001F) in a string at line 1 column 3"
        );
        assert!(message("[#] #", &[1.0, 2.0]).contains("trailing characters"));
        assert!(message("", &[]).contains("EOF while parsing a value"));
        assert!(message(r#""\x""#, &[]).contains("invalid escape"));
        assert!(message(r#""\u12g4""#, &[]).contains("invalid \\u escape"));
        assert!(message("{#: #}", &[1.0, 2.0]).contains("key must be a string"));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let ok_depth = format!("{}{}", "[".repeat(MAX_DEPTH), "]".repeat(MAX_DEPTH));
        ok(&ok_depth, &[]);
        let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
        assert!(message(&deep, &[]).contains("nested more than 128"));
        let objects = "{\"a\":".repeat(100_000);
        assert!(message(&objects, &[]).contains("nested more than 128"));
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
            assert_eq!(ok(text, &[]), Value::String(expected.into()), "{text}");
            // The same in keys, which are strings too.
            let object = format!("{{{text}: #}}");
            assert_eq!(
                ok(&object, &[1.0]),
                Value::Object(vec![(expected.into(), Value::Number(1.0))])
            );
        }
        assert!(message(r#""\ud800\u12""#, &[]).contains("\\u escape"));
    }

    fn xorshift(seed: u64) -> impl FnMut(usize) -> usize {
        let mut random = crate::test_random::Xorshift::new(seed);
        move |n: usize| (random.bits() % n as u64) as usize
    }

    /// A random tree with every kind of value, random bit patterns as numbers
    /// and strings that need escapes.
    fn random_value(next: &mut impl FnMut(usize) -> usize, depth: usize) -> Value {
        match next(if depth > 4 { 4 } else { 6 }) {
            0 => Value::Null,
            1 => Value::Bool(next(2) == 0),
            2 => {
                let bits = (0..4).fold(0u64, |acc, _| (acc << 16) | next(1 << 16) as u64);
                Value::Number(f64::from_bits(bits))
            }
            3 => {
                let pool = ["", "#", "a\"b", "\\", "é😀", "\u{1}\n", "kind", "#,#"];
                Value::String(pool[next(pool.len())].into())
            }
            4 => Value::Array(
                (0..next(4))
                    .map(|_| random_value(next, depth + 1))
                    .collect(),
            ),
            _ => Value::Object(
                (0..next(4))
                    .map(|i| (format!("k{}#", i % 2), random_value(next, depth + 1)))
                    .collect(),
            ),
        }
    }

    /// Shape equality with numbers compared by bits (NaN included).
    fn same(a: &Value, b: &Value) -> bool {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => x.to_bits() == y.to_bits(),
            (Value::Array(p), Value::Array(q)) => {
                p.len() == q.len() && p.iter().zip(q).all(|(x, y)| same(x, y))
            }
            (Value::Object(p), Value::Object(q)) => {
                p.len() == q.len() && p.iter().zip(q).all(|((k, x), (l, y))| k == l && same(x, y))
            }
            _ => a == b,
        }
    }

    #[test]
    fn encode_then_parse_is_the_identity() {
        let mut next = xorshift(0x2545_f491_4f6c_dd1d);
        for _ in 0..20_000 {
            let value = random_value(&mut next, 0);
            let (text, numbers) = encode(&value);
            let back = ok(&text, &numbers);
            assert!(same(&back, &value), "{text}: {back:?} vs {value:?}");
        }
    }

    fn surrogate_escape(text: &str) -> bool {
        text.to_ascii_lowercase()
            .split("\\u")
            .skip(1)
            .any(|rest| matches!(rest.as_bytes(), [b'd', b'8'..=b'9' | b'a'..=b'f', ..]))
    }

    /// `text` with each `#` outside a string spelled `0`, and how many there
    /// were: the JSON text that reads as the same tree when every number is 0.
    fn as_json(text: &str) -> (String, usize) {
        let (mut out, mut count) = (String::new(), 0);
        let (mut in_string, mut escaped) = (false, false);
        for c in text.chars() {
            if in_string {
                (in_string, escaped) = (escaped || c != '"', !escaped && c == '\\');
            } else if c == '"' {
                in_string = true;
            } else if c == '#' {
                out.push('0');
                count += 1;
                continue;
            }
            out.push(c);
        }
        (out, count)
    }

    /// The grammar is JSON's: over random edits of encoded texts, the parser
    /// accepts exactly what serde_json accepts once each placeholder is spelled
    /// `0`, with the same tree (the edits leave out digits, signs, `.` and `e`,
    /// so that a `0` cannot become part of a longer JSON number).
    #[test]
    fn grammar_agrees_with_serde_json() {
        let seeds = [
            r#"{"kind": "geodesic", "body": {"inertia": [#, #, #], "mass": #}, "samples": #}"#,
            r#"[#, #, #, #, "a\"b\\c\u00e9", null]"#,
            r#"{"a": [true, false, null, {}], "b": [], "a": {"c": "\ud83d\ude00 é"}}"#,
        ];
        let alphabet = b" \t\n{}[],:\"\\#aflnrstuNI/x";
        let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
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
            let (json, count) = as_json(&text);
            let ours = parse(&text, &vec![0.0; count]);
            let theirs = serde_json::from_str::<Value>(&json);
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
