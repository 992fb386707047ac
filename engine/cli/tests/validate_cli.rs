//! `engine validate`: the JSON records of the EN 15302 cases with their statuses, exit code 0
//! when only known discrepancies fail, the table with its summary line and the list of known
//! discrepancies, the Markdown summary, and a filter that matches nothing.

mod common;

use common::{engine, text};

#[test]
fn validate_en15302_json_has_every_field_and_only_known_discrepancies_fail() {
    let o = engine(&["validate", "--filter", "en15302", "--json"]);
    let out = text(&o.stdout);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\nstderr: {}",
            &out[..out.len().min(500)],
            text(&o.stderr)
        )
    });
    let rows = v.as_array().expect("an array");
    // 9 Annex E cases and 9 Annex D chains, each with tens of amplitudes
    assert!(rows.len() > 18 * 40, "{} rows", rows.len());
    let mut cases = std::collections::BTreeSet::new();
    let mut known = Vec::new();
    for r in rows {
        let case = r["case"].as_str().expect("case");
        assert!(case.starts_with("en15302."), "{case}");
        cases.insert(case.to_string());
        for key in ["title", "source", "quantity", "unit", "note"] {
            assert!(r[key].is_string(), "{case}: {key} = {}", r[key]);
        }
        for key in ["value", "reference", "lower", "upper", "margin"] {
            assert!(r[key].is_number(), "{case}: {key} = {}", r[key]);
        }
        assert!(r["tolerance"].is_object(), "{case}: {}", r["tolerance"]);
        let pass = r["pass"].as_bool().expect("pass");
        // pass agrees with the limits printed beside it
        let (x, lo, hi) = (
            r["value"].as_f64().unwrap(),
            r["lower"].as_f64().unwrap(),
            r["upper"].as_f64().unwrap(),
        );
        assert_eq!(pass, lo <= x && x <= hi, "{case} {}", r["quantity"]);
        let status = r["status"].as_str().expect("status");
        match status {
            "pass" => assert!(pass, "{case} {}", r["quantity"]),
            "known" => {
                assert!(!pass, "{case} {}", r["quantity"]);
                assert!(!r["known_reason"].as_str().unwrap_or("").is_empty());
                known.push(format!("{case} / {}", r["quantity"].as_str().unwrap()));
            }
            other => panic!("{case} {}: status {other}", r["quantity"]),
        }
    }
    assert_eq!(cases.len(), 18, "{cases:?}");
    // the four E3 Annex D amplitudes of validation/known_discrepancies.yaml, and nothing else
    assert_eq!(known.len(), 4, "{known:?}");
    assert!(
        known.iter().all(|k| k.starts_with("en15302.annex_d.E3 / ")),
        "{known:?}"
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn validate_prints_a_table_grouped_by_case_with_a_summary() {
    let o = engine(&["validate", "--filter", "safety,track.chord"]);
    let out = text(&o.stdout);
    assert!(
        out.contains("safety.nadal  Nadal's derailment limit"),
        "{out}"
    );
    assert!(out.contains("source: "), "{out}");
    assert!(
        out.contains("quantity") && out.contains("reference") && out.contains("tolerance"),
        "{out}"
    );
    let summary = out
        .lines()
        .find(|l| l.starts_with("2 cases, "))
        .unwrap_or_else(|| panic!("no summary line: {out}"));
    assert!(summary.ends_with("all cases pass"), "{summary}");
    assert_eq!(o.status.code(), Some(0));
}

/// The whole default suite: exit 0, the known discrepancies listed with their reasons.
#[test]
fn validate_exits_0_with_the_known_discrepancies_listed() {
    let o = engine(&["validate"]);
    let out = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}\n{}", text(&o.stderr));
    assert!(
        out.contains("no failure beyond the known discrepancies"),
        "{out}"
    );
    assert!(
        out.contains("known discrepancies (validation/known_discrepancies.yaml):"),
        "{out}"
    );
    assert!(
        out.contains("KNOWN en15302.annex_d.E3 / tan γe at ŷ = 2.5 mm: "),
        "{out}"
    );
    let o = engine(&["validate", "--markdown", "--filter", "safety"]);
    assert_eq!(o.status.code(), Some(0));
    let md = text(&o.stdout);
    assert!(md.starts_with("# Validation\n"), "{md}");
    assert!(
        md.contains("| `safety.nadal` | Nadal's derailment limit |"),
        "{md}"
    );
}

#[test]
fn validate_list_and_a_filter_that_matches_nothing() {
    let o = engine(&["validate", "--list", "--filter", "core."]);
    assert!(o.status.success());
    assert!(text(&o.stdout).contains("core.quarter_car.frequencies"));
    let o = engine(&["validate", "--filter", "no.such.case"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("no validation case id starts with 'no.such.case'"),
        "{}",
        text(&o.stderr)
    );
}
