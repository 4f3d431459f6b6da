//! Reading the problem format's values, field by field, with the field path in
//! every error and a suggestion for a misspelt name.

use super::validation::{check_body, check_finite};
use super::{BODY_FIELDS, END_FIELDS, MAX_MAGNITUDE, QUATERNION_NORM_TOLERANCE};
use crate::body::Body;
use crate::boundary::Endpoint;
use crate::error::{Error, Result};
use crate::motion::Kind;
use crate::so3;
use crate::value::{append, format_exponential, format_number, quote_at_most, Value};
use nalgebra::Vector3;

/// The entries of an object, checked against its allowed field names.
pub(super) struct Fields<'a> {
    pub(super) entries: &'a [(String, Value)],
}

impl<'a> Fields<'a> {
    /// `prefix` is the dotted path of the object ("" at the top), `name` how to
    /// call the object itself in an error.
    pub(super) fn new(
        prefix: &str,
        name: &str,
        value: &'a Value,
        allowed: &[&str],
    ) -> Result<Fields<'a>> {
        let entries = match value {
            Value::Object(entries) => entries.as_slice(),
            other => {
                return Err(Error::invalid(
                    name,
                    format!("expected an object, got {}", other.describe()),
                ))
            }
        };
        for (i, (key, _)) in entries.iter().enumerate() {
            let path = || join(prefix, key); // formatted only for an error
            if !allowed.contains(&key.as_str()) {
                let hint = match suggestion(key, allowed) {
                    Some(s) => format!(" (did you mean \"{s}\"?)"),
                    None => String::new(),
                };
                return Err(Error::invalid(
                    path(),
                    format!("unknown field{hint}; expected one of {}", quoted(allowed)),
                ));
            }
            if entries[..i].iter().any(|(k, _)| k == key) {
                return Err(Error::invalid(path(), "duplicate field"));
            }
        }
        Ok(Fields { entries })
    }

    /// The value of a required field, `None` when absent; a `null` is returned
    /// and then rejected by the type check ("expected …, got null").
    pub(super) fn required(&self, key: &str) -> Option<&'a Value> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// The value of an optional field, `None` when absent or `null`.
    pub(super) fn get(&self, key: &str) -> Option<&'a Value> {
        self.required(key).filter(|v| !matches!(v, Value::Null))
    }
}

/// The dotted path of `key` in the object at `prefix`. A key that is not a
/// plain name (empty, or with spaces, dots, control characters) is quoted and
/// escaped, and a long one shortened, so that every message stays one short line.
pub(super) fn join(prefix: &str, key: &str) -> String {
    const MAX: usize = 40;
    let plain = !key.is_empty()
        && key.len() <= MAX
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let key = if plain {
        key.to_owned()
    } else {
        quote_at_most(key, MAX)
    };
    if prefix.is_empty() {
        key
    } else {
        format!("{prefix}.{key}")
    }
}

pub(super) fn quoted(names: &[&str]) -> String {
    let mut out = String::new();
    for (i, name) in names.iter().enumerate() {
        append(&mut out, if i == 0 { "\"" } else { ", \"" });
        append(&mut out, name);
        append(&mut out, "\"");
    }
    out
}

pub(super) fn one_of(names: &[&str]) -> String {
    format!("one of {}", quoted(names))
}

pub(super) fn missing(field: &str, expected: &str) -> Error {
    Error::invalid(field, format!("missing; expected {expected}"))
}

/// The allowed name closest to `key` in edit distance, if it is close enough to be a typo.
pub(super) fn suggestion<'n>(key: &str, allowed: &[&'n str]) -> Option<&'n str> {
    allowed
        .iter()
        .map(|&name| (edit_distance(key, name), name))
        .filter(|&(d, name)| d <= 2.max(name.len() / 4))
        .min_by_key(|&(d, _)| d)
        .map(|(_, name)| name)
}

/// Levenshtein distance over characters, ignoring ASCII case, from any `a` to
/// an ASCII `b` (the format's names; its bytes are then its characters, and no
/// `Vec<char>` or lowercased copies are needed).
pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let b = b.as_bytes();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(!ca.eq_ignore_ascii_case(&char::from(cb))));
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The index of the string `v` among `names`.
pub(super) fn choice(field: &str, v: &Value, names: &[&str]) -> Result<usize> {
    if let Value::String(s) = v {
        if let Some(i) = names.iter().position(|n| n == s) {
            return Ok(i);
        }
        let hint = match suggestion(s, names) {
            Some(n) => format!(" (did you mean \"{n}\"?)"),
            None => String::new(),
        };
        return Err(Error::invalid(
            field,
            format!("expected {}, got {}{hint}", one_of(names), v.describe()),
        ));
    }
    Err(Error::invalid(
        field,
        format!("expected {}, got {}", one_of(names), v.describe()),
    ))
}

pub(super) fn number(field: &str, v: &Value) -> Result<f64> {
    match v {
        Value::Number(x) => check_finite(field, *x),
        other => Err(Error::invalid(
            field,
            format!("expected a finite number, got {}", other.describe()),
        )),
    }
}

/// An integer in `min..=max`. 3.5 is not an integer; 1e300 is one, but too large.
pub(super) fn integer(field: &str, v: &Value, min: usize, max: usize) -> Result<usize> {
    let x = match v {
        Value::Number(x) if x.is_finite() && x.fract() == 0.0 => *x,
        other => {
            return Err(Error::invalid(
                field,
                format!("expected an integer, got {}", other.describe()),
            ))
        }
    };
    if x < min as f64 {
        return Err(Error::invalid(
            field,
            format!("must be at least {min}, got {}", format_number(x)),
        ));
    }
    if x > max as f64 {
        return Err(Error::invalid(
            field,
            format!("must be at most {max}, got {}", format_number(x)),
        ));
    }
    // In range, so the conversion is exact.
    Ok(x as usize)
}

/// Exactly `N` finite numbers.
pub(super) fn numbers<const N: usize>(field: &str, v: &Value) -> Result<[f64; N]> {
    let items = match v {
        Value::Array(items) if items.len() == N => items,
        // "got 3" would read as a count: say what was given.
        Value::Number(x) => {
            return Err(Error::invalid(
                field,
                format!(
                    "expected {N} finite numbers, got the number {}",
                    format_number(*x)
                ),
            ))
        }
        other => {
            return Err(Error::invalid(
                field,
                format!("expected {N} finite numbers, got {}", other.describe()),
            ))
        }
    };
    let mut out = [0.0; N];
    for (i, (slot, item)) in out.iter_mut().zip(items).enumerate() {
        // The element's path is formatted only for its error (this runs on every call).
        *slot = match item {
            Value::Number(x) if x.abs() <= MAX_MAGNITUDE => *x, // as check_finite
            _ => number(&format!("{field}[{i}]"), item)?,
        };
    }
    Ok(out)
}

pub(super) fn vector3(field: &str, v: &Value) -> Result<Vector3<f64>> {
    numbers::<3>(field, v).map(Vector3::from)
}

pub(super) fn parse_body(v: &Value) -> Result<Body> {
    let fields = Fields::new("body", "body", v, BODY_FIELDS)?;
    let mass = match fields.required("mass") {
        None => return Err(missing("body.mass", "a positive number")),
        Some(v) => number("body.mass", v)?,
    };
    match (fields.get("inertia"), fields.get("box")) {
        (Some(_), Some(_)) => Err(Error::invalid(
            "body",
            "expected either \"inertia\" or \"box\", got both",
        )),
        (None, None) => Err(missing(
            "body.inertia",
            "3 positive numbers [Gxx, Gyy, Gzz] (or \"box\": [a, b, c])",
        )),
        (Some(inertia), None) => Body::from_inertia(numbers("body.inertia", inertia)?, mass),
        (None, Some(size)) => {
            let body = Body::from_box(numbers("body.box", size)?, mass)?;
            // The moments of a huge box can exceed the bound although the edges do not.
            check_body(&body).map_err(|_| {
                Error::invalid(
                    "body.box",
                    format!(
                        "the moments of inertia exceed {}",
                        format_exponential(MAX_MAGNITUDE)
                    ),
                )
            })?;
            Ok(body)
        }
    }
}

/// `name.key` for the endpoints' fields, as static strings: formatting them
/// on every solve showed in profiles (a tenth of a small solve in wasm).
pub(super) fn endpoint_path(name: &str, key: &'static str) -> &'static str {
    let start = name == "start";
    match key {
        "rotation" if start => "start.rotation",
        "rotation" => "end.rotation",
        "quaternion" if start => "start.quaternion",
        "quaternion" => "end.quaternion",
        "position" if start => "start.position",
        "position" => "end.position",
        "angularVelocity" if start => "start.angularVelocity",
        "angularVelocity" => "end.angularVelocity",
        "velocity" if start => "start.velocity",
        "velocity" => "end.velocity",
        _ => key, // no other fields (END_FIELDS)
    }
}

pub(super) fn parse_endpoint(name: &str, v: Option<&Value>, kind: Kind) -> Result<Endpoint> {
    let Some(v) = v else {
        return Err(missing(
            name,
            "an object with \"rotation\" or \"quaternion\", and \"position\"",
        ));
    };
    let fields = Fields::new(name, name, v, END_FIELDS)?;
    let path = |key: &'static str| endpoint_path(name, key);

    let rotation = match (fields.get("rotation"), fields.get("quaternion")) {
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                name,
                "expected either \"rotation\" or \"quaternion\", got both",
            ))
        }
        (None, None) => {
            return Err(missing(
                path("rotation"),
                "3 finite numbers, a rotation vector (or \"quaternion\": [x, y, z, w])",
            ))
        }
        (Some(sigma), None) => so3::exp(&vector3(path("rotation"), sigma)?),
        (None, Some(q)) => so3::from_quaternion(&unit_quaternion(
            path("quaternion"),
            &numbers::<4>(path("quaternion"), q)?,
        )?),
    };
    let position = match fields.required("position") {
        None => return Err(missing(path("position"), "3 finite numbers")),
        Some(v) => vector3(path("position"), v)?,
    };
    let velocity_field = |key: &'static str, what: &str| -> Result<Vector3<f64>> {
        let given = match kind {
            Kind::MinimumAcceleration => fields.required(key),
            Kind::Geodesic => fields.get(key),
        };
        match given {
            Some(v) => vector3(path(key), v),
            None if kind == Kind::MinimumAcceleration => Err(Error::invalid(
                path(key),
                format!(
                    "missing; required for minimum-acceleration motions: {what}, 3 finite numbers"
                ),
            )),
            None => Ok(Vector3::zeros()),
        }
    };
    let angular_velocity = velocity_field("angularVelocity", "the body-frame angular velocity ω")?;
    let velocity = velocity_field("velocity", "the fixed-frame velocity ḋ")?;
    Ok(Endpoint {
        rotation,
        position,
        angular_velocity,
        velocity,
    })
}

/// Normalises a nearly unit quaternion; rejects zero and other norms.
pub(super) fn unit_quaternion(field: &str, q: &[f64; 4]) -> Result<[f64; 4]> {
    // Scale first so that the norm of large finite components cannot overflow.
    let scale = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Err(Error::invalid(
            field,
            "the zero quaternion is not a rotation; expected a unit quaternion [x, y, z, w]",
        ));
    }
    let norm = scale * q.iter().map(|x| (x / scale).powi(2)).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(Error::invalid(
            field,
            format!(
                "expected a unit quaternion [x, y, z, w], got norm {}; norms within \
                 {} of 1 are normalised",
                format_number(norm),
                format_exponential(QUATERNION_NORM_TOLERANCE)
            ),
        ));
    }
    Ok(q.map(|x| x / norm))
}
