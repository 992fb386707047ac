//! The one error vocabulary of the engine.
//!
//! Every user-facing failure is an [`Error`]: bad input ([`Error::Input`], a [`Diagnostic`]
//! pointing at `file:line:col`, exit code 2), numerical trouble during a run
//! ([`Error::Numerical`], exit code 3) and I/O failures ([`Error::Io`], exit code 1).
//! Nothing here knows about mechanics; modules build diagnostics from spans or line numbers.

use std::fmt;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A byte range in a source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Self {
        Self { start, end }
    }
    /// Shift a span found inside a sub-string that starts at `offset` of the parent text.
    pub fn offset(self, offset: usize) -> Self {
        Self::new(self.start + offset, self.end + offset)
    }
}

/// A source file held in memory so that spans can be turned into line and column numbers
/// and rendered with a snippet.
#[derive(Debug)]
pub struct SourceFile {
    pub path: PathBuf,
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceFile {
    pub fn new(path: impl Into<PathBuf>, text: String) -> Arc<Self> {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Arc::new(Self {
            path: path.into(),
            text,
            line_starts,
        })
    }

    /// Read a file; a missing file is an input error naming the path, text that is not
    /// UTF-8 one naming the line and column of the first bad byte ([`read_text`]).
    pub fn read(path: &Path) -> Result<Arc<Self>, Error> {
        Ok(Self::new(path, read_text(path)?))
    }

    /// One-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = char_floor(&self.text, offset);
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        let col = self.text[start..offset].chars().count() + 1;
        (line + 1, col)
    }

    /// Byte offset of a one-based line and column.
    pub fn offset_of(&self, line: usize, col: usize) -> usize {
        let Some(&start) = self.line_starts.get(line.saturating_sub(1)) else {
            return self.text.len();
        };
        let rest = &self.text[start..];
        rest.char_indices()
            .nth(col.saturating_sub(1))
            .map_or(self.text.len(), |(i, _)| start + i)
    }
}

/// Read a text file. A file that cannot be read is an input error naming the path; bytes that
/// are not UTF-8 are one at the line and column of the first bad byte (columns count the
/// characters before it).
pub fn read_text(path: &Path) -> Result<String, Error> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::input(Location::file(path), format!("cannot read file: {e}")))?;
    String::from_utf8(bytes)
        .map(|text| match text.strip_prefix(BOM) {
            // a byte-order mark is no text: columns on the first line count without it
            Some(rest) => rest.to_string(),
            None => text,
        })
        .map_err(|e| not_utf8(path, e.as_bytes(), e.utf8_error().valid_up_to()))
}

/// The byte-order mark some editors write at the start of a UTF-8 file.
const BOM: char = '\u{feff}';

/// The error for bytes that are not UTF-8 from byte `good` on.
fn not_utf8(path: &Path, bytes: &[u8], good: usize) -> Error {
    // the valid prefix is UTF-8 by construction
    let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or_default();
    let prefix = prefix.strip_prefix(BOM).unwrap_or(prefix);
    let line_start = prefix.rfind('\n').map_or(0, |i| i + 1);
    let line = prefix.matches('\n').count() + 1;
    let col = prefix[line_start..].chars().count() + 1;
    Error::input(
        Location::line_col(path, line, col),
        format!(
            "the file is not UTF-8 text (byte 0x{:02x} at offset {good}); save it as UTF-8",
            bytes[good]
        ),
    )
}

/// The largest character boundary of `text` at or below `offset` (clamped to its length).
fn char_floor(text: &str, offset: usize) -> usize {
    let mut i = offset.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Where a diagnostic points.
#[derive(Debug, Clone, Default)]
pub enum Location {
    /// A span inside a source file kept in memory (model files).
    Span { source: Arc<SourceFile>, span: Span },
    /// A line (and optionally column) of a data file that is not kept (CSV tables, profiles).
    Line {
        path: PathBuf,
        line: usize,
        col: Option<usize>,
    },
    /// A whole file.
    File(PathBuf),
    /// No file: command-line arguments and the like.
    #[default]
    None,
}

impl Location {
    pub fn span(source: &Arc<SourceFile>, span: Span) -> Self {
        Self::Span {
            source: Arc::clone(source),
            span,
        }
    }
    pub fn line(path: impl Into<PathBuf>, line: usize) -> Self {
        Self::Line {
            path: path.into(),
            line,
            col: None,
        }
    }
    pub fn line_col(path: impl Into<PathBuf>, line: usize, col: usize) -> Self {
        Self::Line {
            path: path.into(),
            line,
            col: Some(col),
        }
    }
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Self::File(path.into())
    }

    /// Where `word` is written as a value inside this span (a list item or the value of a key,
    /// quoted or not: `[a, word]`, `key: word`, `"key": "word"`), else its first occurrence as a
    /// whole word; the span itself when it holds neither.
    pub fn narrowed_to(&self, word: &str) -> Location {
        let Location::Span { source, span } = self else {
            return self.clone();
        };
        let text = &source.text;
        let (start, end) = (char_floor(text, span.start), char_floor(text, span.end));
        let name_char = |c: char| c.is_alphanumeric() || matches!(c, '_' | '.' | '-');
        let mut first_word = None;
        let mut from = start;
        while !word.is_empty()
            && let Some(i) = text[from..end.max(from)].find(word)
        {
            let at = from + i;
            let after = at + word.len();
            let bounded = !text[..at].chars().next_back().is_some_and(name_char)
                && !text[after..].chars().next().is_some_and(name_char);
            if bounded {
                // a value: after `[`, `,` or `:` and before `,`, `]`, `}` or the end of the line
                let before = text[..at].trim_end_matches(['"', '\'']).trim_end();
                let rest = text[after..].trim_start_matches(['"', '\'']);
                let rest = rest.trim_start_matches([' ', '\t']);
                if before.ends_with(['[', ',', ':'])
                    && (rest.is_empty() || rest.starts_with([',', ']', '}', '\n', '\r', '#']))
                {
                    return Location::span(source, Span::new(at, after));
                }
                first_word.get_or_insert(Span::new(at, after));
            }
            from = after;
        }
        first_word.map_or_else(|| self.clone(), |s| Location::span(source, s))
    }

    /// `file:line:col` (or as much of it as is known), for messages.
    pub fn prefix(&self) -> Option<String> {
        match self {
            Location::Span { source, span } => {
                let (l, c) = source.line_col(span.start);
                Some(format!("{}:{l}:{c}", source.path.display()))
            }
            Location::Line {
                path,
                line,
                col: Some(c),
            } => Some(format!("{}:{line}:{c}", path.display())),
            Location::Line {
                path,
                line,
                col: None,
            } => Some(format!("{}:{line}:1", path.display())),
            Location::File(p) => Some(p.display().to_string()),
            Location::None => None,
        }
    }
}

/// A message about bad input, pointing at its source.
#[derive(Debug, Clone)]
pub struct Diagnostic {
    pub location: Location,
    pub message: String,
    /// An optional hint on how to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    pub fn new(location: Location, message: impl Into<String>) -> Self {
        Self {
            location,
            message: message.into(),
            help: None,
        }
    }
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The plain one-line form `file:line:col: message`.
    pub fn one_line(&self) -> String {
        match self.location.prefix() {
            Some(p) => format!("{p}: {}", self.message),
            None => self.message.clone(),
        }
    }

    /// The message with a source snippet and a caret under the offending text, for terminals.
    pub fn render(&self) -> String {
        let mut out = self.one_line();
        if let Location::Span { source, span } = &self.location {
            let (line, col) = source.line_col(span.start);
            if let Some(text) = source.text.lines().nth(line - 1) {
                // spans from parsers may end inside a multi-byte character or before they start
                let start = char_floor(&source.text, span.start);
                let end = char_floor(&source.text, span.end).max(start);
                let width = source.text[start..end]
                    .lines()
                    .next()
                    .map_or(1, |s| s.chars().count().max(1));
                let gutter = line.to_string().len();
                let _ = write!(
                    out,
                    "\n{:gutter$} |\n{line} | {text}\n{:gutter$} | {}{}",
                    "",
                    "",
                    " ".repeat(col - 1),
                    "^".repeat(width.min(text.chars().count().saturating_sub(col - 1).max(1)))
                );
            }
        }
        if let Some(h) = &self.help {
            let _ = write!(out, "\nhelp: {h}");
        }
        out
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.one_line())
    }
}

/// Every failure the engine reports to a user.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a model file, data file or argument. Exit code 2.
    #[error("{0}")]
    Input(Box<Diagnostic>),
    /// Numerical trouble during a run (NaN, step-size collapse, derailment). Exit code 3.
    #[error("{0}")]
    Numerical(String),
    /// The run was stopped by a signal (Ctrl-C, SIGTERM); what it wrote is kept. Exit code 130,
    /// as a shell reports a command ended by Ctrl-C.
    #[error("{0}")]
    Interrupted(String),
    /// Reading or writing files failed. Exit code 1.
    #[error("{context}: {source}")]
    Io {
        context: String,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    pub fn input(location: Location, message: impl Into<String>) -> Self {
        Error::Input(Box::new(Diagnostic::new(location, message)))
    }
    pub fn io(context: impl Into<String>, source: std::io::Error) -> Self {
        Error::Io {
            context: context.into(),
            source,
        }
    }
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => 2,
            Error::Numerical(_) => 3,
            Error::Interrupted(_) => 130,
            Error::Io { .. } => 1,
        }
    }
    /// The message as shown on a terminal (with a snippet for model-file errors).
    pub fn render(&self) -> String {
        match self {
            Error::Input(d) => d.render(),
            other => other.to_string(),
        }
    }
}

impl From<Diagnostic> for Error {
    fn from(d: Diagnostic) -> Self {
        Error::Input(Box::new(d))
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The known name closest to `name` by edit distance, if close enough to be a typo.
pub use grammar::spelling::closest;

/// A number as a message quotes it: as written for ordinary magnitudes, in exponent form for
/// huge or tiny ones (`1e308` rather than 309 digits).
pub fn fmt_value(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_of_offsets() {
        let src = SourceFile::new("m.yaml", "ab\ncd\n\nxé z".to_string());
        assert_eq!(src.line_col(0), (1, 1));
        assert_eq!(src.line_col(3), (2, 1));
        assert_eq!(src.line_col(4), (2, 2));
        assert_eq!(src.line_col(7), (4, 1));
        // column counts characters, not bytes
        let z = src.text.find('z').unwrap();
        assert_eq!(src.line_col(z), (4, 4));
        assert_eq!(src.offset_of(4, 4), z);
    }

    #[test]
    fn one_line_form_names_file_line_col() {
        let src = SourceFile::new("models/x.yaml", "a: 1\nmass: -3\n".to_string());
        let d = Diagnostic::new(
            Location::span(&src, Span::new(11, 13)),
            "mass must be positive",
        );
        assert_eq!(d.one_line(), "models/x.yaml:2:7: mass must be positive");
        let r = d.render();
        assert!(r.contains("2 | mass: -3"), "{r}");
        assert!(r.contains("^^"), "{r}");
    }

    #[test]
    fn text_that_is_not_utf8_is_located_at_its_first_bad_byte() {
        let dir = std::env::temp_dir().join(format!("diag-utf8-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("m.yaml");
        std::fs::write(&p, b"name: x\nk: 2 \xc3\x97 1\xe9 # latin-1\n").unwrap();
        let e = read_text(&p).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("m.yaml:2:9: the file is not UTF-8 text (byte 0xe9"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        std::fs::write(&p, "name: é\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "name: é\n");
        // a byte-order mark is left out of the text and of the columns
        std::fs::write(&p, "\u{feff}name: é\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "name: é\n");
        std::fs::write(&p, b"\xef\xbb\xbfk: \xe9\n").unwrap();
        assert!(
            read_text(&p)
                .unwrap_err()
                .to_string()
                .contains("m.yaml:1:4: the file is not UTF-8 text (byte 0xe9 at offset 6)")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Every span over text with multi-byte characters (a byte-order mark, `×`, `µ`, `é`),
    /// whatever bytes it starts and ends on, even reversed or past the end, renders without a
    /// panic and with a caret on the right line.
    #[test]
    fn spans_inside_multibyte_characters_render() {
        let text = "\u{feff}name: x\nk: 2 × 10 µm # é\n".to_string();
        let src = SourceFile::new("m.yaml", text.clone());
        let n = text.len();
        for start in 0..=n + 2 {
            for end in [
                0,
                start.saturating_sub(1),
                start,
                start + 1,
                start + 2,
                n,
                n + 5,
            ] {
                let d = Diagnostic::new(Location::span(&src, Span::new(start, end)), "bad");
                let r = d.render();
                assert!(r.starts_with("m.yaml:"), "{r}");
                let (line, _) = src.line_col(start);
                if line <= 2 {
                    assert!(r.contains('^'), "{start}..{end}: {r}");
                }
            }
        }
    }
}
