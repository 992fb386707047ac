//! The registry of validation cases: well-formed ids; the gate (every case runs, and nothing
//! fails but the reviewed known discrepancies); `docs/validation.md` current; JSON records
//! that round-trip; and the honesty of the E3 report.

use std::collections::HashSet;
use std::sync::OnceLock;

use validation::report::{Record, json, markdown, records};
use validation::{CaseResult, Known, Status, Summary, all_cases, run_cases, select};

/// Cheap cases, one or more per family.
const SUBSET: &[&str] = &[
    "en15302.annex_e.E1",
    "en15302.annex_e.E5",
    "conicity.dead_band_cone",
    "contact.hertz",
    "contact.kalker",
    "contact.fastsim",
    "track.chord",
    "core.vertical_car",
    "safety",
    "dytsi",
];

fn run_subset() -> Vec<CaseResult> {
    let all = all_cases();
    let prefixes: Vec<String> = SUBSET.iter().map(|s| (*s).to_string()).collect();
    let sel = select(&all, &prefixes, false);
    run_cases(&sel.cases, 2)
}

#[test]
fn ids_are_unique_dotted_and_every_case_has_a_title_and_source() {
    let all = all_cases();
    assert!(all.len() >= 30, "{} cases", all.len());
    let mut seen = HashSet::new();
    for c in &all {
        assert!(seen.insert(c.id.clone()), "duplicate id {}", c.id);
        assert!(
            c.id.split('.').count() >= 2 && c.id.split('.').all(|p| !p.is_empty()),
            "id {} is not family.case",
            c.id
        );
        assert!(!c.id.contains(char::is_whitespace), "{}", c.id);
        assert!(!c.title.is_empty() && !c.source.is_empty(), "{}", c.id);
    }
    // the families the suite must keep
    for family in [
        "en15302.annex_e.E",
        "en15302.annex_d.E",
        "touati2018.table2",
        "touati2018.section2.single_wheelset",
        "conicity.cone_knife_edge",
        "contact.hertz",
        "contact.fastsim.kalker1982",
        "contact.creep.saturation",
        "track.spectra.band_sd",
        "track.chord",
        "core.quarter_car.frequencies",
        "core.quarter_car.log_decrement",
        "core.vertical_car",
        "safety.nadal",
        "dytsi.rsgeo_table",
    ] {
        assert!(
            all.iter().any(|c| c.id.starts_with(family)),
            "no case {family}*"
        );
    }
    let e_cases = all
        .iter()
        .filter(|c| c.id.starts_with("en15302.annex_e.E"))
        .count();
    let d_cases = all
        .iter()
        .filter(|c| c.id.starts_with("en15302.annex_d.E"))
        .count();
    assert_eq!((e_cases, d_cases), (9, 9));
}

/// Every case of the registry, run once for the tests of this file (about 3 s in release).
fn full_registry() -> &'static [CaseResult] {
    static RESULTS: OnceLock<Vec<CaseResult>> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let all = all_cases();
        let sel = select(&all, &[], true);
        run_cases(&sel.cases, validation::default_threads())
    })
}

/// The gate: every case runs and returns checks, and no check fails unless the reviewed list
/// of known discrepancies names it; a listed check that passes (FIXED) fails here too, and so
/// does an entry that names no check. Undoing a real fix, or a tolerance drifting, fails
/// `cargo test` here.
#[test]
fn every_case_runs_and_only_listed_discrepancies_fail() {
    let results = full_registry();
    let mut failures = Vec::new();
    for r in results {
        if let Some(e) = &r.error {
            failures.push(format!("{}: could not run: {e}", r.id));
        }
        if r.checks.is_empty() {
            failures.push(format!("{}: no checks", r.id));
        }
        for c in r.failed_checks() {
            failures.push(format!(
                "{} / {}: {} (value {}, reference {}, tolerance {})",
                r.id,
                c.quantity,
                c.status.label(),
                c.value,
                c.reference,
                c.tolerance
            ));
        }
    }
    let known = Known::shipped();
    for d in known.stale(results) {
        failures.push(format!(
            "known_discrepancies.yaml: {} / {} names no check",
            d.case, d.check
        ));
    }
    // every listed entry belongs to a case of the registry
    for d in &known.entries {
        if !results.iter().any(|r| r.id == d.case) {
            failures.push(format!(
                "known_discrepancies.yaml: no case {} ({})",
                d.case, d.check
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(Summary::of(results).passed());
}

/// Every entry of the shipped list applies: its check exists, lies outside its tolerance and is
/// reported KNOWN, and no other check is KNOWN. (The mapping from tolerance and list to a
/// status is tested on its own in `known.rs`.)
#[test]
fn every_listed_discrepancy_is_a_known_failing_check() {
    let known = Known::shipped();
    let results = full_registry();
    for d in &known.entries {
        let c = results
            .iter()
            .filter(|r| r.id == d.case)
            .flat_map(|r| &r.checks)
            .find(|c| c.quantity == d.check)
            .unwrap_or_else(|| panic!("{} / {}: no such check", d.case, d.check));
        assert!(!c.pass, "{} / {} passes", d.case, d.check);
        assert_eq!(c.status, Status::Known, "{} / {}", d.case, d.check);
    }
    let n_known = results
        .iter()
        .flat_map(|r| &r.checks)
        .filter(|c| c.status == Status::Known)
        .count();
    assert_eq!(n_known, known.entries.len());
}

/// `docs/validation.md` is what `engine validate --markdown` prints for this build. To
/// regenerate it: `engine validate --markdown > docs/validation.md`.
#[test]
fn docs_validation_md_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/validation.md");
    let expected = markdown(full_registry(), &Known::shipped());
    let current = std::fs::read_to_string(path).unwrap_or_default();
    if current != expected {
        let first = current
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .map_or(current.lines().count().min(expected.lines().count()), |k| k);
        panic!(
            "docs/validation.md is not current (first difference at line {}): regenerate it \
             with `engine validate --markdown > docs/validation.md`\n  file: {:?}\n  now:  {:?}",
            first + 1,
            current.lines().nth(first),
            expected.lines().nth(first)
        );
    }
}

#[test]
fn the_cheap_subset_returns_checks_with_quantities_and_units() {
    let results = run_subset();
    assert!(results.len() >= SUBSET.len(), "{} results", results.len());
    for r in &results {
        assert!(r.error.is_none(), "{}: {:?}", r.id, r.error);
        assert!(!r.checks.is_empty(), "{} returned no checks", r.id);
        for c in &r.checks {
            assert!(!c.quantity.is_empty() && !c.unit.is_empty(), "{}", r.id);
        }
        assert!(r.worst().is_some());
    }
    // EN 15302 E1 from its Δr: every covered amplitude (58 of 66 on the ±6.8 mm table)
    let e1 = results
        .iter()
        .find(|r| r.id == "en15302.annex_e.E1")
        .unwrap();
    assert_eq!(e1.checks.len(), 58);
}

#[test]
fn json_records_round_trip_and_carry_every_field() {
    let results = run_subset();
    let recs = records(&results);
    let n: usize = results.iter().map(|r| r.checks.len()).sum();
    assert_eq!(recs.len(), n);
    let text = json(&results);
    let back: Vec<Record> = serde_json::from_str(&text).unwrap();
    assert_eq!(back.len(), recs.len());
    for (b, a) in back.iter().zip(&recs) {
        assert!(b.same_as(a), "{b:?} vs {a:?}");
    }
    // the field names machines rely on
    let raw: serde_json::Value = serde_json::from_str(&text).unwrap();
    let first = raw.as_array().unwrap()[0].as_object().unwrap();
    for key in [
        "case",
        "title",
        "source",
        "quantity",
        "value",
        "reference",
        "tolerance",
        "lower",
        "upper",
        "unit",
        "pass",
        "status",
        "margin",
        "note",
    ] {
        assert!(first.contains_key(key), "missing {key}");
    }
}

/// The Annex D chain of E3 is reported as it is: its failures are KNOWN only because the list
/// names them, and each carries the investigation's note.
#[test]
fn e3_annex_d_failures_are_known_and_carry_their_note() {
    let r = full_registry()
        .iter()
        .find(|r| r.id == "en15302.annex_d.E3")
        .expect("the E3 chain");
    assert!(r.error.is_none(), "{:?}", r.error);
    for c in &r.checks {
        if c.note.is_empty() {
            continue;
        }
        assert!(!c.pass, "a note on a passing check: {}", c.quantity);
        assert!(c.note.contains("contact_geometry.md"), "{}", c.note);
    }
    let outside: Vec<&str> = r
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.quantity.as_str())
        .collect();
    println!("E3 Annex D chain outside the limits: {outside:?}");
    for c in r.checks.iter().filter(|c| !c.pass) {
        assert!(!c.note.is_empty(), "undocumented failure: {}", c.quantity);
        assert_eq!(c.status, Status::Known, "{}", c.quantity);
    }
    // run against an empty list, the same checks fail
    let all = all_cases();
    let sel = select(&all, &["en15302.annex_d.E3".to_string()], false);
    let bare = sel.cases[0].run_with(&Known::default());
    assert_eq!(bare.failed_checks().count(), outside.len());
    assert!(!bare.passed());
}
