//! The fast path for TOML scenarios.
//!
//! The `toml` crate lexes a whole document into token and event vectors before building
//! anything, about 40 bytes of memory per byte of input (a 15 MB file of 200 000 obstacles
//! needs close to 600 MB), and its document tree costs about 10 000 instructions an
//! obstacle table. Here a document is cut at its top-level `[[obstacles]]` headers and the
//! obstacles are read a batch at a time: each batch in the plain one-line form by
//! [`crate::tables`], else by the `toml` crate as a valid TOML document of its own (a run
//! of `[[obstacles]]` tables is one). The rest of the document (the root keys and every
//! other table, in order) is parsed as one more document.
//!
//! This is only an optimisation: whenever the cut is in any doubt, or any part fails to
//! parse, it gives up and the caller parses the whole document as usual, which also gives
//! the error messages their true line numbers.

use serde::Deserialize;

use crate::scenario::{RawObstacle, RawScenario};

/// `[[obstacles]]` tables per batch.
const TABLES_PER_BATCH: usize = 4096;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleBatch {
    obstacles: Vec<RawObstacle>,
}

/// A top-level table header: where its line starts, and whether it is `[[obstacles]]`.
struct Header {
    offset: usize,
    obstacles: bool,
}

/// The raw scenario of `text` parsed in batches, or `None` to parse it whole.
pub(crate) fn parse_toml(text: &str) -> Option<RawScenario> {
    let headers = headers(text)?;
    if !headers.iter().any(|h| h.obstacles) {
        return None;
    }
    let end = |i: usize| headers.get(i + 1).map_or(text.len(), |h| h.offset);
    let mut rest = String::from(&text[..headers[0].offset]);
    let mut obstacles = Vec::new();
    let mut i = 0;
    while i < headers.len() {
        if !headers[i].obstacles {
            rest.push_str(&text[headers[i].offset..end(i)]);
            i += 1;
            continue;
        }
        // A run of [[obstacles]] tables is one contiguous slice: parse it in batches.
        let mut j = i;
        while j < headers.len() && headers[j].obstacles && j - i < TABLES_PER_BATCH {
            j += 1;
        }
        let batch = &text[headers[i].offset..end(j - 1)];
        match crate::tables::obstacle_tables(batch) {
            Some(read) => obstacles.extend(read),
            None => obstacles.extend(toml::from_str::<ObstacleBatch>(batch).ok()?.obstacles),
        }
        i = j;
    }
    let mut raw: RawScenario = toml::from_str(&rest).ok()?;
    if raw.obstacles.is_some() {
        // `obstacles = [...]` besides [[obstacles]]: let the whole parse report it.
        return None;
    }
    raw.obstacles = Some(obstacles);
    Some(raw)
}

/// Every top-level table header, found by a scan that skips strings, comments and
/// multi-line arrays and inline tables. `None` when the scan is unsure.
fn headers(text: &str) -> Option<Vec<Header>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut line_start = true;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'\n' => {
                line_start = true;
                i += 1;
            }
            b' ' | b'\t' | b'\r' => i += 1,
            b'#' => i = line_end(b, i),
            b'"' | b'\'' => {
                i = skip_string(b, i)?;
                line_start = false;
            }
            b'[' if line_start && depth == 0 => {
                let end = line_end(b, i);
                let line = text.get(i..end)?;
                let array = line.starts_with("[[");
                let name = if array {
                    line[2..].split("]]").next()?
                } else {
                    line[1..].split(']').next()?
                };
                let name = name.trim();
                let obstacles = array && name == "obstacles";
                if !obstacles && name.contains("obstacles") {
                    // `[obstacles.x]`, `[["obstacles"]]`...: not worth the risk.
                    return None;
                }
                out.push(Header {
                    offset: i,
                    obstacles,
                });
                i = end;
            }
            b'[' | b'{' => {
                depth += 1;
                line_start = false;
                i += 1;
            }
            b']' | b'}' => {
                depth = depth.checked_sub(1)?;
                line_start = false;
                i += 1;
            }
            _ => {
                line_start = false;
                i += 1;
                // Up to the next byte that can change the scan's state: most of a
                // coast's text is numbers, commas and spaces.
                while i < b.len() && !STATE_BYTES[usize::from(b[i])] {
                    i += 1;
                }
            }
        }
    }
    (depth == 0).then_some(out)
}

/// The bytes that [`headers`] acts on once a line has started: newlines, comments,
/// strings, brackets and braces.
const STATE_BYTES: [bool; 256] = {
    let mut t = [false; 256];
    let special = *b"\n#\"'[]{}";
    let mut k = 0;
    while k < special.len() {
        t[special[k] as usize] = true;
        k += 1;
    }
    t
};

/// The index of the newline ending the line at `i` (or the end of the text).
fn line_end(b: &[u8], i: usize) -> usize {
    b[i..]
        .iter()
        .position(|&c| c == b'\n')
        .map_or(b.len(), |p| i + p)
}

/// The index just after the string starting at `i`, or `None` if it does not end.
fn skip_string(b: &[u8], i: usize) -> Option<usize> {
    let q = b[i];
    let basic = q == b'"';
    let multi = b.get(i..i + 3) == Some(&[q, q, q][..]);
    let mut j = if multi { i + 3 } else { i + 1 };
    while j < b.len() {
        let c = b[j];
        if basic && c == b'\\' {
            j += 2;
            continue;
        }
        if c == b'\n' && !multi {
            return None;
        }
        if c == q {
            if !multi {
                return Some(j + 1);
            }
            if b.get(j..j + 3) == Some(&[q, q, q][..]) {
                // Up to two more quotes may end the content: `""""` closes after one quote.
                let mut k = j + 3;
                while k < b.len() && b[k] == q && k < j + 5 {
                    k += 1;
                }
                return Some(k);
            }
        }
        j += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn offsets(text: &str) -> Option<Vec<(usize, bool)>> {
        headers(text).map(|h| h.iter().map(|h| (h.offset, h.obstacles)).collect())
    }

    #[test]
    fn headers_skip_strings_comments_and_multi_line_values() {
        let text = "name = \"[[obstacles]]\"\n\
                    # [[obstacles]]\n\
                    note = \"\"\"\n[[obstacles]]\n\"\"\"\n\
                    lit = '''\n[x]\n'''\n\
                    arr = [\n[1, 2],\n]\n\
                    [ship]\n\
                    [[obstacles]]\n\
                    kind = \"circle\"\n\
                    [goal]\n\
                    [[ obstacles ]] # comment\n";
        let h = offsets(text).unwrap();
        let found: Vec<(&str, bool)> = h.iter().map(|&(o, ob)| (&text[o..o + 6], ob)).collect();
        assert_eq!(
            found,
            [
                ("[ship]", false),
                ("[[obst", true),
                ("[goal]", false),
                ("[[ obs", true)
            ]
        );
    }

    #[test]
    fn doubtful_documents_are_left_to_the_whole_parse() {
        assert!(offsets("a = \"unclosed\n[[obstacles]]\n").is_none());
        assert!(offsets("a = [\n[[obstacles]]\n").is_none());
        assert!(offsets("[obstacles.extra]\n").is_none());
        assert!(offsets("[[\"obstacles\"]]\n").is_none());
        assert!(offsets("a = ]\n").is_none());
    }

    #[test]
    fn batches_give_the_same_raw_scenario_as_the_whole_parse() {
        use std::fmt::Write;
        let mut text =
            String::from("name = \"batches\"\n[ship]\nposition = [0, 0]\ncourse = 0\nspeed = 10\n");
        for i in 0..(2 * TABLES_PER_BATCH + 17) {
            write!(
                text,
                "[[obstacles]]\nkind = \"circle\"\ncenter = [{i}, 50]\nradius = 0.1\n"
            )
            .unwrap();
            if i == 100 {
                text.push_str("[goal]\nposition = [0, 12]\n");
            }
        }
        text.push_str("[planner]\nseed = 3\n");
        let batched = parse_toml(&text).unwrap();
        let whole: RawScenario = toml::from_str(&text).unwrap();
        assert_eq!(batched, whole);
        assert_eq!(
            whole.obstacles.as_ref().map(Vec::len),
            Some(2 * TABLES_PER_BATCH + 17)
        );
    }

    #[test]
    fn anything_odd_falls_back() {
        let both = "obstacles = []\n[[obstacles]]\nkind = \"circle\"\n";
        assert!(parse_toml(both).is_none());
        assert!(
            parse_toml("[ship]\nspeed = 1\n").is_none(),
            "no obstacles, nothing to gain"
        );
        assert!(parse_toml("[[obstacles]]\nkind = 1\n").is_none());
        assert!(parse_toml("[ship]\n[ship]\n[[obstacles]]\n").is_none());
    }
}
