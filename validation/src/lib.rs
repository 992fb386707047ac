//! Validation of the engine against the literature: one module per family of literature or
//! analytic cases ([`cases`]), each case returning checks — value, reference, tolerance,
//! source — computed by calling the engine's library. `engine validate` runs them.
//!
//! - [`case`]: [`Case`], [`Check`], [`Tolerance`], [`CaseResult`] (pass/fail is decided there);
//! - [`cases`]: the families and the registry [`all_cases`];
//! - [`known`]: the reviewed list of known discrepancies and each check's status against it;
//! - [`report`]: the text table, the JSON records and the Markdown summary;
//! - [`data`]: where the reference data (`validation/data/`, each file with its
//!   `.source.txt`) and the shipped models are.
//!
//! What it does not do: mechanics (the engine does), nor hide a failure: a check outside its
//! tolerance is KNOWN only when `validation/known_discrepancies.yaml` lists it with its
//! reason and evidence, and a listed check that passes is FIXED and fails.

pub mod case;
pub mod cases;
pub mod data;
pub mod known;
pub mod report;
pub mod signals;

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

pub use case::{Case, CaseResult, Check, Outcome, Tolerance};
pub use cases::all_cases;
pub use known::{Discrepancy, Known, Status};
pub use report::{Record, Summary, TableOptions};

/// Whether `id` starts with one of `prefixes` (every id matches an empty list).
pub fn matches(id: &str, prefixes: &[String]) -> bool {
    prefixes.is_empty() || prefixes.iter().any(|p| id.starts_with(p.as_str()))
}

/// The cases chosen by a filter.
#[derive(Debug)]
pub struct Selection<'a> {
    pub cases: Vec<&'a Case>,
    /// Ids that match the prefixes but are slow and were not asked for.
    pub skipped_slow: Vec<&'a str>,
}

/// The cases whose id starts with one of `prefixes` (all if empty); slow ones only if
/// `include_slow`.
pub fn select<'a>(all: &'a [Case], prefixes: &[String], include_slow: bool) -> Selection<'a> {
    let mut s = Selection {
        cases: Vec::new(),
        skipped_slow: Vec::new(),
    };
    for c in all.iter().filter(|c| matches(&c.id, prefixes)) {
        if c.slow && !include_slow {
            s.skipped_slow.push(&c.id);
        } else {
            s.cases.push(c);
        }
    }
    s
}

/// Run `cases` on up to `threads` threads; results in the order of `cases`.
pub fn run_cases(cases: &[&Case], threads: usize) -> Vec<CaseResult> {
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<CaseResult>>> = cases.iter().map(|_| Mutex::new(None)).collect();
    let workers = threads.clamp(1, cases.len().max(1));
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(case) = cases.get(i) else { break };
                    let r = case.run();
                    *slots[i]
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(r);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .expect("every case ran")
        })
        .collect()
}

/// The threads to use by default: the machine's parallelism.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toy(id: &str) -> Case {
        let id2 = id.to_string();
        Case::new(id, "", "", move || {
            Ok(vec![Check::new(&id2, 1.0, 1.0, Tolerance::Absolute(0.0), "-")].into())
        })
    }

    #[test]
    fn filter_by_prefix_and_slow_flag() {
        let all = vec![toy("a.x"), toy("a.y").slow(), toy("b.x")];
        let s = select(&all, &[], false);
        assert_eq!(s.cases.len(), 2);
        assert_eq!(s.skipped_slow, vec!["a.y"]);
        let s = select(&all, &["a.".to_string()], true);
        assert_eq!(
            s.cases.iter().map(|c| c.id.as_str()).collect::<Vec<_>>(),
            ["a.x", "a.y"]
        );
        let s = select(&all, &["b".to_string(), "a.y".to_string()], false);
        assert_eq!(s.cases.len(), 1);
        assert_eq!(s.skipped_slow, vec!["a.y"]);
        assert!(select(&all, &["zz".to_string()], true).cases.is_empty());
    }

    #[test]
    fn parallel_runs_keep_the_order() {
        let all: Vec<Case> = (0..7).map(|i| toy(&format!("t.{i}"))).collect();
        let refs: Vec<&Case> = all.iter().collect();
        let r = run_cases(&refs, 3);
        assert_eq!(
            r.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(),
            (0..7).map(|i| format!("t.{i}")).collect::<Vec<_>>()
        );
        assert!(r.iter().all(CaseResult::passed));
    }
}
