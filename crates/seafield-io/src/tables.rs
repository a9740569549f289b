//! `[[obstacles]]` tables in the plain form read without the `toml` crate.
//!
//! The `toml` crate lexes a document into tokens and events and builds a tree of it before
//! serde sees a value: on a scenario of 3 000 circles that is most of what `seafield plan`
//! spends reading the file (about 10 000 instructions a table). Scenarios that generators
//! write, `seafield generate` among them, put every key of an obstacle on one line of the
//! plainest form:
//!
//! ```toml
//! [[obstacles]]
//! kind = "circle"
//! center = [1.1531, 10.0000]
//! radius = 0.218
//! ```
//!
//! Here such a run of tables is read straight into [`RawObstacle`]s: a bare key of an
//! obstacle, `=`, and a value that is a basic string without escapes, a decimal number, or
//! an array of those (over several lines if need be, as a polygon of a vertex a line is
//! written, with or without a trailing comma). It is only an optimisation, and it never
//! decides anything: whatever is outside that form (a comment, an escape, an inline table,
//! a quoted or dotted key, an underscore or a leading zero in a number, `inf`, a key given
//! twice, a key that is not an obstacle's…) makes it give up, and the `toml` crate reads
//! the same text, with its errors. What it accepts it reads as the `toml` crate does:
//! integers as `i64` then `f64`, floats by `str::parse`. (A polygon of 10⁶ vertices, a
//! vertex a line, had cost 1.6 s and 650 MB in the `toml` crate.)

use crate::scenario::{RawObstacle, RawPoint};

/// The obstacles of `text`, a run of `[[obstacles]]` tables (its first line is a header),
/// or `None` when any line is not of the plain form.
pub(crate) fn obstacle_tables(text: &str) -> Option<Vec<RawObstacle>> {
    let mut out = Vec::new();
    let mut current: Option<RawObstacle> = None;
    let mut c = Cursor {
        s: text,
        b: text.as_bytes(),
        i: 0,
    };
    loop {
        c.blank();
        if c.peek().is_none() {
            break;
        }
        if c.newline() {
            continue;
        }
        if c.b[c.i..].starts_with(b"[[obstacles]]") {
            c.i += "[[obstacles]]".len();
            c.blank();
            c.end_of_line()?;
            out.extend(current.take());
            current = Some(RawObstacle::default());
            continue;
        }
        let o = current.as_mut()?;
        let key_len = c.b[c.i..]
            .iter()
            .take_while(|b| b.is_ascii_lowercase())
            .count();
        let key = &text[c.i..c.i + key_len];
        c.i += key_len;
        c.blank();
        if c.peek() != Some(b'=') {
            return None;
        }
        c.i += 1;
        c.blank();
        match key {
            "kind" => set(&mut o.kind, c.string()?.to_owned())?,
            "center" => set(&mut o.center, c.point()?)?,
            "radius" => set(&mut o.radius, c.number()?)?,
            "vertices" => set(&mut o.vertices, c.array(Cursor::point)?)?,
            "points" => set(&mut o.points, c.array(Cursor::point)?)?,
            "holes" => set(&mut o.holes, c.array(|c| c.array(Cursor::point))?)?,
            _ => return None,
        }
        c.blank();
        c.end_of_line()?;
    }
    out.extend(current);
    // No table at all is not a run of tables.
    (!out.is_empty()).then_some(out)
}

/// 10^0 … 10^15, each exact in an `f64`.
const POWERS_OF_TEN: [f64; 16] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
];

/// Sets a key once: a key given twice is an error of the `toml` crate's to give.
fn set<T>(slot: &mut Option<T>, value: T) -> Option<()> {
    if slot.is_some() {
        return None;
    }
    *slot = Some(value);
    Some(())
}

/// A position in the text.
struct Cursor<'a> {
    s: &'a str,
    b: &'a [u8],
    i: usize,
}

impl<'a> Cursor<'a> {
    fn peek(&self) -> Option<u8> {
        self.b.get(self.i).copied()
    }

    /// Skips spaces and tabs.
    fn blank(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.i += 1;
        }
    }

    /// Steps over a newline (`\n` or `\r\n`, as TOML has them), if one is next.
    fn newline(&mut self) -> bool {
        match self.peek() {
            Some(b'\n') => self.i += 1,
            Some(b'\r') if self.b.get(self.i + 1) == Some(&b'\n') => self.i += 2,
            _ => return false,
        }
        true
    }

    /// The end of a line: a newline, stepped over, or the end of the text.
    fn end_of_line(&mut self) -> Option<()> {
        (self.peek().is_none() || self.newline()).then_some(())
    }

    /// Skips spaces, tabs and newlines: the whitespace TOML allows between an array's
    /// items (comments there are left to the `toml` crate).
    fn blank_lines(&mut self) {
        loop {
            self.blank();
            if !self.newline() {
                return;
            }
        }
    }

    fn digits(&mut self) -> usize {
        let from = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.i += 1;
        }
        self.i - from
    }

    /// A decimal integer or float: `[+-]?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
    fn number(&mut self) -> Option<f64> {
        let from = self.i;
        let negative = self.peek() == Some(b'-');
        if matches!(self.peek(), Some(b'+' | b'-')) {
            self.i += 1;
        }
        let first = self.peek();
        let int_from = self.i;
        let int = self.digits();
        if int == 0 || (int > 1 && first == Some(b'0')) {
            return None;
        }
        let mut float = false;
        let mut frac = 0;
        if self.peek() == Some(b'.') {
            self.i += 1;
            frac = self.digits();
            if frac == 0 {
                return None;
            }
            float = true;
        }
        let exponent = matches!(self.peek(), Some(b'e' | b'E'));
        if exponent {
            self.i += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.i += 1;
            }
            if self.digits() == 0 {
                return None;
            }
            float = true;
        }
        if float && !exponent {
            // Clinger's fast path, as `str::parse` takes it too: at most 15 digits are an
            // exact integer m, 10^frac is exact, and one division rounds m / 10^frac
            // correctly, which is the correctly rounded value of the literal.
            if int + frac <= 15 {
                let mut m: u64 = 0;
                for &d in self.b[int_from..self.i].iter().filter(|&&d| d != b'.') {
                    m = 10 * m + u64::from(d - b'0');
                }
                let v = m as f64 / POWERS_OF_TEN[frac];
                return Some(if negative { -v } else { v });
            }
        }
        // ASCII at char boundaries of the line.
        let literal = &self.s[from..self.i];
        if float {
            // The toml crate refuses a float that overflows: let it say so.
            literal.parse::<f64>().ok().filter(|v| v.is_finite())
        } else if int <= 18 {
            literal.parse::<i64>().ok().map(|v| v as f64)
        } else {
            None
        }
    }

    /// A basic string without escapes or control characters.
    fn string(&mut self) -> Option<&'a str> {
        if self.peek() != Some(b'"') {
            return None;
        }
        let from = self.i + 1;
        let mut j = from;
        loop {
            match *self.b.get(j)? {
                b'"' => break,
                b'\\' | 0x7f => return None,
                c if c < 0x20 && c != b'\t' => return None,
                _ => j += 1,
            }
        }
        self.i = j + 1;
        // Cut at ASCII quotes of a `str`: char boundaries.
        self.s.get(from..j)
    }

    /// `[` items `]`, on one line or over several (a polygon of a vertex a line), with or
    /// without a trailing comma.
    fn array<T>(&mut self, mut item: impl FnMut(&mut Self) -> Option<T>) -> Option<Vec<T>> {
        if self.peek() != Some(b'[') {
            return None;
        }
        self.i += 1;
        self.blank_lines();
        let mut out = Vec::new();
        if self.peek() == Some(b']') {
            self.i += 1;
            return Some(out);
        }
        loop {
            out.push(item(self)?);
            self.blank_lines();
            match self.peek()? {
                b',' => {
                    self.i += 1;
                    self.blank_lines();
                    if self.peek() == Some(b']') {
                        self.i += 1;
                        return Some(out);
                    }
                }
                b']' => {
                    self.i += 1;
                    return Some(out);
                }
                _ => return None,
            }
        }
    }

    /// A position as `[x, y]` (any count of numbers, as the typed parse reads it).
    fn point(&mut self) -> Option<RawPoint> {
        // `[x, y]` read straight into a pair; anything else through the general array.
        let from = self.i;
        if let Some(pair) = self.pair() {
            return Some(pair);
        }
        self.i = from;
        self.array(Cursor::number).map(RawPoint::of_numbers)
    }

    /// `[x, y]` exactly, or `None` (the cursor then anywhere within it).
    fn pair(&mut self) -> Option<RawPoint> {
        if self.peek() != Some(b'[') {
            return None;
        }
        self.i += 1;
        self.blank_lines();
        let x = self.number()?;
        self.blank_lines();
        if self.peek() != Some(b',') {
            return None;
        }
        self.i += 1;
        self.blank_lines();
        let y = self.number()?;
        self.blank_lines();
        if self.peek() != Some(b']') {
            return None;
        }
        self.i += 1;
        Some(RawPoint::Pair(x, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, PartialEq, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Tables {
        obstacles: Vec<RawObstacle>,
    }

    fn by_toml(text: &str) -> Option<Vec<RawObstacle>> {
        toml::from_str::<Tables>(text).ok().map(|t| t.obstacles)
    }

    #[test]
    fn plain_tables_read_as_the_toml_crate_reads_them() {
        let text = "[[obstacles]]\nkind = \"circle\"\ncenter = [1.1531, -10.0000]\nradius = 0.218\n\
                    \n  [[obstacles]]  \r\nkind=\"polygon\"\r\n\tvertices = [ [0, 0], [1e1, 0],[+10, 1.5E-3] ]\n\
                    holes = [[[1, 2], [3, 4]], []]\n\
                    [[obstacles]]\nkind = \"line\"\npoints = [[0.1, 0.2], [0.3, 0.30000000000000004]]\n\
                    [[obstacles]]\nkind = \"circ\u{e9}\"\ncenter = [1, 2, 3]\nradius = -0\n\
                    [[obstacles]]\n";
        let fast = obstacle_tables(text).unwrap();
        assert_eq!(fast.len(), 5);
        assert_eq!(Some(fast), by_toml(text));
        assert_eq!(
            obstacle_tables("[[obstacles]]\nradius = 123456789012345678\n"),
            by_toml("[[obstacles]]\nradius = 123456789012345678\n")
        );
    }

    #[test]
    fn arrays_over_several_lines_read_as_the_toml_crate_reads_them() {
        let text = "[[obstacles]]\nkind = \"polygon\"\nvertices = [\n  [0, 0],\n  [10, 0],\r\n  [\n10,\n 1\n],\n]\n\
                    holes = [\n\n[[1, 0.2], [3, 0.2], [3, 0.4],],\n]\n\
                    [[obstacles]]\nkind = \"line\"\npoints = [[0.1, 0.2],\n[0.3, 0.4]]\ncenter = [1, 2,]\n";
        let fast = obstacle_tables(text).unwrap();
        assert_eq!(fast.len(), 2);
        assert_eq!(fast[0].vertices.as_ref().map(Vec::len), Some(3));
        assert_eq!(Some(fast), by_toml(text));
    }

    #[test]
    fn anything_else_is_left_to_the_toml_crate() {
        for odd in [
            "[[obstacles]]\nradius = 1 # a comment\n",
            "[[obstacles]]\ncenter = [1, # x\n2]\n",
            "[[obstacles]]\ncenter = [1\n2]\n",
            "[[obstacles]]\ncenter = [1, 2,,]\n",
            "[[obstacles]]\ncenter = [,]\n",
            "[[obstacles]]\ncenter = [1,\r2]\n",
            "[[obstacles]]\ncenter =\n[1, 2]\n",
            "[[obstacles]]\nkind = \"ci\\u0072cle\"\n",
            "[[obstacles]]\nkind = 'circle'\n",
            "[[obstacles]]\ncenter = { lat = 1, lon = 2 }\n",
            "[[obstacles]]\n\"kind\" = \"circle\"\n",
            "[[obstacles]]\ncenter.x = 1\n",
            "[[obstacles]]\nradius = 1_000\n",
            "[[obstacles]]\nradius = 01\n",
            "[[obstacles]]\nradius = 1.\n",
            "[[obstacles]]\nradius = .5\n",
            "[[obstacles]]\nradius = inf\n",
            "[[obstacles]]\nradius = 1e999\n",
            "[[obstacles]]\nradius = 0x10\n",
            "[[obstacles]]\nradius = 1234567890123456789\n",
            "[[obstacles]]\nradius = 1\nradius = 2\n",
            "[[obstacles]]\nspeed = 1\n",
            "[[obstacles]]\nkind = \"circle\" \"x\"\n",
            "[[obstacles]]\nkind = \"a\u{7}b\"\n",
            "[[obstacles]]\nradius = 1\rcenter = [0, 0]\n",
            "[[ obstacles ]]\nradius = 1\n",
            "[[obstacles]] # first\nradius = 1\n",
            "radius = 1\n",
            "[[obstacles]]\ncenter = [1, \"2\"]\n",
            "[[obstacles]]\nradius = [1]\n",
        ] {
            assert!(obstacle_tables(odd).is_none(), "{odd:?}");
        }
        // Each of those the toml crate reads or refuses itself; either way the same as
        // before.
        assert!(by_toml("[[obstacles]]\nradius = 1 # a comment\n").is_some());
        assert!(by_toml("[[obstacles]]\nradius = 1e999\n").is_none());
    }

    #[test]
    fn never_disagrees_with_the_toml_crate() {
        // Every prefix of plain tables, and byte flips in them: whenever the plain reading
        // answers, the toml crate gives the same.
        let doc = "[[obstacles]]\nkind = \"circle\"\ncenter = [1.25, -10.5e1]\nradius = 0.218\n\
                   [[obstacles]]\nkind = \"polygon\"\nvertices = [[0, 0], [10, 0], [10, 1]]\n\
                   holes = [[[1, 0.2], [3, 0.2], [3, 0.4]]]\n\
                   [[obstacles]]\nkind = \"line\"\npoints = [\n  [0, 1],\n  [2, 3],\n]\n";
        let mut answered = 0;
        let mut check = |text: &str| {
            if let Some(fast) = obstacle_tables(text) {
                assert_eq!(Some(fast), by_toml(text), "{text:?}");
                answered += 1;
            }
        };
        for cut in 0..=doc.len() {
            check(&doc[..cut]);
        }
        let mut state = 0x9e37_79b9_u32;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let mut d = doc.as_bytes().to_vec();
            let i = state as usize % d.len();
            d[i] = b"0123456789.,-+eE[] \t\"=\n#xa_"[(state >> 8) as usize % 27];
            if let Ok(text) = std::str::from_utf8(&d) {
                check(text);
            }
        }
        assert!(answered > 1000, "{answered}");
    }

    #[test]
    fn decimals_read_to_the_same_bits_as_the_toml_crate_reads_them() {
        // Up to 15 digits by one division, more by str::parse: the same f64 either way.
        use std::fmt::Write;
        let mut state = 0x1234_5678_9abc_def1_u64;
        let mut text = String::new();
        for k in 0..3000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let digits = 1 + (state % 19) as u32;
            let m = (state >> 8) % 10u64.pow(digits.min(18));
            let frac = (state >> 3) as usize % (digits as usize + 1);
            let s = format!("{m:0>width$}", width = frac + 1);
            let (int, dec) = s.split_at(s.len() - frac);
            let sign = ["", "-", "+"][k % 3];
            let lit = if frac == 0 {
                format!("{sign}{int}.0")
            } else {
                format!("{sign}{int}.{dec}")
            };
            write!(text, "[[obstacles]]\nradius = {lit}\n").unwrap();
        }
        let fast = obstacle_tables(&text).unwrap();
        let slow = by_toml(&text).unwrap();
        for (f, t) in fast.iter().zip(&slow) {
            assert_eq!(f.radius.map(f64::to_bits), t.radius.map(f64::to_bits));
        }
        assert_eq!(fast.len(), 3000);
    }
}
