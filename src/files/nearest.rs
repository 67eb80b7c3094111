//! "Did you mean …": the valid names nearest to a mistyped one, by edit distance.

/// The Levenshtein distance of `a` and `b` (letter case ignored).
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

/// The candidates nearest to `name` (at most three, nearest first) within a distance that
/// a typo makes: a third of the name's length, at least 2 — or a candidate that contains
/// the name or is contained in it (`cone` → `cone_step`).
pub fn nearest<'a>(name: &str, candidates: &[&'a str]) -> Vec<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    let lower = name.to_lowercase();
    let mut scored: Vec<(usize, &str)> = candidates
        .iter()
        .map(|c| {
            let d = distance(name, c);
            let contains =
                lower.len() >= 3 && (c.to_lowercase().contains(&lower) || lower.contains(&c.to_lowercase()));
            (if contains { d.min(limit) } else { d }, *c)
        })
        .filter(|(d, _)| *d <= limit)
        .collect();
    scored.sort();
    scored.into_iter().take(3).map(|(_, c)| c).collect()
}

/// " (did you mean `a` or `b`?)", or nothing when no candidate is near.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> String {
    match nearest(name, candidates).as_slice() {
        [] => String::new(),
        [one] => format!(" (did you mean `{one}`?)"),
        more => format!(
            " (did you mean {}?)",
            more.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(" or ")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_find_the_name_meant_and_nonsense_finds_nothing() {
        let names = ["texture", "bump", "parallax", "relief", "cone_step", "relaxed_cone"];
        assert_eq!(nearest("bmup", &names), ["bump"]);
        assert_eq!(nearest("releif", &names), ["relief"]);
        assert_eq!(nearest("cone", &names)[0], "cone_step");
        assert!(nearest("xyzzy", &names).is_empty());
        assert_eq!(did_you_mean("bmup", &names), " (did you mean `bump`?)");
        assert_eq!(distance("kitten", "sitting"), 3);
    }
}
