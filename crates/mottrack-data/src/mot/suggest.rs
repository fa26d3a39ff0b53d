//! Suggestions for a name that was not found: the known names that start with it
//! (`MOT17-09` -> `MOT17-09-DPM`, `MOT17-09-FRCNN`, `MOT17-09-SDP`), else the nearest ones by
//! edit distance (case-insensitive: those at the smallest distance), at most a few.

/// At most this many suggestions are made.
const MAX_SUGGESTIONS: usize = 5;

/// The names in `known` closest to `wanted`, best first (empty when none is close).
pub fn nearest<'a>(wanted: &str, known: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let wanted_lower = wanted.to_ascii_lowercase();
    let known: Vec<&str> = known.into_iter().collect();
    let mut prefixed: Vec<String> = known
        .iter()
        .filter(|k| k.to_ascii_lowercase().starts_with(&wanted_lower) && k.len() > wanted.len())
        .map(|k| k.to_string())
        .collect();
    if !prefixed.is_empty() {
        prefixed.sort();
        prefixed.dedup();
        prefixed.truncate(MAX_SUGGESTIONS);
        return prefixed;
    }
    let limit = (wanted.len() / 3).max(2);
    let mut scored: Vec<(usize, &str)> = known
        .iter()
        .map(|k| (distance(&wanted_lower, &k.to_ascii_lowercase()), *k))
        .filter(|(d, _)| *d <= limit)
        .collect();
    scored.sort();
    scored.dedup();
    let best = scored.first().map_or(0, |(d, _)| *d);
    scored.into_iter().filter(|(d, _)| *d == best).take(MAX_SUGGESTIONS).map(|(_, k)| k.to_string()).collect()
}

/// `" (did you mean A, B?)"`, or an empty string without suggestions.
pub fn did_you_mean(suggestions: &[String]) -> String {
    if suggestions.is_empty() { String::new() } else { format!(" (did you mean {}?)", suggestions.join(", ")) }
}

/// Levenshtein distance over bytes.
pub fn distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    for (i, &x) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, &y) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(x != y);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_first_then_edit_distance() {
        let known = ["MOT17-09-DPM", "MOT17-09-FRCNN", "MOT17-09-SDP", "MOT17-02-DPM"];
        assert_eq!(nearest("MOT17-09", known), ["MOT17-09-DPM", "MOT17-09-FRCNN", "MOT17-09-SDP"]);
        assert_eq!(nearest("MOT16-2", ["MOT16-02", "MOT16-04", "MOT16-13"]), ["MOT16-02"]);
        assert_eq!(nearest("MOT16-3", ["MOT16-02", "MOT16-04"]), ["MOT16-02", "MOT16-04"]);
        assert_eq!(nearest("basline", ["baseline", "dice", "dice-memory"]), ["baseline"]);
        assert!(nearest("zzzzzz", ["baseline"]).is_empty());
        assert_eq!(distance("kitten", "sitting"), 3);
    }
}
