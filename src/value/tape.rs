//! The npm encoder's tape → [`Value`] decoder: a problem as one `f64` array.
//!
//! npm/encode.js walks a JS problem once and hands it to wasm as one
//! `Float64Array` (one crossing, no string to build, copy and parse). Each
//! value is a token followed by its payload:
//!
//! | token | payload | value |
//! |---|---|---|
//! | 0, 1, 2 | none | `null`, `false`, `true` |
//! | 3 | the number | a number (NaN, ±∞ and −0 as themselves) |
//! | 4 | n, then n values | an array |
//! | 5 | n, then n (key, value) pairs; a key is a string token | an object |
//! | 6 | an index into [`VOCABULARY`] | a string of the problem format |
//! | 7 | n, then n UTF-16 code units | any other string (npm/encode.js sends at most 256) |
//!
//! Every key and enumerated value of the problem format is in [`VOCABULARY`],
//! so a valid problem is all numbers and small integers: nothing to compare
//! byte by byte. A lone surrogate among the code units becomes U+FFFD, as the
//! `TextEncoder` that carries other JS strings into wasm makes it. Any tape is
//! safe: a malformed one is an error on field `problem`.
//!
//! [`encode`] is the Rust twin of npm/encode.js, for tests and for native
//! callers that want to feed the wasm entry points.

use super::Value;
use crate::error::{Error, Result};

const NULL: usize = 0;
const FALSE: usize = 1;
const TRUE: usize = 2;
const NUMBER: usize = 3;
const ARRAY: usize = 4;
const OBJECT: usize = 5;
const WORD: usize = 6;
const TEXT: usize = 7;

/// The problem format's keys and enumerated values ([`crate::problem`]'s own
/// list), spelled by index on the tape. npm/api.js reads them once through
/// `resultNames()`. A string missing here would still work (spelled out as
/// code units), only more slowly.
pub const VOCABULARY: [&str; 29] = crate::problem::NAMES;

/// Deepest nesting of arrays and objects: the decoder recurses, and a hostile
/// tape must not exhaust the stack.
const MAX_DEPTH: usize = 128;

/// Most items reserved ahead of a length; beyond it the vector grows as the
/// items arrive. A length is bounded by the rest of the tape only, so that
/// nested lengths reserving it up front would claim the tape's size once per
/// level (128 levels of a 30 MiB tape are more than wasm's 4 GiB).
const PRESIZED: usize = 16;

/// Decodes one value that spans the whole of `tape`.
///
/// ```
/// use se3_motion::value::{decode, encode};
/// use se3_motion::Value;
/// let v = Value::Object(vec![("samples".into(), Value::Number(f64::NAN))]);
/// let tape = encode(&v);
/// assert_eq!(tape[..4], [5.0, 1.0, 6.0, 5.0]); // an object of 1: the word `samples`, …
/// assert!(matches!(decode(&tape).unwrap().get("samples"), Some(Value::Number(x)) if x.is_nan()));
/// assert!(decode(&tape[..4]).is_err());
/// ```
pub fn decode(tape: &[f64]) -> Result<Value> {
    let mut reader = Reader { tape, at: 0 };
    let value = reader.value(0)?;
    if reader.at < tape.len() {
        return Err(reader.error("entries after the value"));
    }
    Ok(value)
}

/// `value` as the tape [`decode`] reads back: `decode(&encode(v)) == Ok(v)`,
/// NaN aside (NaN ≠ NaN), and −0 kept.
pub fn encode(value: &Value) -> Vec<f64> {
    fn string(s: &str, tape: &mut Vec<f64>) {
        match VOCABULARY.iter().position(|word| *word == s) {
            Some(index) => tape.extend([WORD as f64, index as f64]),
            None => {
                let units: Vec<u16> = s.encode_utf16().collect();
                tape.extend([TEXT as f64, units.len() as f64]);
                tape.extend(units.iter().map(|&u| f64::from(u)));
            }
        }
    }
    fn walk(value: &Value, tape: &mut Vec<f64>) {
        match value {
            Value::Null => tape.push(NULL as f64),
            Value::Bool(b) => tape.push(if *b { TRUE } else { FALSE } as f64),
            Value::Number(x) => tape.extend([NUMBER as f64, *x]),
            Value::String(s) => string(s, tape),
            Value::Array(items) => {
                tape.extend([ARRAY as f64, items.len() as f64]);
                items.iter().for_each(|item| walk(item, tape));
            }
            Value::Object(entries) => {
                tape.extend([OBJECT as f64, entries.len() as f64]);
                for (key, item) in entries {
                    string(key, tape);
                    walk(item, tape);
                }
            }
        }
    }
    let mut tape = Vec::new();
    walk(value, &mut tape);
    tape
}

struct Reader<'a> {
    tape: &'a [f64],
    /// Index of the next unread entry.
    at: usize,
}

impl Reader<'_> {
    // Out of line: inlined at each call site it would grow the wasm binary.
    #[cold]
    #[inline(never)]
    fn error(&self, what: &str) -> Error {
        Error::invalid(
            "problem",
            format!("invalid encoding: {what} at entry {}", self.at),
        )
    }

    fn next(&mut self) -> Result<f64> {
        let x = *self
            .tape
            .get(self.at)
            .ok_or_else(|| self.error("unexpected end"))?;
        self.at += 1;
        Ok(x)
    }

    /// An entry that is an integer in 0..=max: a token, a length or an index.
    fn integer(&mut self, max: usize) -> Result<usize> {
        let x = self.next()?;
        // NaN fails both comparisons.
        if x >= 0.0 && x <= max as f64 && x == x.trunc() {
            Ok(x as usize)
        } else {
            self.at -= 1;
            Err(self.error("expected an integer token, length or index"))
        }
    }

    /// A length of items that each take at least `width` entries: no longer
    /// than what is left of the tape.
    fn length(&mut self, width: usize) -> Result<usize> {
        let left = self.tape.len() - self.at;
        self.integer(left / width)
    }

    fn string(&mut self, token: usize) -> Result<String> {
        match token {
            WORD => Ok(VOCABULARY[self.integer(VOCABULARY.len() - 1)?].to_owned()),
            TEXT => {
                let n = self.length(1)?;
                let mut units = Vec::with_capacity(n.min(PRESIZED));
                for _ in 0..n {
                    units.push(self.integer(0xFFFF)? as u16);
                }
                let mut text = String::with_capacity(n.min(PRESIZED));
                for c in char::decode_utf16(units) {
                    let c = c.unwrap_or(char::REPLACEMENT_CHARACTER);
                    super::append(&mut text, c.encode_utf8(&mut [0; 4]));
                }
                Ok(text)
            }
            _ => {
                self.at -= 1;
                Err(self.error("expected a string token"))
            }
        }
    }

    fn value(&mut self, depth: usize) -> Result<Value> {
        if depth > MAX_DEPTH {
            return Err(self.error("nested more than 128 levels deep"));
        }
        let token = self.integer(TEXT)?;
        Ok(match token {
            NULL => Value::Null,
            FALSE => Value::Bool(false),
            TRUE => Value::Bool(true),
            NUMBER => Value::Number(self.next()?),
            ARRAY => {
                let n = self.length(1)?;
                let mut items = Vec::with_capacity(n.min(PRESIZED));
                for _ in 0..n {
                    items.push(self.value(depth + 1)?);
                }
                Value::Array(items)
            }
            OBJECT => {
                let n = self.length(3)?;
                let mut entries = Vec::with_capacity(n.min(PRESIZED));
                for _ in 0..n {
                    let key_token = self.integer(TEXT)?;
                    let key = self.string(key_token)?;
                    entries.push((key, self.value(depth + 1)?));
                }
                Value::Object(entries)
            }
            _ => Value::String(self.string(token)?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(tape: &[f64]) -> String {
        match decode(tape) {
            Ok(v) => panic!("{tape:?}: decoded as {v:?}"),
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
    fn numbers_cross_bit_for_bit() {
        let numbers = [
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            1e21,
            5e-324,
            f64::MAX,
        ];
        let v = Value::Array(numbers.iter().map(|&x| Value::Number(x)).collect());
        let expected: Vec<u64> = numbers.iter().map(|x| x.to_bits()).collect();
        assert_eq!(bits(&decode(&encode(&v)).unwrap()), expected);
    }

    #[test]
    fn malformed_tapes_name_the_entry() {
        assert_eq!(
            message(&[]),
            "problem: invalid encoding: unexpected end at entry 0"
        );
        assert_eq!(
            message(&[4.0, 1.5, 0.0]),
            "problem: invalid encoding: expected an integer token, length or index at entry 1"
        );
        assert_eq!(
            message(&[4.0, 2.0, 3.0, 1.0]),
            "problem: invalid encoding: unexpected end at entry 4"
        );
        assert_eq!(
            message(&[4.0, 1.0, 3.0]),
            "problem: invalid encoding: unexpected end at entry 3"
        );
        assert_eq!(
            message(&[0.0, 0.0]),
            "problem: invalid encoding: entries after the value at entry 1"
        );
        for token in [8.0, -1.0, 0.5, f64::NAN, f64::INFINITY, 1e300] {
            assert!(message(&[token]).contains("expected an integer token"));
        }
        // Keys are strings; words are indices into the vocabulary; code units are u16.
        assert!(message(&[5.0, 1.0, 3.0, 1.0, 0.0]).contains("expected a string token at entry 2"));
        assert!(message(&[6.0, VOCABULARY.len() as f64]).contains("at entry 1"));
        assert!(message(&[7.0, 1.0, 65536.0]).contains("at entry 2"));
        // A length beyond what the rest of the tape can hold is refused before reserving it.
        assert!(message(&[4.0, 1e9]).contains("at entry 1"));
        assert!(message(&[5.0, 2.0, 6.0, 0.0, 0.0]).contains("at entry 1"));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let nested = |depth: usize| {
            let mut tape: Vec<f64> = [ARRAY as f64, 1.0].repeat(depth);
            tape.push(NULL as f64);
            tape
        };
        assert!(decode(&nested(MAX_DEPTH)).is_ok());
        assert!(message(&nested(100_000)).contains("nested more than 128"));
    }

    #[test]
    fn strings_are_read_as_javascript_strings() {
        let units = |s: &[u16]| {
            let mut tape = vec![TEXT as f64, s.len() as f64];
            tape.extend(s.iter().map(|&u| f64::from(u)));
            decode(&tape).unwrap()
        };
        let cases: [(&[u16], &str); 5] = [
            (&[0xD800], "\u{FFFD}"),
            (&[0xDC00], "\u{FFFD}"),
            (&[0xD83D, 0xDE00], "😀"),
            (&[0xDE00, 0xD83D], "\u{FFFD}\u{FFFD}"),
            (&[0x61, 0xD800, 0x41], "a\u{FFFD}A"),
        ];
        for (code_units, expected) in cases {
            assert_eq!(units(code_units), Value::String(expected.into()));
        }
        // Words and spelled-out strings decode alike.
        for word in VOCABULARY {
            let spelled = units(&word.encode_utf16().collect::<Vec<_>>());
            assert_eq!(spelled, Value::String(word.into()));
            assert_eq!(encode(&spelled)[0], WORD as f64, "{word}");
        }
    }

    fn xorshift(seed: u64) -> impl FnMut(usize) -> usize {
        let mut random = crate::test_random::Xorshift::new(seed);
        move |n: usize| (random.bits() % n as u64) as usize
    }

    /// A random tree with every kind of value, random bit patterns as numbers,
    /// words, and strings beyond the basic plane.
    fn random_value(next: &mut impl FnMut(usize) -> usize, depth: usize) -> Value {
        let string = |next: &mut dyn FnMut(usize) -> usize| match next(3) {
            0 => VOCABULARY[next(VOCABULARY.len())].to_owned(),
            _ => (0..next(6))
                .map(|_| ['a', 'é', '\u{FFFD}', '😀', '"', '\0'][next(6)])
                .collect(),
        };
        match next(if depth > 4 { 4 } else { 6 }) {
            0 => Value::Null,
            1 => Value::Bool(next(2) == 0),
            2 => {
                let bits = (0..4).fold(0u64, |acc, _| (acc << 16) | next(1 << 16) as u64);
                Value::Number(f64::from_bits(bits))
            }
            3 => Value::String(string(next)),
            4 => Value::Array(
                (0..next(4))
                    .map(|_| random_value(next, depth + 1))
                    .collect(),
            ),
            _ => Value::Object(
                (0..next(4))
                    .map(|_| (string(next), random_value(next, depth + 1)))
                    .collect(),
            ),
        }
    }

    #[test]
    fn encode_then_decode_is_the_identity() {
        let mut next = xorshift(7);
        for _ in 0..2_000 {
            let v = random_value(&mut next, 0);
            let back = decode(&encode(&v)).unwrap();
            // Compare by the tape again: NaN payloads compare by bits there.
            let (a, b) = (encode(&v), encode(&back));
            assert_eq!(
                a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn random_tapes_never_panic() {
        let mut next = xorshift(11);
        for _ in 0..20_000 {
            let tape: Vec<f64> = (0..next(12))
                .map(|_| match next(4) {
                    0 => next(9) as f64,
                    1 => next(3) as f64 - 1.0,
                    2 => f64::from_bits(next(usize::MAX) as u64),
                    _ => 0.5,
                })
                .collect();
            let _ = decode(&tape);
        }
    }
}
