//! Tests of the AIS reader. Expected values come from a small bit decoder and encoder
//! written here from the AIS message layouts (ITU-R M.1371), independent of `nmea-parser`,
//! and from well-known public sample sentences.

use super::*;
use seafield::Vec2;
use seafield::units::{course_to_unit, turn_deg};

/// A sentence with its checksum computed: `body` without `!` and `*hh`.
fn nmea(body: &str) -> String {
    let x = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("!{body}*{x:02X}")
}

fn payload_bits(p: &str) -> Vec<bool> {
    p.bytes()
        .flat_map(|c| {
            let mut v = c - 48;
            if v > 40 {
                v -= 8;
            }
            (0..6).rev().map(move |i| (v >> i) & 1 == 1)
        })
        .collect()
}

fn uint(b: &[bool], start: usize, len: usize) -> u64 {
    b[start..start + len]
        .iter()
        .fold(0, |a, &x| (a << 1) | u64::from(x))
}

fn int(b: &[bool], start: usize, len: usize) -> i64 {
    let u = uint(b, start, len) as i64;
    if u >> (len - 1) == 1 {
        u - (1 << len)
    } else {
        u
    }
}

fn text(b: &[bool], start: usize, chars: usize) -> String {
    let s: String = (0..chars)
        .map(|i| {
            let v = uint(b, start + 6 * i, 6) as u8;
            char::from(if v < 32 { v + 64 } else { v })
        })
        .collect();
    s.trim_end_matches(['@', ' ']).to_owned()
}

/// Bits to an armored payload (padded to a whole character) and its fill.
fn armor_bits(bits: &[bool]) -> (String, usize) {
    let fill = (6 - bits.len() % 6) % 6;
    let mut b = bits.to_vec();
    b.extend(std::iter::repeat_n(false, fill));
    let s = b
        .chunks(6)
        .map(|c| {
            let v = c.iter().fold(0u8, |a, &x| (a << 1) | u8::from(x));
            char::from(if v < 40 { v + 48 } else { v + 56 })
        })
        .collect();
    (s, fill)
}

#[derive(Default)]
struct Bits(Vec<bool>);

impl Bits {
    fn put(mut self, len: usize, value: i64) -> Self {
        for i in (0..len).rev() {
            self.0.push((value >> i) & 1 == 1);
        }
        self
    }
}

/// A type 1 position report (168 bits), as the layout gives it.
fn type1(mmsi: u32, lat: f64, lon: f64, sog: f64, cog: f64, heading: u16, second: u8) -> String {
    let b = Bits::default()
        .put(6, 1)
        .put(2, 0)
        .put(30, i64::from(mmsi))
        .put(4, 0)
        .put(8, -128)
        .put(10, (sog * 10.0).round() as i64)
        .put(1, 1)
        .put(28, (lon * 600_000.0).round() as i64)
        .put(27, (lat * 600_000.0).round() as i64)
        .put(12, (cog * 10.0).round() as i64)
        .put(9, i64::from(heading))
        .put(6, i64::from(second))
        .put(2, 0)
        .put(3, 0)
        .put(1, 0)
        .put(19, 0);
    assert_eq!(b.0.len(), 168);
    armor_bits(&b.0).0
}

const KNOWN_TYPE_1: &str = "!AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0*5C";
const TYPE_5_PART_1: &str =
    "!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0*1C";
const TYPE_5_PART_2: &str = "!AIVDM,2,2,1,A,88888888880,2*25";
const TYPE_18: &str = "!AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C";
const TYPE_24_A: &str = "!AIVDM,1,1,,A,H42O55i18tMET00000000000000,2*6D";
const TYPE_24_B: &str = "!AIVDM,1,1,,A,H42O55lti4hhhilD3nink000?050,0*40";

fn payload_of(sentence: &str) -> &str {
    sentence.split(',').nth(5).unwrap()
}

fn balanced(r: &AisRead) {
    assert_eq!(r.lines, r.used + r.ignored + r.skipped, "{r:?}");
}

fn target(r: &AisRead, mmsi: u32) -> &AisTarget {
    r.targets
        .iter()
        .find(|t| t.mmsi == mmsi)
        .unwrap_or_else(|| panic!("no target {mmsi} in {r:?}"))
}

#[test]
fn sample_sentences_have_valid_checksums() {
    for s in [
        KNOWN_TYPE_1,
        TYPE_5_PART_1,
        TYPE_5_PART_2,
        TYPE_18,
        TYPE_24_A,
        TYPE_24_B,
    ] {
        let (body, _) = s[1..].split_once('*').unwrap();
        assert_eq!(nmea(body), s);
    }
}

#[test]
fn known_type_1_matches_the_layout() {
    let b = payload_bits(payload_of(KNOWN_TYPE_1));
    let r = read_ais(KNOWN_TYPE_1);
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (1, 1, 0));
    let mmsi = uint(&b, 8, 30) as u32;
    assert_eq!(mmsi, 366_053_209);
    let t = target(&r, mmsi);
    assert!(!t.own_vessel);
    let p = t.position.as_ref().unwrap();
    assert_eq!(p.message_type, 1);
    assert!((p.lon_deg - int(&b, 61, 28) as f64 / 600_000.0).abs() < 1e-12);
    assert!((p.lat_deg - int(&b, 89, 27) as f64 / 600_000.0).abs() < 1e-12);
    assert!((p.lat_deg - 37.802_118).abs() < 1e-5 && (p.lon_deg + 122.341_618).abs() < 1e-5);
    assert_eq!(p.sog_kn, Some(uint(&b, 50, 10) as f64 / 10.0));
    assert!((p.cog_deg.unwrap() - uint(&b, 116, 12) as f64 / 10.0).abs() < 1e-9);
    assert!((p.cog_deg.unwrap() - 219.3).abs() < 1e-9);
    assert_eq!(p.heading_deg, Some(uint(&b, 128, 9) as f64));
    assert_eq!(p.utc_second, Some(uint(&b, 137, 6) as u8));
    assert_eq!(p.time_s, None);
    assert_eq!(t.static_data, None);
}

#[test]
fn constructed_type_1_round_trips() {
    let s = nmea(&format!(
        "AIVDM,1,1,,A,{},0",
        type1(211_000_001, -33.85, 151.21, 14.5, 359.9, 358, 12)
    ));
    let r = read_ais(&s);
    let p = target(&r, 211_000_001).position.clone().unwrap();
    assert!((p.lat_deg + 33.85).abs() < 1e-6 && (p.lon_deg - 151.21).abs() < 1e-6);
    assert_eq!(p.sog_kn, Some(14.5));
    assert!((p.cog_deg.unwrap() - 359.9).abs() < 1e-9);
    assert_eq!(p.heading_deg, Some(358.0));
    assert_eq!(p.utc_second, Some(12));
    // Not available: COG 360, SOG 102.3, heading 511, second 60.
    let s = nmea(&format!(
        "AIVDM,1,1,,A,{},0",
        type1(211_000_002, 10.0, 20.0, 102.3, 360.0, 511, 60)
    ));
    let p = target(&read_ais(&s), 211_000_002).position.clone().unwrap();
    assert_eq!(
        (p.sog_kn, p.cog_deg, p.heading_deg, p.utc_second),
        (None, None, None, None)
    );
    // Position not available (lon 181, lat 91): a valid report of no use here.
    let s = nmea(&format!(
        "AIVDM,1,1,,A,{},0",
        type1(211_000_003, 91.0, 181.0, 1.0, 10.0, 0, 0)
    ));
    let r = read_ais(&s);
    balanced(&r);
    assert_eq!((r.used, r.ignored, r.skipped), (0, 1, 0));
    assert!(r.targets.is_empty());
}

#[test]
fn two_part_type_5_is_assembled() {
    let b = payload_bits(&format!(
        "{}{}",
        payload_of(TYPE_5_PART_1),
        payload_of(TYPE_5_PART_2)
    ));
    let expect_name = text(&b, 112, 20);
    let expect_call = text(&b, 70, 7);
    let dims = [
        uint(&b, 240, 9),
        uint(&b, 249, 9),
        uint(&b, 258, 6),
        uint(&b, 264, 6),
    ];
    assert_eq!(expect_name, "EVER DIADEM");
    assert_eq!(dims, [225, 70, 1, 31]);
    // With an unrelated sentence between the parts.
    let input = format!("{TYPE_5_PART_1}\n{KNOWN_TYPE_1}\n{TYPE_5_PART_2}\n");
    let r = read_ais(&input);
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (3, 3, 0));
    let t = target(&r, uint(&b, 8, 30) as u32);
    assert_eq!(t.mmsi, 351_759_000);
    let s = t.static_data.as_ref().unwrap();
    assert_eq!(s.name.as_deref(), Some(expect_name.as_str()));
    assert_eq!(t.name(), Some("EVER DIADEM"));
    assert_eq!(s.call_sign.as_deref(), Some(expect_call.as_str()));
    assert_eq!(
        (s.to_bow_m, s.to_stern_m, s.to_port_m, s.to_starboard_m),
        (Some(225), Some(70), Some(1), Some(31))
    );
    assert_eq!(s.length_m(), Some(295.0));
    assert_eq!(s.beam_m(), Some(32.0));
    assert!((s.radius_nm().unwrap() - 225f64.hypot(31.0) / 1852.0).abs() < 1e-12);
    assert!(t.position.is_none());
}

#[test]
fn type_5_fragments_out_of_order_or_missing_are_skipped() {
    // Second part first: an orphan; then the first part never completes.
    let r = read_ais(&format!("{TYPE_5_PART_2}\n{TYPE_5_PART_1}\n"));
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (2, 0, 2));
    let kinds: Vec<SkipKind> = r.first_skips.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, [SkipKind::FragmentOrder, SkipKind::Incomplete]);
    assert_eq!(r.first_skips[1].line, 2);
    assert!(r.targets.is_empty());
    // A first part interrupted by a new first part of the same id.
    let r = read_ais(&format!(
        "{TYPE_5_PART_1}\n{TYPE_5_PART_1}\n{TYPE_5_PART_2}\n"
    ));
    balanced(&r);
    assert_eq!((r.used, r.skipped), (2, 1));
    assert_eq!(r.first_skips[0].kind, SkipKind::Incomplete);
    assert_eq!(r.first_skips[0].line, 1);
    assert_eq!(r.targets.len(), 1);
}

#[test]
fn type_5_with_an_impossible_eta_still_gives_name_and_size() {
    let mut b = payload_bits(&format!(
        "{}{}",
        payload_of(TYPE_5_PART_1),
        payload_of(TYPE_5_PART_2)
    ));
    b.truncate(424);
    // ETA month 13, day 31 at bits 274 and 278.
    for (i, bit) in [true, true, false, true].into_iter().enumerate() {
        b[274 + i] = bit;
    }
    for (i, bit) in [true, true, true, true, true].into_iter().enumerate() {
        b[278 + i] = bit;
    }
    let (p, fill) = armor_bits(&b);
    let (p1, p2) = p.split_at(60);
    let input = format!(
        "{}\n{}\n",
        nmea(&format!("AIVDM,2,1,7,B,{p1},0")),
        nmea(&format!("AIVDM,2,2,7,B,{p2},{fill}"))
    );
    let r = read_ais(&input);
    balanced(&r);
    assert_eq!(r.skipped, 0, "{r:?}");
    let s = target(&r, 351_759_000).static_data.clone().unwrap();
    assert_eq!(s.name.as_deref(), Some("EVER DIADEM"));
    assert_eq!(s.length_m(), Some(295.0));
}

#[test]
fn type_18_and_type_24() {
    let b18 = payload_bits(payload_of(TYPE_18));
    let ba = payload_bits(payload_of(TYPE_24_A));
    let bb = payload_bits(payload_of(TYPE_24_B));
    let input = [TYPE_18, TYPE_24_A, TYPE_24_B].join("\n");
    let r = read_ais(&input);
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (3, 3, 0));

    let t = target(&r, uint(&b18, 8, 30) as u32);
    let p = t.position.as_ref().unwrap();
    assert_eq!(p.message_type, 18);
    assert!((p.lon_deg - int(&b18, 57, 28) as f64 / 600_000.0).abs() < 1e-12);
    assert!((p.lat_deg - int(&b18, 85, 27) as f64 / 600_000.0).abs() < 1e-12);
    assert!((p.lat_deg - 40.684_54).abs() < 1e-5 && (p.lon_deg + 74.072_13).abs() < 1e-5);
    assert_eq!(p.sog_kn, Some(uint(&b18, 46, 10) as f64 / 10.0));
    assert!((p.cog_deg.unwrap() - uint(&b18, 112, 12) as f64 / 10.0).abs() < 1e-9);
    assert_eq!(uint(&b18, 124, 9), 511);
    assert_eq!(p.heading_deg, None, "511 is not available");
    assert_eq!(p.utc_second, Some(uint(&b18, 133, 6) as u8));

    let mmsi = uint(&ba, 8, 30) as u32;
    assert_eq!(mmsi, uint(&bb, 8, 30) as u32);
    assert_eq!((uint(&ba, 38, 2), uint(&bb, 38, 2)), (0, 1));
    let s = target(&r, mmsi).static_data.clone().unwrap();
    assert_eq!(s.name.as_deref(), Some(text(&ba, 40, 20).as_str()));
    assert_eq!(s.name.as_deref(), Some("PROGUY"));
    assert_eq!(s.call_sign.as_deref(), Some(text(&bb, 90, 7).as_str()));
    let nz = |v: u64| (v > 0).then_some(v as u16);
    assert_eq!(
        (s.to_bow_m, s.to_stern_m, s.to_port_m, s.to_starboard_m),
        (
            nz(uint(&bb, 132, 9)),
            nz(uint(&bb, 141, 9)),
            nz(uint(&bb, 150, 6)),
            nz(uint(&bb, 156, 6))
        )
    );
}

#[test]
fn broken_lines_are_skipped_and_counted() {
    let bad_checksum = KNOWN_TYPE_1.replace("*5C", "*5D");
    let flipped_char = KNOWN_TYPE_1.replace("ufbE", "ufbF");
    let truncated = &KNOWN_TYPE_1[..30];
    let short_payload = nmea("AIVDM,1,1,,B,15M67FC000G?ufbE,0");
    let bad_chars = nmea("AIVDM,1,1,,B,15M67FC000G?uf~E`FepT@3n00Sa,0");
    let bad_fill = nmea("AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,9");
    let too_few_fields = nmea("AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa");
    let bad_count = nmea("AIVDM,0,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0");
    let lines = [
        KNOWN_TYPE_1,
        "",
        "   ",
        "hello world",
        bad_checksum.as_str(),
        flipped_char.as_str(),
        truncated,
        short_payload.as_str(),
        bad_chars.as_str(),
        bad_fill.as_str(),
        too_few_fields.as_str(),
        bad_count.as_str(),
        "!AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0*", // cut in the checksum
        "\\c:123*00\\!AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0*5C", // tag checksum
        "!AIVDM,1,1,,B,ünïcödé,0*00",
        TYPE_18,
    ];
    let r = read_ais(&lines.join("\r\n"));
    balanced(&r);
    assert_eq!(r.lines, lines.len());
    assert_eq!((r.used, r.ignored), (2, 0), "{r:?}");
    assert_eq!(r.skipped, lines.len() - 2);
    assert_eq!(r.targets.len(), 2);
    let kinds: Vec<(usize, SkipKind)> = r.first_skips.iter().map(|s| (s.line, s.kind)).collect();
    assert_eq!(r.first_skips.len(), MAX_REASONS);
    assert_eq!(
        kinds,
        [
            (2, SkipKind::Empty),
            (3, SkipKind::Empty),
            (4, SkipKind::NotNmea),
            (5, SkipKind::BadChecksum),
            (6, SkipKind::BadChecksum),
            (7, SkipKind::NoChecksum),
            (8, SkipKind::Truncated),
            (9, SkipKind::BadPayload),
            (10, SkipKind::Malformed),
            (11, SkipKind::Malformed),
        ]
    );
    // The rest, one by one.
    for (line, kind) in [
        (bad_count.as_str(), SkipKind::Malformed),
        (lines[12], SkipKind::NoChecksum),
        (lines[13], SkipKind::BadTagBlock),
        (lines[14], SkipKind::BadChecksum),
    ] {
        let r = read_ais(line);
        assert_eq!(r.skipped, 1, "{line}");
        assert_eq!(r.first_skips[0].kind, kind, "{line}");
    }
}

#[test]
fn other_sentences_and_types_are_ignored_not_skipped() {
    // A type 4 (base station) of the right size, a GNSS sentence, an AIS alarm.
    let mut b = Bits::default().put(6, 4).put(2, 0).put(30, 2_000_000).0;
    b.resize(168, false);
    let (p, fill) = armor_bits(&b);
    let base = nmea(&format!("AIVDM,1,1,,A,{p},{fill}"));
    let gga = "$GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,*76";
    let alr = nmea("AIALR,000000.00,007,A,V,AIS: UTC Lost");
    let r = read_ais(&[base.as_str(), gga, alr.as_str()].join("\n"));
    balanced(&r);
    assert_eq!((r.used, r.ignored, r.skipped), (0, 3, 0), "{r:?}");
}

#[test]
fn latest_report_wins_by_tag_time_or_by_order() {
    let at = |lat: f64, t: Option<u64>| {
        let s = nmea(&format!(
            "AIVDM,1,1,,A,{},0",
            type1(244_000_000, lat, 4.0, 10.0, 90.0, 90, 0)
        ));
        match t {
            Some(t) => {
                let tag = format!("s:test,c:{t}");
                let x = tag.bytes().fold(0u8, |a, b| a ^ b);
                format!("\\{tag}*{x:02X}\\{s}")
            }
            None => s,
        }
    };
    // Newer first, then an older one: the newer stays.
    let r = read_ais(&[at(52.0, Some(1_700_000_100)), at(51.0, Some(1_700_000_000))].join("\n"));
    let p = target(&r, 244_000_000).position.clone().unwrap();
    assert!((p.lat_deg - 52.0).abs() < 1e-6);
    assert_eq!(p.time_s, Some(1_700_000_100.0));
    // Milliseconds are read as such.
    let r = read_ais(&at(52.0, Some(1_700_000_100_500)));
    let p = target(&r, 244_000_000).position.clone().unwrap();
    assert_eq!(p.time_s, Some(1_700_000_100.5));
    // Without times, the last line wins.
    let r = read_ais(&[at(52.0, None), at(51.0, None)].join("\n"));
    let p = target(&r, 244_000_000).position.clone().unwrap();
    assert!((p.lat_deg - 51.0).abs() < 1e-6);
}

#[test]
fn reader_skips_lines_that_are_not_text() {
    let mut bytes = KNOWN_TYPE_1.as_bytes().to_vec();
    bytes.extend_from_slice(b"\r\n\xff\xfe\x00garbage\n");
    bytes.extend_from_slice(TYPE_18.as_bytes());
    let r = read_ais_from(&bytes[..]).unwrap();
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (3, 2, 1));
    assert_eq!(r.first_skips[0].kind, SkipKind::NotText);
    assert_eq!(r.first_skips[0].line, 2);
}

#[test]
fn dead_reckoning_along_the_equator_and_in_the_plane() {
    // Due east on the equator the geodesic is the equator: Δλ = s / a exactly.
    let p = AisPosition {
        lat_deg: 0.0,
        lon_deg: 10.0,
        sog_kn: Some(12.0),
        cog_deg: Some(90.0),
        heading_deg: None,
        message_type: 1,
        utc_second: None,
        time_s: Some(1000.0),
        line: 1,
    };
    let (lat, lon) = p.at_time(1000.0 + 1800.0).unwrap();
    let a = 6_378_137.0_f64;
    assert!(lat.abs() < 1e-12);
    assert!(
        (lon - 10.0 - (6.0 * 1852.0 / a).to_degrees()).abs() < 1e-10,
        "{lon}"
    );
    assert_eq!(p.extrapolate(0.0), Some((0.0, 10.0)));
    // Any course: 30 minutes at 12 kn is 6 Nm from the start on the course, measured in a
    // frame about the start (distances and azimuths from its origin are exact).
    for cog in [0.0, 33.0, 145.0, 270.0, 301.5] {
        let p = AisPosition {
            lat_deg: 59.5,
            lon_deg: 10.6,
            cog_deg: Some(cog),
            ..p.clone()
        };
        let (lat, lon) = p.extrapolate(1800.0).unwrap();
        let f = Frame::new(59.5, 10.6).unwrap();
        let d = f.to_local(lat, lon);
        assert!((d.norm() - 6.0).abs() < 1e-9);
        assert!(turn_deg(cog, seafield::units::unit_to_course_deg(d)).abs() < 1e-7);
        let (blat, blon) = p.extrapolate(-1800.0).unwrap();
        assert!(
            (f.to_local(blat, blon) + d).norm() < 1e-3,
            "back is opposite"
        );
    }
    let still = AisPosition {
        sog_kn: None,
        ..p.clone()
    };
    assert_eq!(still.extrapolate(60.0), None);
    assert_eq!(
        AisPosition {
            time_s: None,
            ..p.clone()
        }
        .at_time(5.0),
        None
    );
}

#[test]
fn targets_become_vessels_in_the_frame() {
    let frame = Frame::new(59.0, 10.5).unwrap();
    let tag = |t: u64, s: String| {
        let tag = format!("c:{t}");
        let x = tag.bytes().fold(0u8, |a, b| a ^ b);
        format!("\\{tag}*{x:02X}\\{s}")
    };
    let moving = tag(
        5_000,
        nmea(&format!(
            "AIVDM,1,1,,A,{},0",
            type1(257_000_001, 59.1, 10.6, 15.0, 200.0, 201, 5)
        )),
    );
    let no_sog = nmea(&format!(
        "AIVDM,1,1,,A,{},0",
        type1(257_000_002, 58.95, 10.4, 102.3, 45.0, 120, 5)
    ));
    let own = nmea(&format!(
        "AIVDO,1,1,,A,{},0",
        type1(257_000_003, 59.0, 10.5, 10.0, 0.0, 0, 5)
    ));
    // Static data for the moving one, from a type 24 pair made for it.
    let name_bits = {
        let mut b = Bits::default()
            .put(6, 24)
            .put(2, 0)
            .put(30, 257_000_001)
            .put(2, 0);
        for c in "SKAGEN TEST"
            .bytes()
            .chain(std::iter::repeat(b'@'))
            .take(20)
        {
            let v = if c >= 64 { c - 64 } else { c };
            b = b.put(6, i64::from(v));
        }
        b.0
    };
    let dims_bits = {
        let mut b = Bits::default()
            .put(6, 24)
            .put(2, 0)
            .put(30, 257_000_001)
            .put(2, 1);
        b = b.put(8, 70).put(42, 0).put(42, 0);
        b = b.put(9, 80).put(9, 20).put(6, 6).put(6, 10).put(6, 0);
        b.0
    };
    let s24 = |bits: &[bool]| {
        let (p, fill) = armor_bits(bits);
        nmea(&format!("AIVDM,1,1,,B,{p},{fill}"))
    };
    let input = [moving, no_sog, own, s24(&name_bits), s24(&dims_bits)].join("\n");
    let r = read_ais(&input);
    balanced(&r);
    assert_eq!(r.skipped, 0, "{r:?}");
    assert_eq!(r.targets.len(), 3);
    assert!(target(&r, 257_000_003).own_vessel);

    let local = targets_in_frame(&r.targets, &frame, Some(5_000.0 + 600.0), 0.05);
    assert_eq!(local.len(), 2, "own ship is left out");
    let m = &local[0];
    assert_eq!(m.mmsi, 257_000_001);
    assert_eq!(m.name.as_deref(), Some("SKAGEN TEST"));
    assert!(m.motion_known);
    assert_eq!(m.dead_reckoned_s, Some(600.0));
    assert_eq!(m.vessel.speed_kn, 15.0);
    assert!((m.vessel.radius_nm - 80f64.hypot(10.0) / 1852.0).abs() < 1e-12);
    // 10 minutes at 15 kn is 2.5 Nm on the Earth; in the plane, from the reported position
    // along the local course, to within the projection's scale error over ~7 Nm and the
    // turn of the local course along the track (the convergence changes with longitude,
    // about 0.02° over these 2.5 Nm: 1e-3 Nm sideways).
    let reported = frame.to_local(59.1, 10.6);
    let moved = m.vessel.position - reported;
    assert!((moved.norm() - 2.5).abs() < 1e-5, "{moved:?}");
    let planar = reported + course_to_unit(m.vessel.course_deg) * 2.5;
    assert!(m.vessel.position.distance(planar) < 2e-3, "{:?}", m.vessel);
    // The local course differs from COG by the projection's convergence: small here.
    assert!(turn_deg(200.0, m.vessel.course_deg).abs() < 0.2);
    assert!(turn_deg(200.0, m.vessel.course_deg).abs() > 1e-4);

    let s = &local[1];
    assert_eq!(s.mmsi, 257_000_002);
    assert!(!s.motion_known);
    assert_eq!(s.dead_reckoned_s, None);
    assert_eq!(s.vessel.speed_kn, 0.0);
    assert_eq!(s.vessel.radius_nm, 0.05);
    assert!(s.vessel.position.distance(frame.to_local(58.95, 10.4)) < 1e-12);

    // No time asked: as reported.
    let asis = targets_in_frame(&r.targets, &frame, None, 0.0);
    assert!(asis[0].vessel.position.distance(reported) < 1e-12);
    assert_eq!(asis[0].dead_reckoned_s, None);
    assert_ne!(asis[0].vessel.position, Vec2::ZERO);
}

#[test]
fn utc_times_parse_as_unix_seconds_and_print_back() {
    assert_eq!(parse_utc_time("1970-01-01T00:00:00Z"), Ok(0.0));
    assert_eq!(parse_utc_time("2024-05-01T12:00:00Z"), Ok(1_714_564_800.0));
    assert_eq!(
        parse_utc_time("2024-05-01 12:00:00+00:00"),
        Ok(1_714_564_800.0)
    );
    assert_eq!(
        parse_utc_time("2024-02-29T23:59:59.5Z"),
        Ok(1_709_251_199.5)
    );
    assert_eq!(parse_utc_time("1714564800"), Ok(1_714_564_800.0));
    assert_eq!(parse_utc_time(" 1714564800.25 "), Ok(1_714_564_800.25));
    assert_eq!(format_utc(1_714_564_800.0), "2024-05-01T12:00:00Z");
    assert_eq!(format_utc(1_709_251_199.5), "2024-02-29T23:59:59.5Z");
    assert_eq!(format_utc(-1.0), "1969-12-31T23:59:59Z");
    for t in [0.0, 951_782_400.0, 4_102_444_799.0, 1_234_567_890.0] {
        assert_eq!(parse_utc_time(&format_utc(t)), Ok(t));
    }
    for bad in [
        "",
        "now",
        "nan",
        "2024-05-01T12:00:00",
        "2024-05-01T12:00:00+02:00",
        "2023-02-29T00:00:00Z",
        "2024-13-01T00:00:00Z",
        "2024-05-01T24:00:00Z",
        "2024-5-1T12:00:00Z",
        "2024-05-01T12:00Z",
        "2024-05-01T12:00:00.xZ",
        "1e400",
    ] {
        let e = parse_utc_time(bad).unwrap_err();
        let line = e.to_string();
        assert!(
            !line.contains('\n') && line.contains("not a UTC time"),
            "{line}"
        );
    }
}

#[test]
fn the_latest_report_time_leaves_out_own_ship() {
    let text = [
        format!(
            "\\c:1000*{:02X}\\{}",
            xor("c:1000"),
            nmea(&format!(
                "AIVDM,1,1,,A,{},0",
                type1(111, 60.0, 4.0, 10.0, 90.0, 90, 0)
            ))
        ),
        format!(
            "\\c:1300*{:02X}\\{}",
            xor("c:1300"),
            nmea(&format!(
                "AIVDO,1,1,,A,{},0",
                type1(222, 60.0, 4.0, 10.0, 90.0, 90, 0)
            ))
        ),
        format!(
            "\\c:1200*{:02X}\\{}",
            xor("c:1200"),
            nmea(&format!(
                "AIVDM,1,1,,A,{},0",
                type1(333, 60.1, 4.0, 10.0, 90.0, 90, 0)
            ))
        ),
    ]
    .join("\n");
    let r = read_ais(&text);
    assert_eq!(r.skipped, 0, "{r:?}");
    assert_eq!(latest_report_s(&r.targets), Some(1200.0));
    assert_eq!(latest_report_s(&[]), None);
}

#[test]
fn a_line_too_long_is_skipped_and_an_endless_one_refused() {
    let mut bytes = KNOWN_TYPE_1.as_bytes().to_vec();
    bytes.push(b'\n');
    bytes.extend(std::iter::repeat_n(b'x', 3 * MAX_AIS_LINE_BYTES + 5));
    bytes.push(b'\n');
    bytes.extend_from_slice(TYPE_18.as_bytes());
    let r = read_ais_from(&bytes[..]).unwrap();
    balanced(&r);
    assert_eq!((r.lines, r.used, r.skipped), (3, 2, 1));
    assert_eq!(r.first_skips[0].kind, SkipKind::Malformed);
    assert_eq!(r.first_skips[0].line, 2);
    // An endless run of zeros (/dev/zero) ends with an error, not with the memory.
    let zeros = std::io::BufReader::new(std::io::repeat(0));
    let e = read_ais_from(zeros).unwrap_err();
    assert!(matches!(e, AisError::RunOn { line: 1 }), "{e}");
}
