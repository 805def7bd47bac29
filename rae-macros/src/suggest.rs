//! "Did you mean": the one place a name that resolved to nothing is compared with the names it
//! could have been, and where a declaration given twice says where the first one is.
//!
//! Every stage that resolves a name (a state variable, command, task, goal, type, object,
//! symbol, local, attribute, clause keyword or declaration macro) calls [`hint`] with the names
//! that were valid at that point, so a misspelling is answered the same way everywhere.

use proc_macro2::Span;

/// The edit distance between `a` and `b`: insertions, deletions, substitutions and swaps of two
/// neighbouring characters each count one (optimal string alignment).
pub fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Three rows: two back (for swaps), one back, and the one being filled.
    let mut back2 = vec![0usize; b.len() + 1];
    let mut back: Vec<usize> = (0..=b.len()).collect();
    let mut row = vec![0usize; b.len() + 1];
    for i in 1..=a.len() {
        row[0] = i;
        for j in 1..=b.len() {
            let same = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (back[j] + 1).min(row[j - 1] + 1).min(back[j - 1] + same);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(back2[j - 2] + 1);
            }
            row[j] = d;
        }
        std::mem::swap(&mut back2, &mut back);
        std::mem::swap(&mut back, &mut row);
    }
    back[b.len()]
}

/// How far a name may be from one it was meant to be: one edit for short names, a third of
/// the length for long ones.
/// Names of one or two letters get no suggestion but a change of case: any other one-letter
/// name is one edit away.
fn reach(name: &str) -> usize {
    match name.chars().count() {
        0..=2 => 0,
        n => (n / 3).max(1),
    }
}

/// The candidate nearest to `name` within reach, the first in `candidates` on a tie; never `name`
/// itself. Names that differ only in case are nearest of all.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    let mut best: Option<(usize, &'a str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = if c.to_lowercase() == lower {
            0
        } else {
            distance(name, c)
        };
        if d <= reach(name) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// `"; did you mean `x`?"` when a candidate is near `name`, else nothing: appended to the
/// message about the unknown name.
pub fn hint<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    match closest(name, candidates) {
        Some(c) => format!("; did you mean `{c}`?"),
        None => String::new(),
    }
}

/// [`hint`], or `otherwise` (the message's usual advice) when no candidate is near: a
/// misspelling is answered with the name meant, not with how to declare a new one.
pub fn hint_or<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    otherwise: &str,
) -> String {
    match closest(name, candidates) {
        Some(c) => format!("; did you mean `{c}`?"),
        None => otherwise.to_string(),
    }
}

/// The line `span` starts on, inside a macro expansion (unit tests run outside one).
pub fn line(span: Span) -> Option<usize> {
    proc_macro::is_available().then(|| span.unwrap().line())
}

/// `"the first is on line N"` for a declaration given again: what the error on the second says
/// about the first.
pub fn first_at(first: Span) -> String {
    match line(first) {
        Some(n) => format!("the first is on line {n}"),
        None => "the first is above".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_and_swaps_count_one_each() {
        assert_eq!(distance("unknown", "unknown"), 0);
        assert_eq!(distance("unknwn", "unknown"), 1);
        assert_eq!(distance("unkonwn", "unknown"), 1, "a swap is one edit");
        assert_eq!(distance("move", "mvoe_to"), 4);
        assert_eq!(distance("", "abc"), 3);
    }

    #[test]
    fn the_nearest_within_reach_is_suggested_and_never_the_name_itself() {
        let names = ["move_to", "take", "put", "unknown"];
        assert_eq!(closest("mvoe_to", names), Some("move_to"));
        assert_eq!(closest("tkae", names), Some("take"));
        assert_eq!(closest("Take", names), Some("take"));
        assert_eq!(closest("take", names), None);
        assert_eq!(closest("look", names), None, "too far from every name");
        assert_eq!(hint("unknwn", names), "; did you mean `unknown`?");
        assert_eq!(hint("zzz", names), "");
        assert_eq!(
            closest("l", ["r", "L"]),
            Some("L"),
            "short names: case only"
        );
        assert_eq!(hint_or("pt", names, "; declare it"), "; declare it");
    }

    #[test]
    fn a_tie_goes_to_the_first_declared() {
        assert_eq!(closest("loc3", ["loc1", "loc2"]), Some("loc1"));
    }
}
