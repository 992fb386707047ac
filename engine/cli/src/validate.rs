//! `engine validate [--json | --markdown] [--filter PREFIX] [--slow] [--all]`: run the
//! project's validation cases (the `validation` crate) and print one table — case, quantity,
//! value, reference, tolerance, status, source — and the known discrepancies; with `--json`,
//! an array of one object per check; with `--markdown`, the summary page `docs/validation.md`.
//! The exit code is 1 if any check fails (FAIL, or FIXED: a listed discrepancy that now
//! passes) or any case cannot run; known discrepancies alone exit 0.

use std::fmt::Write as _;

use clap::Args;
use engine::diag::{Error, Location};
use validation::report::{self, TableOptions};

/// Run the validation cases against the literature and print the results.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Print the results as a JSON array (one object per check) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Print a Markdown summary (one row per case, then the known discrepancies), as in
    /// docs/validation.md.
    #[arg(long, conflicts_with = "json")]
    pub markdown: bool,
    /// Run only the cases whose id starts with PREFIX (comma-separated for several), e.g.
    /// `en15302`, `contact.fastsim`, `core.quarter_car`.
    #[arg(long, value_name = "PREFIX", value_delimiter = ',')]
    pub filter: Vec<String>,
    /// Also run the cases marked slow.
    #[arg(long)]
    pub slow: bool,
    /// In the table, show every check and the case notes (default: failures and the worst
    /// margin per case).
    #[arg(long)]
    pub all: bool,
    /// List the case ids, titles and sources without running them.
    #[arg(long, conflicts_with_all = ["json", "markdown"])]
    pub list: bool,
}

/// Whether every selected case passed (`Ok(false)`: some check failed).
pub fn run(args: &ValidateArgs) -> Result<bool, Error> {
    let all = validation::all_cases();
    let sel = validation::select(&all, &args.filter, args.slow || args.list);
    if sel.cases.is_empty() && sel.skipped_slow.is_empty() {
        return Err(Error::input(
            Location::None,
            format!(
                "no validation case id starts with {} (try `engine validate --list`)",
                args.filter
                    .iter()
                    .map(|p| format!("'{p}'"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            ),
        ));
    }
    if args.list {
        let mut text = String::new();
        for c in &sel.cases {
            let slow = if c.slow { "  (slow)" } else { "" };
            let _ = writeln!(text, "{}  {}{slow}\n    {}", c.id, c.title, c.source);
        }
        print_out(&text)?;
        return Ok(true);
    }
    let start = std::time::Instant::now();
    let results = validation::run_cases(&sel.cases, validation::default_threads());
    let passed = report::Summary::of(&results).passed();
    let known = validation::known::shipped();
    let stale = known.stale(&results);
    let text = if args.json {
        report::json(&results) + "\n"
    } else if args.markdown {
        report::markdown(&results, known)
    } else {
        let mut t = report::table(
            &results,
            &TableOptions {
                all_checks: args.all,
            },
        );
        if !sel.skipped_slow.is_empty() {
            let _ = writeln!(
                t,
                "{} slow case(s) skipped ({}): run with --slow",
                sel.skipped_slow.len(),
                sel.skipped_slow.join(", ")
            );
        }
        let list = report::known_list(&results, known);
        if !list.is_empty() {
            t.push('\n');
            t.push_str(&list);
        }
        let _ = writeln!(t, "wall time {:.1} s", start.elapsed().as_secs_f64());
        t
    };
    print_out(&text)?;
    for d in &stale {
        eprintln!(
            "validation/known_discrepancies.yaml: {} / {}: the case ran but has no such check",
            d.case, d.check
        );
    }
    Ok(passed && stale.is_empty())
}

/// Write to stdout; a closed pipe (`engine validate | head`) is not an error.
fn print_out(text: &str) -> Result<(), Error> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::io("writing to standard output", e))
        }
        _ => Ok(()),
    }
}
