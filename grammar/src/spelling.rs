//! Suggestions for misspelt names: the known name within a typo's edit distance.

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The known name closest to `name` by edit distance, if close enough to be a typo: at most
/// 2 edits, or a quarter of the known name's length for long names.
pub fn closest<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    known
        .iter()
        .map(|k| (edit_distance(name, k), *k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 4))
        .min()
        .map(|(_, k)| k)
}

#[cfg(test)]
mod tests {
    #[test]
    fn typos_find_their_name_and_strangers_none() {
        let known = ["spring_damper", "torsion", "wheel_rail"];
        assert_eq!(
            super::closest("spring_dampr", &known),
            Some("spring_damper")
        );
        assert_eq!(super::closest("torsoin", &known), Some("torsion"));
        assert_eq!(super::closest("friction", &known), None);
        assert_eq!(super::edit_distance("é×", "e×"), 1);
    }
}
