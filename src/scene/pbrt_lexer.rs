//! Tokens of pbrt-v4's scene format (<https://pbrt.org/fileformat-v4>): identifiers
//! (directives, `true`/`false` outside quotes), numbers, double-quoted strings with `\`
//! escapes, `[` and `]`; `#` starts a comment to the end of the line. Every token keeps its
//! line and column.

use super::Source;
use crate::error::HatboxError;
use std::path::Path;

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind {
    /// A bare word: a directive name (`WorldBegin`), or `true` / `false`.
    Word(String),
    /// A number.
    Number(f64),
    /// A quoted string, escapes resolved.
    Str(String),
    /// `[`.
    Open,
    /// `]`.
    Close,
}

/// A token and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl Token {
    /// The token's place in `file`.
    pub fn source(&self, file: &Path) -> Source {
        Source {
            file: file.to_path_buf(),
            line: self.line,
            column: self.column,
        }
    }

    /// How the token reads in a message.
    pub fn describe(&self) -> String {
        match &self.kind {
            TokenKind::Word(w) => format!("'{w}'"),
            TokenKind::Number(x) => format!("the number {x}"),
            TokenKind::Str(s) => format!("the string \"{s}\""),
            TokenKind::Open => "'['".into(),
            TokenKind::Close => "']'".into(),
        }
    }
}

/// Splits `src` (the text of `file`) into tokens; an unterminated string, a bad escape or a
/// character that starts no token is an error at its line and column.
pub fn tokenize(src: &str, file: &Path) -> Result<Vec<Token>, HatboxError> {
    let mut out = Vec::new();
    let mut chars = src.char_indices().peekable();
    let (mut line, mut column) = (1usize, 1usize);
    let at = |line, column| Source {
        file: file.to_path_buf(),
        line,
        column,
    };
    while let Some(&(start, c)) = chars.peek() {
        let (l0, c0) = (line, column);
        if c.is_whitespace() {
            step(&mut line, &mut column, c);
            chars.next();
            continue;
        }
        if c == '#' {
            while let Some(&(_, ch)) = chars.peek() {
                if ch == '\n' {
                    break;
                }
                step(&mut line, &mut column, ch);
                chars.next();
            }
            continue;
        }
        let kind = match c {
            '[' | ']' => {
                step(&mut line, &mut column, c);
                chars.next();
                if c == '[' {
                    TokenKind::Open
                } else {
                    TokenKind::Close
                }
            }
            '"' => {
                step(&mut line, &mut column, c);
                chars.next();
                let mut s = String::new();
                loop {
                    let Some((_, ch)) = chars.next() else {
                        return Err(at(l0, c0).error("this string is not closed (expected '\"')"));
                    };
                    if ch == '\n' {
                        return Err(at(l0, c0).error(
                            "this string runs to the end of its line (expected a closing '\"')",
                        ));
                    }
                    step(&mut line, &mut column, ch);
                    match ch {
                        '"' => break,
                        '\\' => {
                            let (el, ec) = (line, column);
                            let Some((_, e)) = chars.next() else {
                                return Err(at(l0, c0).error("this string is not closed"));
                            };
                            step(&mut line, &mut column, e);
                            s.push(match e {
                                'n' => '\n',
                                't' => '\t',
                                'b' => '\u{8}',
                                'f' => '\u{c}',
                                'r' => '\r',
                                '\\' | '"' | '\'' => e,
                                _ => {
                                    return Err(at(el, ec - 1).error(format!(
                                        "unknown escape '\\{e}' (expected one of \\n \\t \\b \\f \\r \\\\ \\\" \\')"
                                    )))
                                }
                            });
                        }
                        _ => s.push(ch),
                    }
                }
                TokenKind::Str(s)
            }
            _ if c.is_ascii_digit() || matches!(c, '-' | '+' | '.') => {
                let mut end = start;
                while let Some(&(i, ch)) = chars.peek() {
                    if ch.is_ascii_alphanumeric() || matches!(ch, '-' | '+' | '.') {
                        end = i + ch.len_utf8();
                        step(&mut line, &mut column, ch);
                        chars.next();
                    } else {
                        break;
                    }
                }
                let text = &src[start..end];
                match text.parse::<f64>() {
                    Ok(x) if x.is_finite() => TokenKind::Number(x),
                    _ => {
                        return Err(at(l0, c0).error(format!(
                            "'{text}' is not a finite number"
                        )))
                    }
                }
            }
            _ if c.is_alphabetic() || c == '_' => {
                let mut end = start;
                while let Some(&(i, ch)) = chars.peek() {
                    if ch.is_alphanumeric() || ch == '_' {
                        end = i + ch.len_utf8();
                        step(&mut line, &mut column, ch);
                        chars.next();
                    } else {
                        break;
                    }
                }
                TokenKind::Word(src[start..end].to_string())
            }
            _ => {
                return Err(at(l0, c0).error(format!(
                    "unexpected character '{c}' (expected a directive, a number, a quoted string, '[' or ']')"
                )))
            }
        };
        out.push(Token {
            kind,
            line: l0,
            column: c0,
        });
    }
    Ok(out)
}

/// Moves the place past `ch`.
fn step(line: &mut usize, column: &mut usize, ch: char) {
    if ch == '\n' {
        *line += 1;
        *column = 1;
    } else {
        *column += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_carry_their_line_and_column() {
        let t = tokenize(
            "Shape \"sphere\" # a comment\n  \"float radius\" [ 0.5 ]\n",
            Path::new("a.pbrt"),
        )
        .unwrap();
        let kinds: Vec<_> = t
            .iter()
            .map(|t| (t.kind.clone(), t.line, t.column))
            .collect();
        assert_eq!(kinds[0], (TokenKind::Word("Shape".into()), 1, 1));
        assert_eq!(kinds[1], (TokenKind::Str("sphere".into()), 1, 7));
        assert_eq!(kinds[2], (TokenKind::Str("float radius".into()), 2, 3));
        assert_eq!(kinds[3], (TokenKind::Open, 2, 18));
        assert_eq!(kinds[4], (TokenKind::Number(0.5), 2, 20));
        assert_eq!(kinds[5], (TokenKind::Close, 2, 24));
    }

    #[test]
    fn an_open_string_is_an_error_at_its_start() {
        let e = tokenize("Shape\n  \"sphere", Path::new("a.pbrt")).unwrap_err();
        assert!(
            e.to_string().starts_with("a.pbrt: line 2, column 3:"),
            "{e}"
        );
        let e = tokenize("Scale 1 2 3x", Path::new("a.pbrt")).unwrap_err();
        assert!(e.to_string().contains("line 1, column 11"), "{e}");
    }
}
