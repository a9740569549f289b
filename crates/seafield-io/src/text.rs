//! Small text helpers for error messages: one-line escaping, quoting, key suggestions.

/// Longest user text quoted in a message, in characters.
const MAX_QUOTED_CHARS: usize = 60;

/// `s` with every control character escaped, so a message stays on one line.
pub(crate) fn one_line(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_owned();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// A message from another library on one line: lines joined with `; `, controls escaped.
pub(crate) fn join_lines(s: &str) -> String {
    let parts: Vec<&str> = s.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    one_line(&parts.join("; "))
}

/// `s` in double quotes, escaped, shortened to [`MAX_QUOTED_CHARS`] characters.
pub(crate) fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for (i, c) in s.chars().enumerate() {
        if i == MAX_QUOTED_CHARS {
            out.push_str("...");
            break;
        }
        out.extend(c.escape_debug());
    }
    out.push('"');
    out
}

/// A key as written by the user, for a message: escaped and shortened.
pub(crate) fn key(s: &str) -> String {
    let q = quote(s);
    q[1..q.len() - 1].to_owned()
}

/// Levenshtein edit distance between `a` and `b`, counted in characters.
pub(crate) fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = prev[j] + usize::from(ca != cb);
            cur[j + 1] = substitution.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The known name nearest to `unknown`: within an edit distance of 3 (and fewer edits than
/// `unknown` has characters), or one a prefix of the other. `None` when nothing is close.
pub(crate) fn suggest<'a>(unknown: &str, known: &[&'a str]) -> Option<&'a str> {
    // Long inputs are not typos of short names; this also bounds the work.
    if unknown.is_empty() || unknown.len() > 64 {
        return None;
    }
    let lower = unknown.to_lowercase().replace(['-', ' '], "_");
    let len = lower.chars().count();
    let mut best: Option<(usize, &'a str)> = None;
    for &name in known {
        let norm = name.replace('-', "_");
        let d = levenshtein(&lower, &norm);
        let prefix = len >= 2 && (norm.starts_with(&lower) || lower.starts_with(&norm));
        if (d <= 3 && d < len) || prefix {
            // One edit ranks first, then a prefix, then two or three edits.
            let score = if prefix && d > 1 { 3 } else { 2 * d };
            if best.is_none_or(|(s, _)| score < s) {
                best = Some((score, name));
            }
        }
    }
    best.map(|(_, n)| n)
}

/// `a, b, c` from a list of names.
pub(crate) fn list(names: &[&str]) -> String {
    names.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levenshtein_counts_edits() {
        assert_eq!(levenshtein("", ""), 0);
        assert_eq!(levenshtein("abc", ""), 3);
        assert_eq!(levenshtein("", "abc"), 3);
        assert_eq!(levenshtein("planer", "planner"), 1);
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("time_stp", "time_step"), 1);
        assert_eq!(levenshtein("żółw", "zolw"), 3);
    }

    #[test]
    fn suggestions_pick_the_nearest_known_name() {
        let top = ["name", "ship", "goal", "planner", "obstacles", "vessels"];
        assert_eq!(suggest("planer", &top), Some("planner"));
        assert_eq!(suggest("Ship", &top), Some("ship"));
        assert_eq!(suggest("obstacle", &top), Some("obstacles"));
        assert_eq!(suggest("plan", &top), Some("planner"));
        assert_eq!(suggest("foo", &top), None);
        assert_eq!(suggest("x", &top), None);
        assert_eq!(suggest("", &top), None);
        assert_eq!(
            suggest("wallfollow", &["guide", "wall-follow", "random", "none"]),
            Some("wall-follow")
        );
        assert_eq!(
            suggest("wall_follow", &["guide", "wall-follow", "random", "none"]),
            Some("wall-follow")
        );
        assert_eq!(
            suggest(
                "speed_kn",
                &["position", "course", "speed", "max_turn_rate"]
            ),
            Some("speed")
        );
        assert_eq!(suggest(&"a".repeat(10_000), &top), None);
    }

    #[test]
    fn messages_stay_on_one_line() {
        assert_eq!(one_line("a\nb\tc"), "a\\nb\\tc");
        assert_eq!(join_lines("first\n\n  second \n"), "first; second");
        assert_eq!(quote("fast"), "\"fast\"");
        assert_eq!(quote("a\"b\n"), "\"a\\\"b\\n\"");
        assert_eq!(
            quote(&"x".repeat(100)),
            format!("\"{}...\"", "x".repeat(60))
        );
        assert_eq!(key("a\nb"), "a\\nb");
    }
}
