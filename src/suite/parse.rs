//! Reading a suite file: TOML through serde ([`super::schema`]), then every name checked
//! against its registry, every number against its domain. Each error names the file, the
//! line and column, what was expected, and for a misspelt name the nearest valid one.

use super::schema::{RawCheck, RawClaim, RawParams, RawSuite};
use super::{CheckSpec, ClaimSpec, EnvmapOptions, Kind, Suite};
use crate::error::{nearest_name, HatboxError};
use crate::samplers::SamplerParams;
use std::collections::BTreeSet;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Reads and validates the suite at `path`.
pub fn load(path: &Path) -> Result<Suite, HatboxError> {
    let bytes = read_bounded(path)?;
    let src = std::str::from_utf8(&bytes).map_err(|e| {
        let at = e.valid_up_to();
        let (line, col) = line_col(std::str::from_utf8(&bytes[..at]).unwrap_or(""), at);
        HatboxError::input(
            path,
            format!("line {line}, column {col} (byte {at})"),
            format!(
                "byte 0x{:02x} is not UTF-8; a suite file is UTF-8 text",
                bytes[at]
            ),
        )
    })?;
    // A byte-order mark is legal UTF-8 that TOML does not expect; editors on Windows write it.
    parse_str(src.strip_prefix('\u{feff}').unwrap_or(src), path)
}

/// The largest suite file read: far past any hand-written suite (ten thousand checks take
/// about 1 MiB), and it bounds the memory a wrong path (a disk image, say) can take.
pub const MAX_SUITE_BYTES: u64 = 64 << 20;

fn read_bounded(path: &Path) -> Result<Vec<u8>, HatboxError> {
    use std::io::Read;
    let io = |error| HatboxError::Io {
        file: path.to_path_buf(),
        error,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_SUITE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SUITE_BYTES {
        return Err(HatboxError::input(
            path,
            format!("byte {MAX_SUITE_BYTES}"),
            format!("a suite file is at most {MAX_SUITE_BYTES} bytes"),
        ));
    }
    Ok(bytes)
}

/// Validates suite text; `file` names it in errors.
pub fn parse_str(src: &str, file: &Path) -> Result<Suite, HatboxError> {
    let at = Source {
        src,
        file,
        line_starts: line_starts(src),
    };
    let raw: RawSuite = toml::from_str(src).map_err(|e| at.toml_error(&e))?;
    at.suite(raw)
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Byte offsets at which each line starts, so that a place is found by binary search: a suite
/// of thousands of checks names each check's line, and a scan from the start for each would be
/// quadratic in the file's length.
fn line_starts(src: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(src.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

const EXPECTS: [&str; 2] = ["accept", "reject"];
const COMPARE_EXPECTS: [&str; 4] = ["same", "differ", "accept", "reject"];
const PRECISIONS: [&str; 2] = ["f32", "f64"];

mod check_keys;

struct Source<'a> {
    src: &'a str,
    file: &'a Path,
    line_starts: Vec<usize>,
}

impl Source<'_> {
    /// 1-based line and column (in characters) of a byte offset, as [`line_col`].
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.src.len());
        let line = self.line_starts.partition_point(|&s| s <= offset);
        let start = self.line_starts[line - 1];
        let col = self.src.get(start..offset).map_or(0, |l| l.chars().count());
        (line, col + 1)
    }

    fn place(&self, span: &Range<usize>) -> String {
        let (line, col) = self.line_col(span.start);
        format!("line {line}, column {col}")
    }

    fn line(&self, span: &Range<usize>) -> usize {
        self.line_col(span.start).0
    }

    fn err(&self, span: &Range<usize>, message: impl Into<String>) -> HatboxError {
        HatboxError::input(self.file, self.place(span), message)
    }

    fn unknown(&self, what: &'static str, name: &Spanned<String>, valid: &[&str]) -> HatboxError {
        self.err(
            &name.span(),
            HatboxError::unknown_name(what, name.get_ref(), valid).to_string(),
        )
    }

    /// A TOML or serde error at its span; an unknown key also gets the nearest valid key.
    fn toml_error(&self, e: &toml::de::Error) -> HatboxError {
        let mut message = e.message().trim().to_string();
        if let Some(hint) = unknown_field_hint(&message) {
            message.push_str(&hint);
        }
        match e.span() {
            Some(span) => self.err(&span, message),
            None => HatboxError::input(self.file, "whole file", message),
        }
    }

    fn suite(&self, raw: RawSuite) -> Result<Suite, HatboxError> {
        let name = raw.name.get_ref();
        if !is_safe_name(name) {
            return Err(self.err(
                &raw.name.span(),
                format!(
                    "name '{}' is also the report directory: use at most {MAX_NAME_LEN} letters, digits, '.', '_' and '-', starting with a letter or digit",
                    clip(name)
                ),
            ));
        }
        let alpha = match &raw.alpha {
            Some(a) if !(*a.get_ref() > 0.0 && *a.get_ref() < 1.0) => {
                return Err(self.err(
                    &a.span(),
                    format!(
                        "alpha must lie strictly between 0 and 1, got {}",
                        a.get_ref()
                    ),
                ))
            }
            Some(a) => *a.get_ref(),
            None => 1e-3,
        };
        if raw.checks.is_empty() {
            return Err(self.err(
                &raw.name.span(),
                "the suite has no [[check]]: a gate with nothing to test would pass on no evidence",
            ));
        }
        let mut checks = Vec::with_capacity(raw.checks.len());
        for c in &raw.checks {
            checks.push(self.check(c)?);
        }
        self.assign_ids(&raw.checks, &mut checks)?;
        let ids: Vec<&str> = checks.iter().map(|c| c.id.as_str()).collect();
        let mut claims = Vec::with_capacity(raw.claims.len());
        let mut seen = BTreeSet::new();
        for c in &raw.claims {
            let claim = self.claim(c, &ids)?;
            if !seen.insert(claim.id.clone()) {
                return Err(self.err(&c.id.span(), format!("claim {} is given twice", claim.id)));
            }
            claims.push(claim);
        }
        Ok(Suite {
            file: self.file.to_path_buf(),
            name: name.clone(),
            description: raw.description,
            seed: raw.seed.map_or(1, |s| *s.get_ref()),
            alpha,
            checks,
            claims,
        })
    }

    /// Explicit ids must be unique; the others are derived (see [`CheckSpec::id`]).
    fn assign_ids(&self, raw: &[RawCheck], checks: &mut [CheckSpec]) -> Result<(), HatboxError> {
        let mut taken = BTreeSet::new();
        for (r, c) in raw.iter().zip(checks.iter()) {
            if let Some(id) = &r.id {
                if !taken.insert(c.id.clone()) {
                    return Err(self.err(&id.span(), format!("check id '{}' is used twice", c.id)));
                }
            }
        }
        for kind in Kind::ALL {
            let of_kind = checks.iter().filter(|c| c.kind == kind).count();
            let mut position = 0;
            for i in 0..raw.len() {
                if checks[i].kind != kind {
                    continue;
                }
                position += 1;
                if raw[i].id.is_some() {
                    continue;
                }
                let id = if of_kind == 1 {
                    kind.name().to_string()
                } else {
                    format!("{}-{position}", kind.name())
                };
                if !taken.insert(id.clone()) {
                    return Err(self.err(
                        &raw[i].kind.span(),
                        format!("this check's derived id '{id}' is already used: give it an `id`"),
                    ));
                }
                checks[i].id = id;
            }
        }
        Ok(())
    }

    fn check(&self, raw: &RawCheck) -> Result<CheckSpec, HatboxError> {
        let kind = Kind::from_name(raw.kind.get_ref())
            .ok_or_else(|| self.unknown("check kind", &raw.kind, &Kind::NAMES))?;
        let id = self.check_id(raw)?;
        let samplers = self.samplers(kind, raw)?;
        let maps = self.names("map", &raw.maps, &crate::maps::names())?;
        let scenes = self.scenes(raw)?;
        let envmap = self.envmap_options(kind, raw)?;
        self.subjects_fit_kind(kind, raw)?;
        let precision = self.precisions(raw)?;
        let tests = self.tests(kind, raw)?;
        let expect = self.expect(kind, raw)?;
        let pair = super::compare_pair::pair(kind, raw, |span, m| self.err(span, m))?;
        self.no_params_for(kind, raw)?;
        let params = self.params(raw.params.as_ref())?;
        self.needed_params_present(raw, &params)?;
        Ok(CheckSpec {
            id,
            kind,
            description: raw.description.clone(),
            samplers,
            maps,
            scenes,
            precision,
            tests,
            samples: raw
                .samples
                .as_ref()
                .map_or(kind.default_samples(), |b| b.get_ref().0),
            params,
            expect,
            envmap,
            pair,
            line: self.line(&raw.kind.span()),
            key_lines: self.key_lines(raw),
        })
    }

    fn names(
        &self,
        what: &'static str,
        given: &[Spanned<String>],
        valid: &[&str],
    ) -> Result<Vec<String>, HatboxError> {
        let mut out: Vec<String> = Vec::with_capacity(given.len());
        for n in given {
            if !valid.contains(&n.get_ref().as_str()) {
                return Err(self.unknown(what, n, valid));
            }
            if out.contains(n.get_ref()) {
                return Err(self.err(
                    &n.span(),
                    format!("{what} '{}' is listed twice", n.get_ref()),
                ));
            }
            out.push(n.get_ref().clone());
        }
        Ok(out)
    }

    fn samplers(&self, _kind: Kind, raw: &RawCheck) -> Result<Vec<String>, HatboxError> {
        self.names("sampler", &raw.samplers, &crate::samplers::names())
    }

    /// Which subject lists each kind takes, and which it needs.
    fn subjects_fit_kind(&self, kind: Kind, raw: &RawCheck) -> Result<(), HatboxError> {
        let lists: [(&str, &[Spanned<String>]); 3] = [
            ("samplers", &raw.samplers),
            ("maps", &raw.maps),
            ("scenes", &raw.scenes),
        ];
        let (takes, needs): (&[&str], &str) = match kind {
            Kind::Uniformity | Kind::Timing | Kind::Density => (&["samplers"], "samplers"),
            Kind::Jacobian => (&["maps"], "maps"),
            Kind::Precision => (&["samplers", "maps"], "samplers or maps"),
            Kind::Envmap => (&["scenes", "maps"], "scenes"),
            Kind::Compare => (&[], "a and b"),
        };
        for (key, list) in lists {
            if !takes.contains(&key) {
                if let Some(first) = list.first() {
                    return Err(self.err(
                        &first.span(),
                        format!(
                            "a {} check takes {}, not {key}",
                            kind.name(),
                            if takes.is_empty() {
                                needs.to_string()
                            } else {
                                takes.join(" and ")
                            }
                        ),
                    ));
                }
            }
        }
        let has = match kind {
            Kind::Uniformity | Kind::Timing | Kind::Density => !raw.samplers.is_empty(),
            Kind::Jacobian => !raw.maps.is_empty(),
            Kind::Precision => !raw.samplers.is_empty() || !raw.maps.is_empty(),
            Kind::Envmap => !raw.scenes.is_empty(),
            Kind::Compare => raw.a.is_some() && raw.b.is_some(),
        };
        if !has {
            return Err(self.err(
                &raw.kind.span(),
                format!("a {} check needs a non-empty list of {needs}", kind.name()),
            ));
        }
        Ok(())
    }

    /// The envmap-only keys `size = "WxH"` (each side 1 to 16384, at most 2^26 texels) and
    /// `method = "binary-search" | "alias"`.
    fn envmap_options(&self, kind: Kind, raw: &RawCheck) -> Result<EnvmapOptions, HatboxError> {
        let mut o = EnvmapOptions::default();
        for key in [&raw.size, &raw.method].into_iter().flatten() {
            if kind != Kind::Envmap {
                return Err(self.err(
                    &key.span(),
                    format!(
                        "`size` and `method` are keys of envmap checks, not of a {} check",
                        kind.name()
                    ),
                ));
            }
        }
        if let Some(s) = &raw.size {
            let bad = || {
                self.err(
                    &s.span(),
                    format!(
                        "size must be \"WxH\" with W and H from 1 to 16384 and at most 2^26 texels, got '{}'",
                        s.get_ref()
                    ),
                )
            };
            let (w, h) = s.get_ref().split_once('x').ok_or_else(bad)?;
            let (w, h) = match (w.parse::<usize>(), h.parse::<usize>()) {
                (Ok(w), Ok(h)) if (1..=16384).contains(&w) && (1..=16384).contains(&h) => (w, h),
                _ => return Err(bad()),
            };
            if w * h > 1 << 26 {
                return Err(bad());
            }
            o.size = Some((w, h));
        }
        if let Some(m) = &raw.method {
            o.method = match m.get_ref().as_str() {
                "binary-search" => crate::envmap::SamplingMethod::BinarySearch,
                "alias" => crate::envmap::SamplingMethod::Alias,
                _ => return Err(self.unknown("table method", m, &["binary-search", "alias"])),
            };
        }
        Ok(o)
    }

    fn params(&self, raw: Option<&RawParams>) -> Result<SamplerParams, HatboxError> {
        let mut p = SamplerParams::default();
        let Some(raw) = raw else { return Ok(p) };
        for (param, t) in raw.scalars() {
            let v = param
                .validate(*t.get_ref())
                .map_err(|e| self.err(&t.span(), e.to_string()))?;
            p.set(param, Some(v));
        }
        if let Some(a) = &raw.axis {
            let v = a.get_ref();
            // Scaled by the largest component first, so that [1e200, 0, 0] is the x axis
            // rather than an overflow to inf and a zero axis.
            let big = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            if v.len() != 3 || !v.iter().all(|x| x.is_finite()) || big == 0.0 {
                return Err(self.err(
                    &a.span(),
                    format!("axis must be three finite numbers, not all zero, got {v:?}"),
                ));
            }
            let w = [v[0] / big, v[1] / big, v[2] / big];
            let norm = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            p.axis = [w[0] / norm, w[1] / norm, w[2] / norm];
        }
        Ok(p)
    }

    /// Every sampler of the check that needs a parameter (`theta_max` of a cone, a lobe's
    /// `kappa`, `g`, `alpha` or `exponent`, the visible normals' `alpha` and `theta_i`) is
    /// given it.
    fn needed_params_present(
        &self,
        raw: &RawCheck,
        params: &SamplerParams,
    ) -> Result<(), HatboxError> {
        let catalog = crate::samplers::catalog();
        for s in &raw.samplers {
            let needs = catalog
                .iter()
                .find(|e| e.name == s.get_ref())
                .map(|e| e.needs_all())
                .unwrap_or_default();
            if let Some(param) = needs.into_iter().find(|&p| params.get(p).is_none()) {
                return Err(self.err(
                    &s.span(),
                    format!(
                        "sampler '{}' needs params.{} ({})",
                        s.get_ref(),
                        param.name(),
                        param.range()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn claim(&self, raw: &RawClaim, check_ids: &[&str]) -> Result<ClaimSpec, HatboxError> {
        if !super::claims::CLAIM_IDS.contains(&raw.id.get_ref().as_str()) {
            return Err(self.unknown("claim", &raw.id, &super::claims::CLAIM_IDS));
        }
        let mut evidence = Vec::new();
        for e in &raw.evidence {
            if !check_ids.contains(&e.get_ref().as_str()) {
                return Err(self.unknown("check id", e, check_ids));
            }
            evidence.push(e.get_ref().clone());
        }
        Ok(ClaimSpec {
            id: raw.id.get_ref().clone(),
            text: raw.text.clone(),
            evidence,
            line: self.line(&raw.id.span()),
        })
    }
}

/// The longest suite name or check id: both become parts of file names (the report directory,
/// a unit's plot files), which most file systems cap at 255 bytes.
pub const MAX_NAME_LEN: usize = 100;

/// A name as a message quotes it: whole when short, else its start and its length.
fn clip(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        let head: String = s.chars().take(32).collect();
        format!("{head}... ({} characters)", s.chars().count())
    }
}

/// A name that is safe as a file name and as one segment of an id.
pub fn is_safe_name(s: &str) -> bool {
    s.len() <= MAX_NAME_LEN
        && s.chars().next().is_some_and(|c| c.is_ascii_alphanumeric())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
}

/// For serde's "unknown field `x`, expected one of `a`, `b`": the nearest of the listed keys.
fn unknown_field_hint(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `")?;
    let (field, rest) = rest.split_once('`')?;
    let valid: Vec<&str> = rest.split('`').skip(1).step_by(2).collect();
    nearest_name(field, &valid).map(|n| format!(" (did you mean '{n}'?)"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let s = "a = 1\nbb = 2\n";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 6), (2, 1));
        assert_eq!(line_col(s, 9), (2, 4));
    }

    #[test]
    fn unknown_field_hint_finds_the_key() {
        let m = "unknown field `sampels`, expected one of `kind`, `samples`, `tests`";
        assert_eq!(
            unknown_field_hint(m).as_deref(),
            Some(" (did you mean 'samples'?)")
        );
        assert_eq!(unknown_field_hint("missing field `name`"), None);
    }
}
