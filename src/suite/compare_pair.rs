//! The `a` and `b` keys of a compare check: two catalog samplers, each `NAME` or `NAME@f32` /
//! `NAME@f64` (a side without a precision runs in the unit's precision), validated here so
//! that an error names the key's line and the nearest valid sampler.

use super::schema::RawCheck;
use super::Kind;
use crate::error::HatboxError;
use crate::real::Precision;
use std::ops::Range;
use toml::Spanned;

/// Splits `NAME@f32` into the name and its precision; `NAME` has none. `None` for another
/// suffix after `@`.
pub fn split_side(side: &str) -> Option<(&str, Option<Precision>)> {
    match side.rsplit_once('@') {
        None => Some((side, None)),
        Some((name, "f32")) => Some((name, Some(Precision::F32))),
        Some((name, "f64")) => Some((name, Some(Precision::F64))),
        Some(_) => None,
    }
}

/// The validated pair of a compare check (`None` for another kind, which may not give `a` or
/// `b`); `err` places a message at a span of the suite file.
pub fn pair(
    kind: Kind,
    raw: &RawCheck,
    err: impl Fn(&Range<usize>, String) -> HatboxError,
) -> Result<Option<(String, String)>, HatboxError> {
    if kind != Kind::Compare {
        return match raw.a.as_ref().or(raw.b.as_ref()) {
            Some(given) => Err(err(
                &given.span(),
                format!(
                    "a {} check takes no a or b (they name the two samplers of a compare check)",
                    kind.name()
                ),
            )),
            None => Ok(None),
        };
    }
    let side = |s: &Option<Spanned<String>>| -> Result<String, HatboxError> {
        let s = s.as_ref().ok_or_else(|| {
            err(
                &raw.kind.span(),
                "a compare check needs both a and b".to_string(),
            )
        })?;
        let names = crate::samplers::names();
        match split_side(s.get_ref()) {
            Some((name, _)) if names.contains(&name) => Ok(s.get_ref().clone()),
            Some((name, _)) => Err(err(
                &s.span(),
                HatboxError::unknown_name("sampler", name, &names).to_string(),
            )),
            None => Err(err(
                &s.span(),
                format!(
                    "'{}': expected a sampler name, optionally followed by @f32 or @f64",
                    s.get_ref()
                ),
            )),
        }
    };
    Ok(Some((side(&raw.a)?, side(&raw.b)?)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::suite::parse_str;
    use std::path::Path;

    fn parse(body: &str) -> Result<crate::suite::Suite, HatboxError> {
        parse_str(
            &format!("name = \"t\"\n[[check]]\n{body}"),
            Path::new("t.toml"),
        )
    }

    #[test]
    fn sides_split_their_precision() {
        assert_eq!(split_side("marsaglia"), Some(("marsaglia", None)));
        assert_eq!(
            split_side("mutant:pole-bias@f32"),
            Some(("mutant:pole-bias", Some(Precision::F32)))
        );
        assert_eq!(split_side("marsaglia@f16"), None);
    }

    #[test]
    fn a_compare_check_parses_and_bad_ones_name_their_line() {
        let s = parse(
            "kind = \"compare\"\na = \"marsaglia@f32\"\nb = \"gaussian\"\nexpect = \"differ\"",
        )
        .unwrap();
        let c = &s.checks[0];
        assert_eq!(c.pair, Some(("marsaglia@f32".into(), "gaussian".into())));
        assert_eq!(c.expect, crate::results::Expect::Reject);
        let e = parse("kind = \"compare\"\na = \"marsaglia\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs a non-empty list of a and b"), "{e}");
        let e = parse("kind = \"compare\"\na = \"marsaglla\"\nb = \"gaussian\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4") && e.contains("marsaglia"), "{e}");
        let e = parse("kind = \"compare\"\na = \"marsaglia@f16\"\nb = \"gaussian\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("@f32 or @f64"), "{e}");
        let e = parse("kind = \"uniformity\"\nsamplers = [\"gaussian\"]\na = \"gaussian\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("takes no a or b"), "{e}");
        let e = parse("kind = \"compare\"\na = \"gaussian\"\nb = \"gaussian\"\nexpect = \"equal\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("same"), "{e}");
        let e = parse(
            "kind = \"compare\"\nsamplers = [\"gaussian\"]\na = \"gaussian\"\nb = \"gaussian\"",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("a compare check takes a and b, not samplers"),
            "{e}"
        );
    }
}
