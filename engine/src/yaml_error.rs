//! YAML deserialiser errors as located diagnostics: the message in the engine's words, with
//! the closest known name after an unknown one, placed on the key or bracket to fix. Shared by
//! the model-file reader and the analysis configuration reader.

use std::sync::Arc;

use crate::diag::{Diagnostic, Error, Location, SourceFile, Span};

/// Turn a deserialiser error into a diagnostic at its location.
pub(crate) fn yaml_error(src: &Arc<SourceFile>, e: &serde_saphyr::Error) -> Error {
    use serde_saphyr::Error as E;
    let inner = e.without_snippet();
    let msg = match inner {
        E::Message { msg, .. } | E::HookError { msg, .. } => msg.clone(),
        E::Eof { .. } => "unexpected end of file".to_string(),
        E::Unexpected { expected, .. } => match *expected {
            "sequence start" => "wrong type: expected a list [...]".to_string(),
            "mapping start" => "wrong type: expected a mapping {...}".to_string(),
            other => format!("expected {other}"),
        },
        E::ContainerEndMismatch { .. } => "list or mapping ends without a start".to_string(),
        E::UnknownAnchor { .. } => "alias refers to an unknown anchor".to_string(),
        E::QuotingRequired { value, .. } => format!("the value '{value}' must be quoted"),
        other => other.to_string(),
    };
    let msg = tidy_serde_message(&msg);
    let loc = match inner.location() {
        Some(l) if l.line() > 0 => {
            let line = l.line() as usize;
            let col = l.column() as usize;
            let mut start = src.offset_of(line, col);
            let mut len = 1;
            // a flow list or mapping left open reads the next lines into it, and the parser
            // stops on one of them: the bracket is what to fix
            if let Some((b, bracket)) = unclosed_bracket(&src.text, start) {
                return Error::input(
                    Location::span(src, Span::new(b, b + 1)),
                    format!(
                        "unclosed bracket '{bracket}' (line {line} is read as part of it: {msg})"
                    ),
                );
            }
            // serde-saphyr places unknown-field errors at the start of the mapping: point at
            // the offending key instead
            if let Some(key) = msg
                .strip_prefix("unknown field '")
                .and_then(|r| r.split('\'').next())
                && let Some(k) = find_key(&src.text[start..], key)
            {
                start += k;
                len = key.len();
            }
            Location::span(src, Span::new(start, start + len))
        }
        _ => Location::file(&src.path),
    };
    Error::Input(Box::new(Diagnostic::new(loc, msg)))
}

/// The innermost flow bracket (`[` or `{`) still open at byte `upto`, when it was opened on
/// an earlier line and the line of `upto` starts with a block mapping key (`key:`) indented
/// no deeper than the bracket's line: a bracket left unclosed, with the next lines read into
/// it. Brackets and quotes count only where a value starts (after `:`, `-`, `,`, a bracket or
/// at the start of a line), so that `a[1]` or `don't` inside plain text do not.
fn unclosed_bracket(text: &str, upto: usize) -> Option<(usize, char)> {
    let upto = upto.min(text.len());
    let mut stack: Vec<(usize, char)> = Vec::new();
    let mut quote: Option<char> = None;
    let mut value_start = true;
    let mut chars = text[..upto].char_indices();
    while let Some((i, c)) = chars.next() {
        if let Some(q) = quote {
            if q == '"' && c == '\\' {
                chars.next();
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '#' => {
                // a comment runs to the end of the line
                for (_, c) in chars.by_ref() {
                    if c == '\n' {
                        break;
                    }
                }
                value_start = true;
            }
            '"' | '\'' if value_start => quote = Some(c),
            '[' | '{' if value_start => stack.push((i, c)),
            ']' | '}' if !stack.is_empty() => {
                stack.pop();
                value_start = false;
            }
            '\n' | ':' | '-' | ',' => value_start = true,
            c if c.is_whitespace() => {}
            _ => value_start = false,
        }
    }
    let &(b, bracket) = stack.last()?;
    let line_start = |at: usize| text[..at].rfind('\n').map_or(0, |i| i + 1);
    let (bl, el) = (line_start(b), line_start(upto));
    if bl == el {
        return None;
    }
    let indent = |from: usize| text[from..].len() - text[from..].trim_start_matches(' ').len();
    let line = text[el..].trim_start_matches(' ');
    let key_len = line
        .find(|c: char| !(c.is_alphanumeric() || matches!(c, '_' | '.' | '-')))
        .unwrap_or(line.len());
    let is_key = key_len > 0 && line[key_len..].trim_start().starts_with(':');
    (is_key && indent(el) <= indent(bl)).then_some((b, bracket))
}

/// Offset of the first `key:` (a mapping key, not a substring of another word) in `text`.
fn find_key(text: &str, key: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = text[from..].find(key) {
        let at = from + i;
        let before_ok = at == 0
            || text[..at]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_whitespace() || c == '{' || c == ',' || c == '-');
        let after = text[at + key.len()..].trim_start_matches([' ', '\t']);
        if before_ok && after.starts_with(':') {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}

/// Make serde's wording read like the rest of our messages, with the closest known name
/// after an unknown field or variant.
pub(crate) fn tidy_serde_message(m: &str) -> String {
    let tidy = tidy_words(m);
    let unknown = ["unknown field '", "unknown variant '"]
        .iter()
        .find_map(|p| tidy.strip_prefix(p))
        .and_then(|r| r.split_once('\''));
    match unknown {
        Some((name, rest)) => {
            let known: Vec<&str> = rest
                .split_once("expected ")
                .map_or("", |(_, k)| k)
                .trim_start_matches("one of ")
                .split([','])
                .flat_map(|k| k.split(" or "))
                .map(|k| k.trim().trim_matches('\''))
                .filter(|k| !k.is_empty())
                .collect();
            match crate::diag::closest(name, &known) {
                Some(k) if k != name => format!("{tidy}; did you mean '{k}'?"),
                _ => tidy,
            }
        }
        None => tidy,
    }
}

fn tidy_words(m: &str) -> String {
    // a scalar the deserialiser could not read as the number type it wanted
    match m.strip_prefix("invalid ") {
        Some("u8" | "u16" | "u32" | "u64" | "u128" | "usize") => {
            return "wrong type: expected a whole number of at least 0".to_string();
        }
        Some("i8" | "i16" | "i32" | "i64" | "i128" | "isize") => {
            return "wrong type: expected a whole number".to_string();
        }
        Some("f32" | "f64") => return "wrong type: expected a number".to_string(),
        _ => {}
    }
    m.replace('`', "'")
        .replace("invalid type: ", "wrong type: ")
        .replace("expected usize", "expected a whole number of at least 0")
        .replace("expected f64", "expected a number")
        .replace("struct RawModel", "a model")
        .replace("struct RawBody", "a body")
        .replace("struct RawElement", "an element")
        .replace("struct RawOutput", "an output")
        .replace("struct RawSimulation", "simulation settings")
        .replace("struct RawTemplate", "a template")
        .replace("struct RawInstance", "an instance")
        .replace("struct RawFrame", "a frame")
        .replace("struct RawTrack", "a track")
        .replace("struct AnalysisConfig", "an analysis section")
}
