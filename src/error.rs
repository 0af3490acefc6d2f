//! Errors a user can cause, each naming what was wrong, where, and what was expected.

use std::path::PathBuf;

/// The error every fallible library call returns: its message names the input, the place in
/// it and what was expected (the cli maps it to exit code 2, bad input).
#[derive(Debug, thiserror::Error)]
pub enum HatboxError {
    /// A name (of a sampler, map, target, test, check kind ...) that does not exist.
    #[error("unknown {kind} '{name}'{}; valid: {}", nearest_hint(.nearest), .valid.join(", "))]
    UnknownName {
        /// What kind of thing was named (`"sampler"`, `"map"`, `"format"` ...).
        kind: &'static str,
        /// The name as given.
        name: String,
        /// The valid name closest to it, when one is close enough to be a typo.
        nearest: Option<String>,
        /// Every valid name.
        valid: Vec<String>,
    },
    /// A file whose content is not what was expected, at a stated place (line, byte offset,
    /// key path ...).
    #[error("{}: {place}: {message}", .file.display())]
    Input {
        /// The file (or `-` for standard input).
        file: PathBuf,
        /// Where in it: a line and column, a byte offset, a key path.
        place: String,
        /// What was found and what was expected.
        message: String,
    },
    /// An argument or parameter outside its domain.
    #[error("{0}")]
    Invalid(String),
    /// The file could not be opened or read. (The io error is part of the message, not a
    /// `source`, so that a chain-printing caller does not repeat it.)
    #[error("{}: {error}", .file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
}

fn nearest_hint(nearest: &Option<String>) -> String {
    match nearest {
        Some(n) => format!(" (did you mean '{n}'?)"),
        None => String::new(),
    }
}

impl HatboxError {
    /// An [`HatboxError::UnknownName`] for `name`, with the nearest of `valid` as a hint.
    pub fn unknown_name(kind: &'static str, name: &str, valid: &[&str]) -> HatboxError {
        HatboxError::UnknownName {
            kind,
            name: name.to_string(),
            nearest: nearest_name(name, valid).map(str::to_string),
            valid: valid.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// An [`HatboxError::Input`] error at `place` in `file`.
    pub fn input(
        file: impl Into<PathBuf>,
        place: impl Into<String>,
        message: impl Into<String>,
    ) -> HatboxError {
        HatboxError::Input {
            file: file.into(),
            place: place.into(),
            message: message.into(),
        }
    }
}

/// The valid name closest to `name` (normalized Damerau-Levenshtein similarity, or a shared
/// prefix), if any is close enough to be a plausible typo.
pub fn nearest_name<'a>(name: &str, valid: &[&'a str]) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for &v in valid {
        let mut score = strsim::normalized_damerau_levenshtein(name, v);
        if !name.is_empty() && (v.starts_with(name) || v.contains(name)) {
            score = score.max(0.75);
        }
        if best.is_none_or(|(_, s)| score > s) {
            best = Some((v, score));
        }
    }
    best.filter(|&(_, s)| s >= 0.4).map(|(v, _)| v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_finds_typos() {
        let valid = [
            "equal-area-cylindrical",
            "lat-long",
            "equal-area-octahedral",
        ];
        assert_eq!(
            nearest_name("equal-area-cylindrcal", &valid),
            Some("equal-area-cylindrical")
        );
        assert_eq!(nearest_name("latlong", &valid), Some("lat-long"));
        assert_eq!(
            nearest_name("octahedral", &valid),
            Some("equal-area-octahedral")
        );
        assert_eq!(nearest_name("zzzzzzzzzzzzzzzzzzzzzzzzzzz", &valid), None);
    }
}
