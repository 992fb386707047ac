//! Presenting results: a compact text table grouped by case with a summary line, flat JSON
//! records (one object per check) for machines, and a Markdown summary (`docs/validation.md`).
//!
//! The text table shows, per case, its id, title, source and outcome, then the checks that
//! fail, the known discrepancies, and the one with the smallest margin; with
//! [`TableOptions::all_checks`] every check and the case notes. Nothing here decides pass or
//! fail: that is [`crate::case`]'s and [`crate::known`]'s.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::case::{CaseResult, Check, Tolerance, format_number};
use crate::known::{Known, Status};

/// Counts over a set of results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    pub cases: usize,
    pub cases_failed: usize,
    pub checks: usize,
    /// Checks whose status is FAIL or FIXED.
    pub checks_failed: usize,
    /// Checks outside their tolerance that the known-discrepancy list names.
    pub checks_known: usize,
    /// Cases with at least one KNOWN check and no failure.
    pub cases_known: usize,
    /// Cases that could not be evaluated.
    pub errors: usize,
}

impl Summary {
    pub fn of(results: &[CaseResult]) -> Self {
        let mut s = Self {
            cases: results.len(),
            ..Self::default()
        };
        for r in results {
            s.checks += r.checks.len();
            s.checks_failed += r.failed_checks().count();
            s.checks_known += r.known_checks().count();
            s.cases_failed += usize::from(!r.passed());
            s.cases_known += usize::from(r.passed() && r.known_checks().next().is_some());
            s.errors += usize::from(r.error.is_some());
        }
        s
    }

    /// Everything ran and nothing failed (known discrepancies allowed).
    pub fn passed(&self) -> bool {
        self.cases_failed == 0
    }
}

/// What the text table shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TableOptions {
    /// Every check and every case note, not only failures and the worst margin.
    pub all_checks: bool,
}

/// One printed row.
struct Row {
    quantity: String,
    value: String,
    reference: String,
    tolerance: String,
    unit: String,
    margin: String,
    result: &'static str,
    note: String,
}

fn signed(v: f64) -> String {
    if v.is_nan() {
        "—".to_string()
    } else if v >= 0.0 {
        format!("+{}", format_number(v))
    } else {
        format_number(v)
    }
}

fn row(c: &Check, suffix: &str) -> Row {
    row_with(c, suffix, None)
}

fn row_with(c: &Check, suffix: &str, known: Option<&crate::known::Discrepancy>) -> Row {
    let mut note = c.note.clone();
    if let Some(d) = known {
        let what = if c.status == Status::Fixed {
            "listed as known but passes: remove its entry from validation/known_discrepancies.yaml"
                .to_string()
        } else {
            format!("known discrepancy: {}", d.reason)
        };
        note = if note.is_empty() {
            what
        } else {
            format!("{note} — {what}")
        };
    }
    Row {
        quantity: format!("{}{suffix}", c.quantity),
        value: format_number(c.value),
        reference: format_number(c.reference),
        tolerance: c.tolerance.to_string(),
        unit: c.unit.clone(),
        margin: signed(c.margin()),
        result: c.status.label(),
        note,
    }
}

/// The checks of a case to print, with the number left out.
fn shown_checks(r: &CaseResult, all: bool) -> (Vec<Row>, usize) {
    if all {
        let known = crate::known::shipped();
        return (
            r.checks
                .iter()
                .map(|c| row_with(c, "", known.find(&r.id, &c.quantity)))
                .collect(),
            0,
        );
    }
    let known = crate::known::shipped();
    let mut rows: Vec<Row> = r
        .checks
        .iter()
        .filter(|c| c.status != Status::Pass)
        .map(|c| row_with(c, "", known.find(&r.id, &c.quantity)))
        .collect();
    let mut shown = rows.len();
    if let Some(w) = r.worst().filter(|w| w.pass) {
        let suffix = if r.checks.len() > 1 {
            format!(" — worst of {}", r.checks.len())
        } else {
            String::new()
        };
        rows.push(row(w, &suffix));
        shown += 1;
    }
    (rows, r.checks.len() - shown)
}

/// "1 check", "3 checks".
fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// The results as a text table grouped by case, followed by the summary line.
pub fn table(results: &[CaseResult], opts: &TableOptions) -> String {
    let groups: Vec<(&CaseResult, Vec<Row>, usize)> = results
        .iter()
        .map(|r| {
            let (rows, hidden) = shown_checks(r, opts.all_checks);
            (r, rows, hidden)
        })
        .collect();
    // column widths over every printed row
    let head = Row {
        quantity: "quantity".into(),
        value: "value".into(),
        reference: "reference".into(),
        tolerance: "tolerance".into(),
        unit: "unit".into(),
        margin: "margin".into(),
        result: "result",
        note: String::new(),
    };
    let width = |f: &dyn Fn(&Row) -> usize| {
        groups
            .iter()
            .flat_map(|g| g.1.iter())
            .chain(std::iter::once(&head))
            .map(f)
            .max()
            .unwrap_or(0)
    };
    let wq = width(&|r| r.quantity.chars().count()).min(64);
    let wv = width(&|r| r.value.chars().count());
    let wr = width(&|r| r.reference.chars().count());
    let wt = width(&|r| r.tolerance.chars().count());
    let wu = width(&|r| r.unit.chars().count());
    let wm = width(&|r| r.margin.chars().count());
    let line = |r: &Row| {
        format!(
            "    {:<wq$}  {:>wv$}  {:>wr$}  {:<wt$}  {:<wu$}  {:>wm$}  {}\n",
            r.quantity, r.value, r.reference, r.tolerance, r.unit, r.margin, r.result
        )
    };
    let mut out = line(&head);
    for (r, rows, hidden) in &groups {
        let known = r.known_checks().count();
        let status = match (&r.error, r.passed()) {
            (Some(_), _) => "ERROR".to_string(),
            (None, true) if known > 0 => {
                format!("pass with {} known of {} checks", known, r.checks.len())
            }
            (None, true) => format!("pass, {}", count(r.checks.len(), "check")),
            (None, false) => format!(
                "FAIL, {} of {} checks",
                r.failed_checks().count(),
                r.checks.len()
            ),
        };
        let _ = write!(
            out,
            "\n{}  {}  [{status}; {:.2} s]\n  source: {}\n",
            r.id, r.title, r.elapsed_s, r.source
        );
        if let Some(e) = &r.error {
            let _ = writeln!(out, "    error: {e}");
        }
        for row in rows {
            out.push_str(&line(row));
            if !row.note.is_empty() {
                let _ = writeln!(out, "      note: {}", row.note);
            }
        }
        match *hidden {
            0 => {}
            1 => out.push_str("    … 1 more check passes\n"),
            n => {
                let _ = writeln!(out, "    … {n} more checks pass");
            }
        }
        if opts.all_checks || !r.passed() {
            for n in &r.notes {
                let _ = writeln!(out, "  · {n}");
            }
        }
    }
    out.push('\n');
    out.push_str(&summary_line(results));
    out.push('\n');
    out
}

/// "N cases, M checks: … pass, … known, … fail (in cases …)".
pub fn summary_line(results: &[CaseResult]) -> String {
    let s = Summary::of(results);
    let mut text = format!(
        "{}, {}: {} pass, {} known, {} fail",
        count(s.cases, "case"),
        count(s.checks, "check"),
        s.checks - s.checks_failed - s.checks_known,
        s.checks_known,
        s.checks_failed
    );
    match s.errors {
        0 => {}
        1 => text.push_str(", 1 case could not run"),
        n => {
            let _ = write!(text, ", {n} cases could not run");
        }
    }
    if s.passed() && s.checks_known == 0 {
        text.push_str(" — all cases pass");
    } else if s.passed() {
        text.push_str(" — no failure beyond the known discrepancies");
    } else {
        let failed: Vec<&str> = results
            .iter()
            .filter(|r| !r.passed())
            .map(|r| r.id.as_str())
            .collect();
        let _ = write!(text, " — FAILED: {}", failed.join(", "));
    }
    text
}

/// Markdown cells hold no pipes or line breaks.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// The results as a Markdown page: one row per case (checks, result, worst margin), then every
/// known discrepancy with its reason, evidence and review date. No wall times, so that the page
/// is the same on every run of the same build (`docs/validation.md` is checked to be current).
pub fn markdown(results: &[CaseResult], known: &Known) -> String {
    let s = Summary::of(results);
    let mut out = String::new();
    out.push_str("# Validation\n\n");
    out.push_str(
        "Generated by `engine validate --markdown` from the validation cases that run by \
         default (`--slow` adds the long ones). A check passes when its value lies inside its \
         tolerance of the reference; a check outside it is KNOWN only when \
         `validation/known_discrepancies.yaml` lists it with its reason and evidence, and \
         FAIL otherwise. `engine validate` exits 0 when nothing but known discrepancies \
         fails; a listed check that passes is FIXED and fails, so that the list stays true.\n\n",
    );
    let _ = writeln!(out, "**{}**\n", summary_line(results));
    let _ = writeln!(
        out,
        "{} cases pass, {} pass with known discrepancies, {} fail.\n",
        s.cases - s.cases_failed - s.cases_known,
        s.cases_known,
        s.cases_failed
    );
    out.push_str("| case | what | source | checks | result | worst check (margin) |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for r in results {
        let known_n = r.known_checks().count();
        let result = match (&r.error, r.passed()) {
            (Some(_), _) => "ERROR".to_string(),
            (None, true) if known_n > 0 => format!("pass, {known_n} known"),
            (None, true) => "pass".to_string(),
            (None, false) => format!("FAIL ({})", r.failed_checks().count()),
        };
        let worst = r.worst().map_or_else(String::new, |w| {
            format!("{} ({})", w.quantity, signed(w.margin()))
        });
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} |",
            r.id,
            cell(&r.title),
            cell(&r.source),
            r.checks.len(),
            result,
            cell(&worst)
        );
    }
    let listed: Vec<(&CaseResult, &Check)> = results
        .iter()
        .flat_map(|r| {
            r.checks
                .iter()
                .filter(|c| matches!(c.status, Status::Known | Status::Fixed))
                .map(move |c| (r, c))
        })
        .collect();
    out.push_str("\n## Known discrepancies\n\n");
    if listed.is_empty() {
        out.push_str("None.\n");
    } else {
        out.push_str(
            "| case | check | value | reference | tolerance | status | reason | evidence | reviewed |\n",
        );
        out.push_str("|---|---|---|---|---|---|---|---|---|\n");
        for (r, c) in listed {
            let d = known.find(&r.id, &c.quantity);
            let _ = writeln!(
                out,
                "| `{}` | {} | {}{} | {} | {} | {} | {} | {} | {} |",
                r.id,
                cell(&c.quantity),
                format_number(c.value),
                if c.unit == "-" {
                    String::new()
                } else {
                    format!(" {}", cell(&c.unit))
                },
                format_number(c.reference),
                c.tolerance,
                c.status.label(),
                cell(d.map_or("", |d| d.reason.as_str())),
                cell(d.map_or("", |d| d.evidence.as_str())),
                d.map_or("", |d| d.date.as_str()),
            );
        }
    }
    out
}

/// The known discrepancies that applied to `results`, one paragraph each, for the end of the
/// text table.
pub fn known_list(results: &[CaseResult], known: &Known) -> String {
    let mut out = String::new();
    for d in &known.entries {
        let hit = results.iter().find(|r| r.id == d.case).and_then(|r| {
            r.checks
                .iter()
                .find(|c| c.quantity == d.check)
                .map(|c| (r, c))
        });
        let Some((_, c)) = hit else { continue };
        let _ = writeln!(
            out,
            "  {} {} / {}: {}\n      evidence: {} (reviewed {})",
            c.status.label(),
            d.case,
            d.check,
            d.reason,
            d.evidence,
            d.date
        );
    }
    if out.is_empty() {
        out
    } else {
        format!("known discrepancies (validation/known_discrepancies.yaml):\n{out}")
    }
}

/// One check as a flat record: the JSON form of the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub case: String,
    pub title: String,
    pub source: String,
    pub quantity: String,
    /// `None` for a non-finite value or a case that could not run.
    pub value: Option<f64>,
    pub reference: Option<f64>,
    pub tolerance: Option<Tolerance>,
    /// The accepted interval.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub unit: String,
    /// Inside the tolerance.
    pub pass: bool,
    /// pass, fail, known (outside, listed) or fixed (listed, inside: fails).
    pub status: Status,
    /// Distance to the nearer limit, positive inside.
    pub margin: Option<f64>,
    pub note: String,
    /// The known-discrepancy entry's reason, for KNOWN and FIXED checks.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub known_reason: String,
}

impl Record {
    /// Equal, with numbers equal to within 4 units in the last place. The JSON text holds
    /// each number's shortest exact representation; serde_json's default parser (without its
    /// `float_roundtrip` feature) may read it back one unit off.
    pub fn same_as(&self, other: &Record) -> bool {
        let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(x), Some(y)) => (x - y).abs() <= 4.0 * f64::EPSILON * x.abs().max(y.abs()),
            (None, None) => true,
            _ => false,
        };
        let tol = |t: Option<Tolerance>| match t {
            Some(Tolerance::Absolute(x)) => [Some(0.0), Some(x), None],
            Some(Tolerance::Relative(x)) => [Some(1.0), Some(x), None],
            Some(Tolerance::Limits { lower, upper }) => [Some(2.0), Some(lower), Some(upper)],
            None => [None; 3],
        };
        let (ta, tb) = (tol(self.tolerance), tol(other.tolerance));
        self.case == other.case
            && self.title == other.title
            && self.source == other.source
            && self.quantity == other.quantity
            && self.unit == other.unit
            && self.pass == other.pass
            && self.status == other.status
            && self.note == other.note
            && self.known_reason == other.known_reason
            && close(self.value, other.value)
            && close(self.reference, other.reference)
            && close(self.lower, other.lower)
            && close(self.upper, other.upper)
            && close(self.margin, other.margin)
            && ta.iter().zip(&tb).all(|(a, b)| close(*a, *b))
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Flat records of every check; a case that could not run gives one failing record with the
/// error as its note.
pub fn records(results: &[CaseResult]) -> Vec<Record> {
    records_with(results, crate::known::shipped())
}

/// [`records`] with the reasons taken from `known`.
pub fn records_with(results: &[CaseResult], known: &Known) -> Vec<Record> {
    let mut out = Vec::new();
    for r in results {
        let base = |quantity: String, note: String| Record {
            case: r.id.clone(),
            title: r.title.clone(),
            source: r.source.clone(),
            quantity,
            value: None,
            reference: None,
            tolerance: None,
            lower: None,
            upper: None,
            unit: String::new(),
            pass: false,
            status: Status::Fail,
            margin: None,
            note,
            known_reason: String::new(),
        };
        if let Some(e) = &r.error {
            out.push(base("case run".to_string(), e.clone()));
        }
        for c in &r.checks {
            let (lo, hi) = c.tolerance.limits(c.reference);
            out.push(Record {
                value: finite(c.value),
                reference: finite(c.reference),
                tolerance: Some(c.tolerance),
                lower: finite(lo),
                upper: finite(hi),
                unit: c.unit.clone(),
                pass: c.pass,
                status: c.status,
                margin: finite(c.margin()),
                known_reason: known
                    .find(&r.id, &c.quantity)
                    .map(|d| d.reason.clone())
                    .unwrap_or_default(),
                ..base(c.quantity.clone(), c.note.clone())
            });
        }
    }
    out
}

/// The records as a pretty-printed JSON array.
pub fn json(results: &[CaseResult]) -> String {
    serde_json::to_string_pretty(&records(results)).expect("records serialise")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Case, Outcome};

    fn results() -> Vec<CaseResult> {
        vec![
            Case::new("a.one", "First", "Source A", || {
                Ok(Outcome::from(vec![
                    Check::new("x at 1 mm", 1.0, 1.0, Tolerance::Absolute(0.1), "mm"),
                    Check::new("x at 2 mm", 1.09, 1.0, Tolerance::Absolute(0.1), "mm"),
                    Check::new("x at 3 mm", 1.0, 1.0, Tolerance::Relative(0.01), "mm"),
                ])
                .with_note("case note"))
            })
            .run(),
            Case::new("b.two", "Second", "Source B", || {
                Ok(vec![
                    Check::new(
                        "y",
                        0.078,
                        0.025,
                        Tolerance::Limits {
                            lower: 0.012,
                            upper: 0.037,
                        },
                        "-",
                    )
                    .with_note("why"),
                    Check::new("z", f64::NAN, 1.0, Tolerance::Relative(0.01), "-"),
                ]
                .into())
            })
            .run(),
            Case::new("c.err", "Third", "Source C", || {
                Err(engine::diag::Error::Numerical("diverged".into()))
            })
            .run(),
        ]
    }

    #[test]
    fn table_groups_by_case_and_shows_failures_and_the_worst_check() {
        let r = results();
        let t = table(&r, &TableOptions::default());
        assert!(t.contains("a.one  First  [pass, 3 checks;"), "{t}");
        assert!(t.contains("source: Source A"), "{t}");
        // the worst passing check of a.one, the two others hidden
        assert!(t.contains("x at 2 mm — worst of 3"), "{t}");
        assert!(t.contains("… 2 more checks pass"), "{t}");
        assert!(
            !t.contains("case note"),
            "notes of passing cases only with --all: {t}"
        );
        // b.two: both failures, with the note
        assert!(t.contains("b.two  Second  [FAIL, 2 of 2 checks;"), "{t}");
        assert!(t.contains("note: why"), "{t}");
        assert!(t.contains("[0.012, 0.037]"), "{t}");
        assert!(
            t.contains("c.err  Third  [ERROR;") && t.contains("error: diverged"),
            "{t}"
        );
        let last = t.lines().last().unwrap();
        assert_eq!(
            last,
            "3 cases, 5 checks: 3 pass, 0 known, 2 fail, 1 case could not run — FAILED: b.two, c.err"
        );
        let all = table(&r, &TableOptions { all_checks: true });
        assert!(
            all.contains("x at 1 mm") && all.contains("case note"),
            "{all}"
        );
    }

    #[test]
    fn listed_failures_are_known_and_a_listed_pass_is_fixed() {
        let known = Known::parse(
            "- {case: k.one, check: x, reason: below resolution, evidence: measured, date: 2026-12-22}\n\
             - {case: k.one, check: y, reason: old, evidence: old, date: 2026-12-22}\n",
        )
        .unwrap();
        let r = vec![
            Case::new("k.one", "Known", "Source K", || {
                Ok(vec![
                    Check::new("x", 2.0, 1.0, Tolerance::Absolute(0.1), "m"),
                    Check::new("y", 1.0, 1.0, Tolerance::Absolute(0.1), "m"),
                    Check::new("z", 1.0, 1.0, Tolerance::Absolute(0.1), "m"),
                ]
                .into())
            })
            .run_with(&known),
        ];
        let st: Vec<Status> = r[0].checks.iter().map(|c| c.status).collect();
        assert_eq!(st, [Status::Known, Status::Fixed, Status::Pass]);
        // FIXED fails the case; KNOWN alone would not
        assert!(!r[0].passed());
        let s = Summary::of(&r);
        assert_eq!((s.checks_known, s.checks_failed), (1, 1));
        let recs = records_with(&r, &known);
        assert_eq!(recs[0].status, Status::Known);
        assert_eq!(recs[0].known_reason, "below resolution");
        let md = markdown(&r, &known);
        assert!(md.contains("| `k.one` | x | 2.000 m | 1.000 | ±0.1 | KNOWN | below resolution | measured | 2026-12-22 |"), "{md}");
        assert!(md.contains("FIXED"), "{md}");
        let list = known_list(&r, &known);
        assert!(list.contains("KNOWN k.one / x: below resolution"), "{list}");
        let only_known = vec![
            Case::new("k.one", "Known", "Source K", || {
                Ok(vec![Check::new("x", 2.0, 1.0, Tolerance::Absolute(0.1), "m")].into())
            })
            .run_with(&known),
        ];
        assert!(Summary::of(&only_known).passed());
        assert!(summary_line(&only_known).ends_with("no failure beyond the known discrepancies"));
    }

    #[test]
    fn records_flatten_every_check_and_survive_json() {
        let r = results();
        let recs = records(&r);
        assert_eq!(recs.len(), 6);
        assert_eq!(recs[1].case, "a.one");
        assert_eq!(recs[1].lower, Some(0.9));
        assert!(recs[1].pass);
        // NaN becomes null, and fails
        assert_eq!(recs[4].value, None);
        assert!(!recs[4].pass);
        // the case that could not run
        assert_eq!(recs[5].quantity, "case run");
        assert_eq!(recs[5].note, "diverged");
        let back: Vec<Record> = serde_json::from_str(&json(&r)).unwrap();
        assert_eq!(back.len(), recs.len());
        for (b, a) in back.iter().zip(&recs) {
            assert!(b.same_as(a), "{b:?} vs {a:?}");
        }
        let summary = Summary::of(&r);
        assert_eq!(
            (summary.cases_failed, summary.checks_failed, summary.errors),
            (2, 2, 1)
        );
        assert!(!summary.passed());
    }
}
