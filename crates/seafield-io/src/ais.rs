//! AIS targets from NMEA 0183 `!AIVDM` / `!AIVDO` sentences, and their place in a
//! scenario's local plane.
//!
//! [`read_ais`] (or an [`AisDecoder`] fed line by line) keeps, per MMSI, the latest
//! position report (message types 1, 2, 3 and 18) and the static data (types 5 and 24:
//! name, call sign, dimensions). [`targets_in_frame`] turns them into
//! [`seafield::Vessel`]s in a [`Frame`], dead-reckoned to a given time.
//!
//! # What is checked before decoding
//! Decoding is done by the `nmea-parser` crate; every line is checked first, so that a bad
//! line is **skipped and counted, never fatal** and never decoded into wrong values:
//! - an optional NMEA 4.0 tag block `\…*hh\` in front (its checksum is checked; `c:` gives
//!   the receive time in UNIX seconds, or milliseconds when above 10¹¹);
//! - the sentence `!ccVDM` or `!ccVDO` with exactly seven fields and a checksum `*hh`
//!   that matches (a sentence without one is refused: a cut line must not pass);
//! - fragment count 1–9 and number, sequence id, a payload of AIS 6-bit characters only
//!   and a fill of 0–5 bits;
//! - multi-sentence messages (a type 5 spans two) are assembled here, fragments in order,
//!   keyed by talker kind (VDM/VDO) and sequential message id; a message whose fragments
//!   do not all arrive, in order, is skipped with all its lines;
//! - the assembled payload is long enough for its type (168 bits for 1, 2, 3 and 18, 420
//!   for 5, 160 for 24), since a short one would decode as zeros;
//! - positions outside ±90° / ±180° are "not available", as are COG ≥ 360° and SOG
//!   102.3 kn.
//!
//! Other valid sentences (other message types, other NMEA sentences, reports without a
//! position) are *ignored*, not skipped. Every line is counted once: `lines = used +
//! ignored + skipped`.
//!
//! Type 24 comes in two parts (A: name; B: call sign, dimensions); the crate returns them
//! once both have arrived. Type 5's ETA is not used: it is set to "not available" before
//! decoding, since the crate refuses a whole message whose ETA is not a calendar date.
//!
//! # Latest report
//! A report replaces the previous one of the same MMSI unless both have a receive time
//! and the new one is older. Without receive times, the input order decides.
//!
//! # Units
//! Degrees (latitude north, longitude east, courses true), knots, metres for the ship's
//! dimensions as AIS gives them, seconds; local positions Nm.

use std::collections::{BTreeMap, HashMap};
use std::io::BufRead;

use nmea_parser::{NmeaParser, ParsedMessage};
use seafield::frame::{METRES_PER_NM, geodesic_destination};
use seafield::{Frame, Vessel};

/// How many skipped lines are kept with their reason in [`AisRead::first_skips`].
pub const MAX_REASONS: usize = 10;

/// Why a line was skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SkipKind {
    /// An empty (or blank) line.
    Empty,
    /// Not valid UTF-8 text.
    NotText,
    /// Not an NMEA sentence (`!` or `$` after an optional tag block).
    NotNmea,
    /// A tag block that is not closed or whose checksum does not match.
    BadTagBlock,
    /// No `*hh` checksum at the end (a truncated line, typically).
    NoChecksum,
    /// The checksum does not match.
    BadChecksum,
    /// The wrong number of fields, or a field that cannot be read.
    Malformed,
    /// A payload with characters outside the AIS 6-bit set, or empty.
    BadPayload,
    /// The payload is too short for its message type.
    Truncated,
    /// A fragment that does not follow the previous one of its message.
    FragmentOrder,
    /// A message whose remaining fragments never came.
    Incomplete,
    /// `nmea-parser` refused the message.
    Decode,
}

/// A skipped line and why.
///
/// # Units
/// `line` is 1-based.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// Line number, 1-based (for a multi-sentence message, its first line).
    pub line: usize,
    /// The reason.
    pub kind: SkipKind,
    /// A few words of detail.
    pub detail: String,
}

/// The latest position report of a target.
///
/// # Units
/// Degrees, knots, seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct AisPosition {
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Speed over ground, knots; `None` when not available.
    pub sog_kn: Option<f64>,
    /// Course over ground, degrees true, `[0, 360)`; `None` when not available.
    pub cog_deg: Option<f64>,
    /// True heading, degrees; `None` when not available.
    pub heading_deg: Option<f64>,
    /// The message type: 1, 2, 3 or 18.
    pub message_type: u8,
    /// The UTC second of the report (0–59) as transmitted; `None` when not available.
    pub utc_second: Option<u8>,
    /// Receive time from the tag block, UNIX seconds; `None` when the line had none.
    pub time_s: Option<f64>,
    /// Line of the report, 1-based.
    pub line: usize,
}

impl AisPosition {
    /// Where the target is `dt_s` seconds after this report, dead-reckoned on a geodesic
    /// along COG at SOG ([`geodesic_destination`]); `None` when SOG or COG is not
    /// available. Negative `dt_s` goes back.
    ///
    /// # Units
    /// Seconds in; degrees `(lat, lon)` out.
    pub fn extrapolate(&self, dt_s: f64) -> Option<(f64, f64)> {
        let (sog, cog) = (self.sog_kn?, self.cog_deg?);
        Some(geodesic_destination(
            self.lat_deg,
            self.lon_deg,
            cog,
            seafield::units::distance_nm(sog, dt_s),
        ))
    }

    /// Where the target is at UNIX time `t_s`; `None` when the report has no receive time
    /// or no SOG/COG.
    ///
    /// # Units
    /// Seconds in; degrees out.
    pub fn at_time(&self, t_s: f64) -> Option<(f64, f64)> {
        self.extrapolate(t_s - self.time_s?)
    }
}

/// Static data of a target (types 5 and 24).
///
/// # Units
/// Metres, from the reference point (the GNSS antenna) to each side of the hull.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AisStatic {
    /// The ship's name, trimmed; `None` when not transmitted.
    pub name: Option<String>,
    /// Call sign.
    pub call_sign: Option<String>,
    /// Reference point to bow (A), m; `None` when 0 (not available). 511 means 511 or more.
    pub to_bow_m: Option<u16>,
    /// Reference point to stern (B), m.
    pub to_stern_m: Option<u16>,
    /// Reference point to port side (C), m. 63 means 63 or more.
    pub to_port_m: Option<u16>,
    /// Reference point to starboard side (D), m.
    pub to_starboard_m: Option<u16>,
}

impl AisStatic {
    /// Length overall A + B, m, when both are known.
    pub fn length_m(&self) -> Option<f64> {
        Some(f64::from(self.to_bow_m?) + f64::from(self.to_stern_m?))
    }

    /// Beam C + D, m, when both are known.
    pub fn beam_m(&self) -> Option<f64> {
        Some(f64::from(self.to_port_m?) + f64::from(self.to_starboard_m?))
    }

    /// The radius about the reference point (where the position is reported) of a circle
    /// holding the hull's rectangle: `hypot(max(A, B), max(C, D))`, when all four are known.
    ///
    /// # Units
    /// Nm.
    pub fn radius_nm(&self) -> Option<f64> {
        let along = self.to_bow_m?.max(self.to_stern_m?);
        let across = self.to_port_m?.max(self.to_starboard_m?);
        Some(f64::from(along).hypot(f64::from(across)) / METRES_PER_NM)
    }

    fn merge(&mut self, newer: AisStatic) {
        fn take<T>(old: &mut Option<T>, new: Option<T>) {
            if new.is_some() {
                *old = new;
            }
        }
        take(&mut self.name, newer.name);
        take(&mut self.call_sign, newer.call_sign);
        take(&mut self.to_bow_m, newer.to_bow_m);
        take(&mut self.to_stern_m, newer.to_stern_m);
        take(&mut self.to_port_m, newer.to_port_m);
        take(&mut self.to_starboard_m, newer.to_starboard_m);
    }
}

/// One ship seen on AIS.
#[derive(Clone, Debug, PartialEq)]
pub struct AisTarget {
    /// Maritime Mobile Service Identity.
    pub mmsi: u32,
    /// Reported by own ship's transponder (`!AIVDO`).
    pub own_vessel: bool,
    /// The latest position report with a position; `None` if only static data came.
    pub position: Option<AisPosition>,
    /// Static data, merged over every type 5 and 24 received.
    pub static_data: Option<AisStatic>,
}

impl AisTarget {
    /// The name from the static data.
    pub fn name(&self) -> Option<&str> {
        self.static_data.as_ref()?.name.as_deref()
    }
}

/// What a read found.
#[derive(Clone, Debug, PartialEq)]
pub struct AisRead {
    /// Targets by increasing MMSI.
    pub targets: Vec<AisTarget>,
    /// Lines read.
    pub lines: usize,
    /// Lines that went into a target.
    pub used: usize,
    /// Valid lines of no use here (other message types or sentences, no position).
    pub ignored: usize,
    /// Lines skipped as broken.
    pub skipped: usize,
    /// The first [`MAX_REASONS`] skipped lines with their reasons.
    pub first_skips: Vec<Skipped>,
}

/// Why AIS data could not be read at all (broken lines are not errors: they are skipped).
#[derive(Debug, thiserror::Error)]
pub enum AisError {
    /// The reader failed.
    #[error("reading AIS data: {0}")]
    Io(#[from] std::io::Error),
    /// A line that runs on for more than [`MAX_AIS_RUN_BYTES`] without a newline: not a
    /// log of sentences (an endless source such as `/dev/zero` would be read for ever).
    #[error("not AIS text: line {line} runs on for more than {} MiB without a newline", MAX_AIS_RUN_BYTES >> 20)]
    RunOn {
        /// The line, 1-based.
        line: usize,
    },
}

/// The most bytes one line may run on for ([`AisError::RunOn`]).
pub const MAX_AIS_RUN_BYTES: usize = 1 << 20;

/// The longest line read whole, bytes: an NMEA sentence is at most 82 characters, a tag
/// block adds a few dozen. A longer line is skipped as [`SkipKind::Malformed`], read in
/// pieces of this size, so that no line costs more memory than this.
pub const MAX_AIS_LINE_BYTES: usize = 4096;

/// Reads every line of `text` (see the module's documentation).
pub fn read_ais(text: &str) -> AisRead {
    let mut d = AisDecoder::new();
    for line in text.lines() {
        d.push_line(line);
    }
    d.finish()
}

/// Reads every line of `reader`; a line that is not UTF-8 is skipped, not an error.
///
/// # Errors
/// Only an I/O error of the reader.
pub fn read_ais_from(mut reader: impl BufRead) -> Result<AisRead, AisError> {
    let mut d = AisDecoder::new();
    let mut buf = Vec::new();
    // The next piece of a line, at most MAX_AIS_LINE_BYTES; `Ok(false)` at the end.
    let mut piece = |buf: &mut Vec<u8>| -> Result<bool, AisError> {
        buf.clear();
        let limit = MAX_AIS_LINE_BYTES as u64;
        Ok(std::io::Read::take(&mut reader, limit).read_until(b'\n', buf)? > 0)
    };
    loop {
        if !piece(&mut buf)? {
            break;
        }
        if buf.len() == MAX_AIS_LINE_BYTES && !buf.ends_with(b"\n") {
            d.lines += 1;
            let line = d.lines;
            let mut run = buf.len();
            while piece(&mut buf)? && !buf.ends_with(b"\n") {
                run += buf.len();
                if run > MAX_AIS_RUN_BYTES {
                    return Err(AisError::RunOn { line });
                }
            }
            d.skip(
                line,
                1,
                SkipKind::Malformed,
                format!("longer than {MAX_AIS_LINE_BYTES} bytes"),
            );
            continue;
        }
        match std::str::from_utf8(&buf) {
            Ok(s) => d.push_line(s.trim_end_matches(['\n', '\r'])),
            Err(_) => {
                d.lines += 1;
                d.skip(d.lines, 1, SkipKind::NotText, "not UTF-8".into());
            }
        }
    }
    Ok(d.finish())
}

/// A message being assembled from its fragments.
struct Partial {
    count: u8,
    next: u8,
    payload: String,
    fill: u8,
    first_line: usize,
    lines: usize,
    time_s: Option<f64>,
}

/// The decoder behind [`read_ais`]: feed it lines, then [`finish`](AisDecoder::finish).
pub struct AisDecoder {
    parser: NmeaParser,
    pending: HashMap<(bool, String), Partial>,
    targets: BTreeMap<u32, AisTarget>,
    lines: usize,
    used: usize,
    ignored: usize,
    skipped: usize,
    first_skips: Vec<Skipped>,
}

impl Default for AisDecoder {
    fn default() -> Self {
        Self::new()
    }
}

fn xor(s: &str) -> u8 {
    s.bytes().fold(0, |a, b| a ^ b)
}

/// `*hh` at the end of `s`: the body before it and the checksum.
fn split_checksum(s: &str) -> Option<(&str, u8)> {
    let star = s.rfind('*')?;
    let hex = &s[star + 1..];
    if hex.len() != 2 {
        return None;
    }
    Some((&s[..star], u8::from_str_radix(hex, 16).ok()?))
}

/// The 6-bit value of an AIS payload character, or `None` outside the set.
fn sixbit(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'W' => Some(c - 48),
        b'`'..=b'w' => Some(c - 56),
        _ => None,
    }
}

fn armor(v: u8) -> char {
    char::from(if v < 40 { v + 48 } else { v + 56 })
}

/// Type 5's ETA (bits 274–293) set to "not available" (month 0, day 0, hour 24, minute 60).
fn clear_eta(payload: &str) -> String {
    let mut bits: Vec<bool> = payload
        .bytes()
        .filter_map(sixbit)
        .flat_map(|v| (0..6).rev().map(move |i| (v >> i) & 1 == 1))
        .collect();
    let mut put = |start: usize, len: usize, value: u32| {
        for i in 0..len {
            if let Some(b) = bits.get_mut(start + i) {
                *b = (value >> (len - 1 - i)) & 1 == 1;
            }
        }
    };
    put(274, 4, 0);
    put(278, 5, 0);
    put(283, 5, 24);
    put(288, 6, 60);
    bits.chunks(6)
        .map(|c| armor(c.iter().fold(0u8, |a, &b| (a << 1) | u8::from(b)) << (6 - c.len())))
        .collect()
}

fn min_bits(message_type: u8) -> Option<usize> {
    match message_type {
        1..=3 | 18 => Some(168),
        5 => Some(420),
        24 => Some(160),
        _ => None,
    }
}

/// The receive time of a tag block's `c:` parameter.
fn tag_time(tag: &str) -> Option<f64> {
    tag.split(',').find_map(|kv| {
        let v: f64 = kv.strip_prefix("c:")?.parse().ok()?;
        Some(if v > 1e11 { v / 1000.0 } else { v })
    })
}

impl AisDecoder {
    /// An empty decoder.
    pub fn new() -> AisDecoder {
        AisDecoder {
            parser: NmeaParser::new(),
            pending: HashMap::new(),
            targets: BTreeMap::new(),
            lines: 0,
            used: 0,
            ignored: 0,
            skipped: 0,
            first_skips: Vec::new(),
        }
    }

    fn skip(&mut self, line: usize, lines: usize, kind: SkipKind, detail: String) {
        self.skipped += lines;
        if self.first_skips.len() < MAX_REASONS {
            self.first_skips.push(Skipped { line, kind, detail });
        }
    }

    /// Reads one line (without its line end).
    pub fn push_line(&mut self, raw: &str) {
        self.lines += 1;
        let n = self.lines;
        if let Err((kind, detail)) = self.line(raw, n) {
            self.skip(n, 1, kind, detail);
        }
    }

    fn line(&mut self, raw: &str, n: usize) -> Result<(), (SkipKind, String)> {
        let mut s = raw.trim();
        if s.is_empty() {
            return Err((SkipKind::Empty, "empty line".into()));
        }
        let mut time_s = None;
        if let Some(rest) = s.strip_prefix('\\') {
            let end = rest
                .find('\\')
                .ok_or((SkipKind::BadTagBlock, "unclosed tag block".into()))?;
            let tag = &rest[..end];
            let (body, sum) = split_checksum(tag)
                .ok_or((SkipKind::BadTagBlock, "tag block without checksum".into()))?;
            if xor(body) != sum {
                return Err((SkipKind::BadTagBlock, "tag block checksum".into()));
            }
            time_s = tag_time(body);
            s = &rest[end + 1..];
        }
        if !s.starts_with(['!', '$']) {
            return Err((SkipKind::NotNmea, "not an NMEA sentence".into()));
        }
        let (body, sum) = split_checksum(s).ok_or((SkipKind::NoChecksum, "no *hh".into()))?;
        let body = &body[1..];
        let computed = xor(body);
        if computed != sum {
            return Err((
                SkipKind::BadChecksum,
                format!("checksum {sum:02X}, computed {computed:02X}"),
            ));
        }
        let fields: Vec<&str> = body.split(',').collect();
        let kind = fields[0];
        let own = match kind.get(2..) {
            Some("VDM") if kind.len() == 5 => false,
            Some("VDO") if kind.len() == 5 => true,
            _ => {
                self.ignored += 1;
                return Ok(());
            }
        };
        let malformed = |what: &str| (SkipKind::Malformed, what.to_owned());
        if fields.len() != 7 {
            return Err(malformed("not 7 fields"));
        }
        let count: u8 = fields[1]
            .parse()
            .ok()
            .filter(|c| (1..=9).contains(c))
            .ok_or_else(|| malformed("fragment count"))?;
        let number: u8 = fields[2]
            .parse()
            .ok()
            .filter(|k| (1..=count).contains(k))
            .ok_or_else(|| malformed("fragment number"))?;
        let seq = fields[3];
        if !(seq.is_empty() || seq.len() == 1 && seq.as_bytes()[0].is_ascii_digit()) {
            return Err(malformed("sequential message id"));
        }
        let payload = fields[5];
        if payload.is_empty() || payload.bytes().any(|c| sixbit(c).is_none()) {
            return Err((SkipKind::BadPayload, "payload characters".into()));
        }
        let fill: u8 = match fields[6].as_bytes() {
            [d @ b'0'..=b'5'] => d - b'0',
            _ => return Err(malformed("fill bits")),
        };

        if count == 1 {
            let whole = Partial {
                count,
                next: 2,
                payload: payload.to_owned(),
                fill,
                first_line: n,
                lines: 1,
                time_s,
            };
            self.message(own, whole);
            return Ok(());
        }
        let key = (own, seq.to_owned());
        if number == 1 {
            if let Some(old) = self.pending.remove(&key) {
                self.skip(
                    old.first_line,
                    old.lines,
                    SkipKind::Incomplete,
                    "a new message began before this one ended".into(),
                );
            }
            self.pending.insert(
                key,
                Partial {
                    count,
                    next: 2,
                    payload: payload.to_owned(),
                    fill,
                    first_line: n,
                    lines: 1,
                    time_s,
                },
            );
            return Ok(());
        }
        match self.pending.remove(&key) {
            Some(mut p) if p.count == count && p.next == number => {
                p.payload.push_str(payload);
                p.fill = fill;
                p.lines += 1;
                p.next += 1;
                if p.next > p.count {
                    self.message(own, p);
                } else {
                    self.pending.insert(key, p);
                }
                Ok(())
            }
            Some(p) => {
                self.skip(
                    p.first_line,
                    p.lines,
                    SkipKind::FragmentOrder,
                    format!("fragment {number}/{count} after {}/{}", p.next - 1, p.count),
                );
                Err((SkipKind::FragmentOrder, "out of order".into()))
            }
            None => Err((
                SkipKind::FragmentOrder,
                format!("fragment {number}/{count} without the ones before"),
            )),
        }
    }

    /// A complete message: checked for length, decoded, stored.
    fn message(&mut self, own: bool, p: Partial) {
        let Partial {
            payload,
            fill,
            first_line,
            lines,
            time_s,
            ..
        } = p;
        let message_type = payload.bytes().next().and_then(sixbit).unwrap_or(0);
        let Some(need) = min_bits(message_type) else {
            self.ignored += lines;
            return;
        };
        let bits = (payload.len() * 6).saturating_sub(usize::from(fill));
        if bits < need {
            self.skip(
                first_line,
                lines,
                SkipKind::Truncated,
                format!("type {message_type}: {bits} bits, needs {need}"),
            );
            return;
        }
        let payload = if message_type == 5 {
            clear_eta(&payload)
        } else {
            payload
        };
        let body = format!(
            "AIVD{},1,1,,A,{payload},{fill}",
            if own { 'O' } else { 'M' }
        );
        let sentence = format!("!{body}*{:02X}", xor(&body));
        // nmea-parser's ParseError is not a std::error::Error: map it to our reason.
        let parsed = match self
            .parser
            .parse_sentence(&sentence)
            .map_err(|e| e.to_string())
        {
            Ok(m) => m,
            Err(e) => {
                self.skip(first_line, lines, SkipKind::Decode, e);
                return;
            }
        };
        match parsed {
            ParsedMessage::VesselDynamicData(d) => {
                let lat = d.latitude.filter(|l| (-90.0..=90.0).contains(l));
                let lon = d.longitude.filter(|l| (-180.0..=180.0).contains(l));
                let (Some(lat_deg), Some(lon_deg)) = (lat, lon) else {
                    self.ignored += lines;
                    return;
                };
                let report = AisPosition {
                    lat_deg,
                    lon_deg,
                    sog_kn: d.sog_knots.filter(|s| (0.0..102.25).contains(s)),
                    cog_deg: d.cog.filter(|c| (0.0..360.0).contains(c)),
                    heading_deg: d.heading_true.filter(|h| (0.0..360.0).contains(h)),
                    message_type,
                    utc_second: (d.timestamp_seconds < 60).then_some(d.timestamp_seconds),
                    time_s,
                    line: first_line,
                };
                let t = self.target(d.mmsi, own);
                let older = matches!(
                    (&t.position, report.time_s),
                    (Some(AisPosition { time_s: Some(old), .. }), Some(new)) if new < *old
                );
                if !older {
                    t.position = Some(report);
                }
                self.used += lines;
            }
            ParsedMessage::VesselStaticData(s) => {
                let nonzero = |v: Option<u16>| v.filter(|&m| m > 0);
                let data = AisStatic {
                    name: s
                        .name
                        .map(|n| n.trim().to_owned())
                        .filter(|n| !n.is_empty()),
                    call_sign: s
                        .call_sign
                        .map(|n| n.trim().to_owned())
                        .filter(|n| !n.is_empty()),
                    to_bow_m: nonzero(s.dimension_to_bow),
                    to_stern_m: nonzero(s.dimension_to_stern),
                    to_port_m: nonzero(s.dimension_to_port),
                    to_starboard_m: nonzero(s.dimension_to_starboard),
                };
                let t = self.target(s.mmsi, own);
                t.static_data
                    .get_or_insert_with(AisStatic::default)
                    .merge(data);
                self.used += lines;
            }
            // The first half of a type 24, kept by the parser until the other comes.
            ParsedMessage::Incomplete if message_type == 24 => self.used += lines,
            _ => self.ignored += lines,
        }
    }

    fn target(&mut self, mmsi: u32, own: bool) -> &mut AisTarget {
        let t = self.targets.entry(mmsi).or_insert(AisTarget {
            mmsi,
            own_vessel: own,
            position: None,
            static_data: None,
        });
        t.own_vessel |= own;
        t
    }

    /// The targets found, with the counts; messages still missing fragments are skipped.
    pub fn finish(mut self) -> AisRead {
        let mut left: Vec<Partial> = self.pending.drain().map(|(_, p)| p).collect();
        left.sort_by_key(|p| p.first_line);
        for p in left {
            self.skip(
                p.first_line,
                p.lines,
                SkipKind::Incomplete,
                format!("{} of {} fragments", p.next - 1, p.count),
            );
        }
        self.first_skips.sort_by_key(|s| s.line);
        AisRead {
            targets: self.targets.into_values().collect(),
            lines: self.lines,
            used: self.used,
            ignored: self.ignored,
            skipped: self.skipped,
            first_skips: self.first_skips,
        }
    }
}

/// An AIS target in a frame's local plane, as a scenario vessel.
///
/// # Units
/// As [`Vessel`]; `dead_reckoned_s` seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalTarget {
    /// MMSI.
    pub mmsi: u32,
    /// Name from the static data.
    pub name: Option<String>,
    /// Position (Nm in the frame), course in the plane, SOG, radius.
    pub vessel: Vessel,
    /// How far in time the report was dead-reckoned, s; `None` when it was not (no time
    /// asked, no receive time, or no SOG/COG).
    pub dead_reckoned_s: Option<f64>,
    /// SOG and COG were both available; when not, `vessel` has speed 0 and the heading (or
    /// north) as its course, and is where it was reported.
    pub motion_known: bool,
}

/// The targets with a position, other than own ship's (`!AIVDO`), as vessels in `frame`
/// at UNIX time `at_time_s`:
/// - dead-reckoned along COG at SOG on the Earth from their report to `at_time_s`, when
///   both times are known (`None`: where reported);
/// - projected by [`Frame::to_local`]; the course is COG's direction in the plane
///   ([`Frame::local_course_deg`]); the speed is SOG (the plane's scale error, at most
///   [`Frame::max_scale_error`] of the extent, is left to the planner's inflation);
/// - the radius is [`AisStatic::radius_nm`] about the reported position, or
///   `unknown_radius_nm` without dimensions.
///
/// # Units
/// Seconds, Nm.
pub fn targets_in_frame(
    targets: &[AisTarget],
    frame: &Frame,
    at_time_s: Option<f64>,
    unknown_radius_nm: f64,
) -> Vec<LocalTarget> {
    targets
        .iter()
        .filter(|t| !t.own_vessel)
        .filter_map(|t| {
            let p = t.position.as_ref()?;
            let motion = p.sog_kn.zip(p.cog_deg);
            let dt = at_time_s.zip(p.time_s).map(|(at, t0)| at - t0);
            let (dead_reckoned_s, (lat, lon)) = match (motion, dt) {
                (Some(_), Some(dt)) => (Some(dt), p.extrapolate(dt)?),
                _ => (None, (p.lat_deg, p.lon_deg)),
            };
            let (course_deg, speed_kn) = match motion {
                Some((sog, cog)) => (frame.local_course_deg(lat, lon, cog), sog),
                None => (
                    frame.local_course_deg(lat, lon, p.heading_deg.unwrap_or(0.0)),
                    0.0,
                ),
            };
            let radius_nm = t
                .static_data
                .as_ref()
                .and_then(AisStatic::radius_nm)
                .unwrap_or(unknown_radius_nm);
            Some(LocalTarget {
                mmsi: t.mmsi,
                name: t.name().map(str::to_owned),
                vessel: Vessel {
                    position: frame.to_local(lat, lon),
                    course_deg,
                    speed_kn,
                    radius_nm,
                },
                dead_reckoned_s,
                motion_known: motion.is_some(),
            })
        })
        .collect()
}

/// A time that is neither an ISO 8601 UTC time nor UNIX seconds.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{}: not a UTC time ({reason}); expected e.g. 2024-05-01T12:00:00Z or UNIX seconds",
    crate::text::quote(value)
)]
pub struct TimeError {
    /// The text as given.
    pub value: String,
    /// What is wrong, in a few words.
    pub reason: &'static str,
}

/// Days from 1970-01-01 to the given date of the proleptic Gregorian calendar (H. Hinnant's
/// `days_from_civil`).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * (m + if m > 2 { -3 } else { 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The date of a day count from 1970-01-01 (the inverse of [`days_from_civil`]).
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// A time as the command line takes it, in UNIX seconds (the clock of the tag blocks'
/// `c:` receive times): either a number of UNIX seconds (`1714564800`, `1714564800.5`), or
/// an ISO 8601 UTC date and time `YYYY-MM-DDTHH:MM:SS[.fff]` ending in `Z` or `+00:00`
/// (a space may stand for the `T`). Leap seconds are not counted, as in UNIX time.
///
/// # Errors
/// Anything else, or a date or time out of range ([`TimeError`]).
///
/// # Units
/// Seconds since 1970-01-01T00:00:00Z.
pub fn parse_utc_time(text: &str) -> Result<f64, TimeError> {
    let bad = |reason| TimeError {
        value: text.to_owned(),
        reason,
    };
    let s = text.trim();
    if s.bytes()
        .all(|b| b.is_ascii_digit() || b == b'.' || b == b'-' || b == b'+')
    {
        return match s.parse::<f64>() {
            Ok(t) if t.is_finite() => Ok(t),
            _ => Err(bad("not a number of seconds")),
        };
    }
    let rest = s
        .strip_suffix('Z')
        .or_else(|| s.strip_suffix('z'))
        .or_else(|| s.strip_suffix("+00:00"))
        .ok_or(bad("no Z or +00:00 at the end: only UTC is taken"))?;
    let (date, time) = rest
        .split_once(['T', 't', ' '])
        .ok_or(bad("no T between the date and the time"))?;
    let num = |p: &str, digits: usize, what| {
        if p.len() == digits && p.bytes().all(|b| b.is_ascii_digit()) {
            p.parse::<i64>().map_err(|_| bad(what))
        } else {
            Err(bad(what))
        }
    };
    let d: Vec<&str> = date.split('-').collect();
    let [y, mo, da] = d[..] else {
        return Err(bad("the date is not YYYY-MM-DD"));
    };
    let (y, mo, da) = (
        num(y, 4, "the year is not 4 digits")?,
        num(mo, 2, "the month is not 2 digits")?,
        num(da, 2, "the day is not 2 digits")?,
    );
    if !(1..=12).contains(&mo) {
        return Err(bad("month out of range"));
    }
    let next = if mo == 12 { (y + 1, 1) } else { (y, mo + 1) };
    let month_days = days_from_civil(next.0, next.1, 1) - days_from_civil(y, mo, 1);
    if !(1..=month_days).contains(&da) {
        return Err(bad("day out of range"));
    }
    let t: Vec<&str> = time.split(':').collect();
    let [h, mi, sec] = t[..] else {
        return Err(bad("the time is not HH:MM:SS"));
    };
    let (h, mi) = (
        num(h, 2, "the hour is not 2 digits")?,
        num(mi, 2, "the minute is not 2 digits")?,
    );
    let (whole, frac) = sec.split_once('.').unwrap_or((sec, ""));
    let whole = num(whole, 2, "the second is not 2 digits")?;
    if !frac.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad("the fraction of a second is not digits"));
    }
    let frac: f64 = if frac.is_empty() {
        0.0
    } else {
        format!("0.{frac}").parse().map_err(|_| bad("fraction"))?
    };
    if h > 23 || mi > 59 || whole > 59 {
        return Err(bad("hour, minute or second out of range"));
    }
    let days = days_from_civil(y, mo, da);
    // Integer seconds are exact in f64 for any 4-digit year.
    Ok((days * 86_400 + h * 3600 + mi * 60 + whole) as f64 + frac)
}

/// UNIX seconds as ISO 8601 UTC, `2024-05-01T12:00:00Z`, with tenths when not whole
/// (the inverse of [`parse_utc_time`], to a tenth of a second).
pub fn format_utc(t_s: f64) -> String {
    if !t_s.is_finite() || t_s.abs() > 1e12 {
        return format!("{t_s} s");
    }
    let tenths = (t_s * 10.0).round() as i64;
    let (secs, tenth) = (tenths.div_euclid(10), tenths.rem_euclid(10));
    let (days, sod) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    let frac = if tenth == 0 {
        String::new()
    } else {
        format!(".{tenth}")
    };
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}{frac}Z",
        sod / 3600,
        sod / 60 % 60,
        sod % 60
    )
}

/// The latest receive time of a position report of a target other than own ship, UNIX
/// seconds: the default "now" for [`targets_in_frame`]. `None` when no report has one.
pub fn latest_report_s(targets: &[AisTarget]) -> Option<f64> {
    targets
        .iter()
        .filter(|t| !t.own_vessel)
        .filter_map(|t| t.position.as_ref()?.time_s)
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))))
}

#[cfg(test)]
#[path = "ais_tests.rs"]
mod tests;
