//! The reviewed list of known discrepancies (`validation/known_discrepancies.yaml`, compiled
//! into the binary) and the status of every check against it.
//!
//! A check that fails its tolerance is [`Status::Known`] only if the list names it (case id
//! and quantity, exactly) with a reason, evidence and the date it was reviewed; otherwise it
//! is [`Status::Fail`]. A listed check that passes is [`Status::Fixed`], which fails too, so
//! the list stays true: whoever fixes the physics removes the entry. An entry that matches no
//! check of a case that ran is reported as stale ([`Known::stale`]).

use serde::{Deserialize, Serialize};

use crate::case::CaseResult;

/// The list as shipped.
const SHIPPED: &str = include_str!("../known_discrepancies.yaml");

/// The shipped list, parsed once.
pub fn shipped() -> &'static Known {
    static LIST: std::sync::OnceLock<Known> = std::sync::OnceLock::new();
    LIST.get_or_init(Known::shipped)
}

/// One reviewed discrepancy.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Discrepancy {
    /// The case id, e.g. `en15302.annex_d.E3`.
    pub case: String,
    /// The check's quantity, exactly as the case names it.
    pub check: String,
    /// Why the engine and the reference differ.
    pub reason: String,
    /// What shows it (measurements, where they are documented).
    pub evidence: String,
    /// When the entry was last reviewed (YYYY-MM-DD).
    pub date: String,
}

/// The status of one check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Inside its tolerance and not listed.
    Pass,
    /// Outside its tolerance and not listed.
    Fail,
    /// Outside its tolerance and listed as a known discrepancy.
    Known,
    /// Listed as a known discrepancy but inside its tolerance: the entry is out of date.
    Fixed,
}

impl Status {
    /// Whether this status makes `engine validate` (and the test suite) fail.
    pub fn is_failure(self) -> bool {
        matches!(self, Status::Fail | Status::Fixed)
    }

    /// The word shown in tables.
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "FAIL",
            Status::Known => "KNOWN",
            Status::Fixed => "FIXED",
        }
    }
}

/// The list of known discrepancies.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Known {
    pub entries: Vec<Discrepancy>,
}

impl Known {
    /// The list compiled into the binary (parsed anew; [`shipped`] keeps one copy).
    pub fn shipped() -> Self {
        Self::parse(SHIPPED).expect("validation/known_discrepancies.yaml is valid (tested)")
    }

    /// Parse a list; every field is required and must not be empty.
    pub fn parse(text: &str) -> Result<Self, String> {
        let entries: Option<Vec<Discrepancy>> =
            serde_saphyr::from_str(text).map_err(|e| format!("known discrepancies: {e}"))?;
        let entries = entries.unwrap_or_default();
        for (i, d) in entries.iter().enumerate() {
            for (field, v) in [
                ("case", &d.case),
                ("check", &d.check),
                ("reason", &d.reason),
                ("evidence", &d.evidence),
                ("date", &d.date),
            ] {
                if v.trim().is_empty() {
                    return Err(format!(
                        "known discrepancies: entry {}: empty {field}",
                        i + 1
                    ));
                }
            }
            let date_ok = d.date.len() == 10
                && d.date.char_indices().all(|(k, c)| {
                    if k == 4 || k == 7 {
                        c == '-'
                    } else {
                        c.is_ascii_digit()
                    }
                });
            if !date_ok {
                return Err(format!(
                    "known discrepancies: entry {} ({} / {}): date '{}' is not YYYY-MM-DD",
                    i + 1,
                    d.case,
                    d.check,
                    d.date
                ));
            }
        }
        for (i, a) in entries.iter().enumerate() {
            if entries[..i]
                .iter()
                .any(|b| a.case == b.case && a.check == b.check)
            {
                return Err(format!(
                    "known discrepancies: {} / {} is listed twice",
                    a.case, a.check
                ));
            }
        }
        Ok(Self { entries })
    }

    /// The entry for a check, if listed.
    pub fn find(&self, case: &str, check: &str) -> Option<&Discrepancy> {
        self.entries
            .iter()
            .find(|d| d.case == case && d.check == check)
    }

    /// The status of a check that `pass`es its tolerance or not.
    pub fn status(&self, case: &str, check: &str, pass: bool) -> Status {
        match (pass, self.find(case, check).is_some()) {
            (true, false) => Status::Pass,
            (false, false) => Status::Fail,
            (false, true) => Status::Known,
            (true, true) => Status::Fixed,
        }
    }

    /// Entries whose case ran but which name no check of it (a renamed check, a typo).
    pub fn stale<'a>(&'a self, results: &[CaseResult]) -> Vec<&'a Discrepancy> {
        self.entries
            .iter()
            .filter(|d| {
                results.iter().any(|r| r.id == d.case && r.error.is_none())
                    && !results
                        .iter()
                        .any(|r| r.id == d.case && r.checks.iter().any(|c| c.quantity == d.check))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Case, Check, Tolerance};

    const LIST: &str = "
- case: a.one
  check: x at 2 mm
  reason: the reference is below the data's resolution
  evidence: a measurement
  date: 2026-12-22
";

    #[test]
    fn the_shipped_list_parses() {
        let k = Known::shipped();
        for d in &k.entries {
            assert!(d.case.contains('.'), "{d:?}");
        }
    }

    #[test]
    fn a_listed_failure_is_known_and_a_listed_pass_is_fixed() {
        let k = Known::parse(LIST).unwrap();
        assert_eq!(k.status("a.one", "x at 2 mm", false), Status::Known);
        assert_eq!(k.status("a.one", "x at 2 mm", true), Status::Fixed);
        assert_eq!(k.status("a.one", "x at 1 mm", false), Status::Fail);
        assert_eq!(k.status("a.one", "x at 1 mm", true), Status::Pass);
        assert!(Status::Fixed.is_failure() && Status::Fail.is_failure());
        assert!(!Status::Known.is_failure() && !Status::Pass.is_failure());
    }

    #[test]
    fn incomplete_duplicate_or_misdated_entries_are_refused() {
        let empty = LIST.replace("a measurement", "''");
        assert!(Known::parse(&empty).unwrap_err().contains("empty evidence"));
        let twice = format!("{LIST}{}", LIST.trim_start_matches('\n'));
        assert!(Known::parse(&twice).unwrap_err().contains("listed twice"));
        let date = LIST.replace("2026-12-22", "22.12.2026");
        assert!(Known::parse(&date).unwrap_err().contains("YYYY-MM-DD"));
        let extra = format!("{LIST}  owner: me\n");
        assert!(Known::parse(&extra).is_err());
        assert!(Known::parse("").unwrap().entries.is_empty());
    }

    #[test]
    fn entries_that_match_no_check_of_a_case_that_ran_are_stale() {
        let k = Known::parse(LIST).unwrap();
        let ran = |q: &'static str| {
            vec![
                Case::new("a.one", "", "", move || {
                    Ok(vec![Check::new(q, 1.0, 1.0, Tolerance::Absolute(0.1), "mm")].into())
                })
                .run(),
            ]
        };
        assert!(k.stale(&ran("x at 2 mm")).is_empty());
        assert_eq!(k.stale(&ran("x at 3 mm")).len(), 1);
        // a case that did not run says nothing about its entries
        assert!(k.stale(&[]).is_empty());
    }
}
