//! The keys of one `[[check]]` that are read on their own: its id, scenes, precisions, tests,
//! expectation and the lines of the keys the planner may refuse. Each error names the key's
//! own place in the file.

use super::{clip, is_safe_name, Source, COMPARE_EXPECTS, EXPECTS, MAX_NAME_LEN, PRECISIONS};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::results::Expect;
use crate::suite::schema::RawCheck;
use crate::suite::test_spec::TestSpec;
use crate::suite::{KeyLines, Kind};

impl Source<'_> {
    /// The check's `id`, or empty to be derived later; an id must be a safe name.
    pub(super) fn check_id(&self, raw: &RawCheck) -> Result<String, HatboxError> {
        Ok(match &raw.id {
            Some(id) if !is_safe_name(id.get_ref()) => {
                return Err(self.err(
                    &id.span(),
                    format!(
                        "check id '{}' must use at most {MAX_NAME_LEN} letters, digits, '.', '_' and '-', starting with a letter or digit",
                        clip(id.get_ref())
                    ),
                ))
            }
            Some(id) => id.get_ref().clone(),
            None => String::new(),
        })
    }

    /// The `scenes`, each a known scene or a file that exists, none twice.
    pub(super) fn scenes(&self, raw: &RawCheck) -> Result<Vec<String>, HatboxError> {
        let given: Vec<&str> = raw.scenes.iter().map(|n| n.get_ref().as_str()).collect();
        let valid = crate::suite::kinds::envmap::valid_scene_names(&given)
            .map_err(|(i, m)| self.err(&raw.scenes[i].span(), m))?;
        let valid: Vec<&str> = valid.iter().map(String::as_str).collect();
        self.names("scene", &raw.scenes, &valid)
    }

    /// The `precision` list, none twice; default `[f64]`.
    pub(super) fn precisions(&self, raw: &RawCheck) -> Result<Vec<Precision>, HatboxError> {
        let mut precision = Vec::new();
        for p in &raw.precision {
            let v = match p.get_ref().as_str() {
                "f32" => Precision::F32,
                "f64" => Precision::F64,
                _ => return Err(self.unknown("precision", p, &PRECISIONS)),
            };
            if precision.contains(&v) {
                return Err(self.err(
                    &p.span(),
                    format!("precision {} is listed twice", p.get_ref()),
                ));
            }
            precision.push(v);
        }
        if precision.is_empty() {
            precision.push(Precision::F64);
        }
        Ok(precision)
    }

    /// The `tests`, each one the kind takes, none twice; default the kind's defaults.
    pub(super) fn tests(&self, kind: Kind, raw: &RawCheck) -> Result<Vec<TestSpec>, HatboxError> {
        let mut tests = Vec::new();
        for t in &raw.tests {
            let spec = TestSpec::parse(kind, t.get_ref()).map_err(|m| self.err(&t.span(), m))?;
            if tests.contains(&spec) {
                return Err(self.err(&t.span(), format!("test '{}' is listed twice", t.get_ref())));
            }
            tests.push(spec);
        }
        if tests.is_empty() {
            tests = TestSpec::defaults(kind);
        }
        Ok(tests)
    }

    /// `expect`: `accept` (the default) or `reject`, and for a compare check also `same` or
    /// `differ`.
    pub(super) fn expect(&self, kind: Kind, raw: &RawCheck) -> Result<Expect, HatboxError> {
        Ok(match &raw.expect {
            None => Expect::Accept,
            Some(e) => match (e.get_ref().as_str(), kind) {
                ("accept", _) | ("same", Kind::Compare) => Expect::Accept,
                ("reject", _) | ("differ", Kind::Compare) => Expect::Reject,
                (_, Kind::Compare) => return Err(self.unknown("expectation", e, &COMPARE_EXPECTS)),
                _ => return Err(self.unknown("expectation", e, &EXPECTS)),
            },
        })
    }

    /// Refuses `params` on a jacobian or envmap check, whose subjects take none.
    pub(super) fn no_params_for(&self, kind: Kind, raw: &RawCheck) -> Result<(), HatboxError> {
        if let (Kind::Jacobian | Kind::Envmap, Some(p)) = (kind, &raw.params) {
            let span = p.first_span();
            return Err(self.err(
                &span.unwrap_or_else(|| raw.kind.span()),
                format!(
                    "a {} check takes no params (theta_max, kappa, g, alpha, exponent, theta_i and axis are sampler parameters of uniformity, timing and precision checks)",
                    kind.name()
                ),
            ));
        }
        Ok(())
    }

    /// The lines of `samples`, `params` and `expect`, for the planner's messages.
    pub(super) fn key_lines(&self, raw: &RawCheck) -> KeyLines {
        KeyLines {
            samples: raw.samples.as_ref().map(|b| self.line(&b.span())),
            params: raw
                .params
                .as_ref()
                .and_then(|p| p.first_span())
                .map(|s| self.line(&s)),
            expect: raw.expect.as_ref().map(|e| self.line(&e.span())),
        }
    }
}
