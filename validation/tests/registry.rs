//! The registry of validation cases: well-formed ids, a cheap subset that runs and returns
//! checks, JSON records that round-trip, and the honesty of the E3 report. The full registry
//! runs in `engine validate` (and in the ignored test at the end), not in `cargo test`.

use std::collections::HashSet;

use validation::report::{Record, json, records};
use validation::{CaseResult, all_cases, run_cases, select};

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
    // the families the issue asks for
    for family in [
        "en15302.annex_e.E",
        "en15302.annex_d.E",
        "seed.table2",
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

#[test]
fn a_cheap_subset_runs_and_every_case_returns_checks() {
    let results = run_subset();
    assert!(results.len() >= SUBSET.len(), "{} results", results.len());
    for r in &results {
        assert!(r.error.is_none(), "{}: {:?}", r.id, r.error);
        assert!(!r.checks.is_empty(), "{} returned no checks", r.id);
        for c in &r.checks {
            // pass is what the tolerance says, nothing else
            assert_eq!(
                c.pass,
                c.tolerance.contains(c.value, c.reference),
                "{}",
                r.id
            );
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
        "margin",
        "note",
    ] {
        assert!(first.contains_key(key), "missing {key}");
    }
}

/// The Annex D chain of E3 is reported as it is: whatever fails is marked FAIL, and the
/// investigation's note is attached only to failures at the amplitudes it documents.
#[test]
fn e3_annex_d_failures_are_shown_with_their_note() {
    let all = all_cases();
    let sel = select(&all, &["en15302.annex_d.E3".to_string()], false);
    let r = &run_cases(&sel.cases, 1)[0];
    assert!(r.error.is_none(), "{:?}", r.error);
    let failed: Vec<_> = r.failed_checks().collect();
    assert_eq!(r.passed(), failed.is_empty());
    for c in &r.checks {
        if c.note.is_empty() {
            continue;
        }
        assert!(!c.pass, "a note on a passing check: {}", c.quantity);
        assert!(c.note.contains("contact_geometry.md"), "{}", c.note);
    }
    // today's documented state (validation/contact_geometry.md §2): four amplitudes outside
    let outside: Vec<&str> = failed.iter().map(|c| c.quantity.as_str()).collect();
    println!("E3 Annex D chain outside the limits: {outside:?}");
    for c in &failed {
        assert!(!c.note.is_empty(), "undocumented failure: {}", c.quantity);
    }
}

/// Every case of the registry (about 0.3 s in the dev profile): each returns checks, and the
/// only failures are the documented ones.
#[test]
#[ignore = "the full registry: run `engine validate --slow` instead, or this with --ignored"]
fn every_case_returns_checks_and_only_documented_checks_fail() {
    let all = all_cases();
    let sel = select(&all, &[], true);
    let results = run_cases(&sel.cases, validation::default_threads());
    for r in &results {
        assert!(r.error.is_none(), "{}: {:?}", r.id, r.error);
        assert!(!r.checks.is_empty(), "{}", r.id);
        for c in r.failed_checks() {
            assert!(
                !c.note.is_empty(),
                "{}: {} fails without a note",
                r.id,
                c.quantity
            );
        }
    }
}
