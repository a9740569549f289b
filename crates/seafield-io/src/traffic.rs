//! Encounters with other vessels in reports and summaries: the words for the core's
//! encounter, role, compliance and breach values.
//!
//! The core keeps these as enums without I/O; the names here are the report's vocabulary
//! (`head_on`, `give_way`, `complied`) and one-line reasons for breaches.
//!
//! # Units
//! Seconds, Nm, degrees.

use seafield::VesselBreach;

use seafield::traffic::compliance::{Alteration, Breach, Compliance, EncounterReport};
use serde::{Deserialize, Serialize};

/// The encounter with one vessel, as the route sailed it (from
/// [`seafield::Plan::encounters`]).
///
/// # Units
/// Seconds since the start, Nm centre to centre, degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportEncounter {
    /// Index into the scenario's `[[vessels]]` (0-based; AIS targets follow the file's).
    pub vessel: usize,
    /// `head_on`, `crossing_give_way`, `crossing_stand_on`, `overtaking`,
    /// `being_overtaken`, or `safe` when it never became dangerous.
    pub encounter: String,
    /// Own ship's role: `give_way`, `stand_on`, or `null` when safe.
    pub role: Option<String>,
    /// The rule that governs own ship's conduct, 13–17; `null` when safe.
    pub rule: Option<u8>,
    /// When the encounter first became dangerous, s.
    pub dangerous_from_s: Option<f64>,
    /// The first alteration of course after that.
    pub first_alteration: Option<ReportAlteration>,
    /// The least distance between the ships over the route, Nm.
    pub dcpa_nm: f64,
    /// When it happened, s.
    pub tcpa_s: f64,
    /// `complied`, `breached` or `not_applicable`.
    pub compliance: String,
    /// One line per rule not kept, what broke first first; empty unless breached.
    pub breaches: Vec<String>,
    /// Breached, and every breach was a departure another vessel's rule or safety called
    /// for (each line says which): the rules conflicted. `false` unless breached.
    #[serde(default)]
    pub explained: bool,
}

/// An alteration of course.
///
/// # Units
/// Seconds, degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportAlteration {
    /// When it began, s.
    pub t_s: f64,
    /// `port` or `starboard`.
    pub side: String,
    /// The course change it adds up to, degrees.
    pub size_deg: f64,
}

/// A step that could not keep the safety distance from a vessel.
///
/// # Units
/// Seconds, Nm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReportVesselBreach {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// Start of the step, s.
    pub t_s: f64,
    /// The least distance over the step, Nm, centre to centre.
    pub distance_nm: f64,
    /// The safety distance plus the vessel's radius, Nm.
    pub required_nm: f64,
}

impl ReportEncounter {
    /// The report's form of `e`.
    pub fn new(e: &EncounterReport) -> ReportEncounter {
        let breaches = match &e.compliance {
            Compliance::Breached(b) => b.iter().map(Breach::describe).collect(),
            _ => Vec::new(),
        };
        ReportEncounter {
            vessel: e.vessel,
            encounter: e.encounter.name().to_owned(),
            role: e.role.map(|r| r.name().to_owned()),
            rule: e.rule.map(|r| r.number()),
            dangerous_from_s: e.dangerous_from_s,
            first_alteration: e.first_alteration.map(|a: Alteration| ReportAlteration {
                t_s: a.t_s,
                side: a.side.name().to_owned(),
                size_deg: a.size_deg,
            }),
            dcpa_nm: e.dcpa_nm,
            tcpa_s: e.tcpa_s,
            compliance: e.compliance.name().to_owned(),
            breaches,
            explained: e.compliance.explained(),
        }
    }

    /// A few words for a summary line: `#0 head-on give-way complied (DCPA 1.21 Nm)`.
    pub fn summary(&self) -> String {
        // The report's words with spaces and hyphens, as a person writes them.
        let encounter = match self.encounter.as_str() {
            "head_on" => "head-on give-way",
            "crossing_give_way" => "crossing give-way",
            "crossing_stand_on" => "crossing stand-on",
            "overtaking" => "overtaking give-way",
            "being_overtaken" => "being overtaken stand-on",
            other => other,
        };
        let compliance = self.compliance.replace('_', " ");
        let explained = if self.explained {
            ", rules in conflict"
        } else {
            ""
        };
        format!(
            "#{} {encounter} {compliance}{explained} (DCPA {:.2} Nm)",
            self.vessel, self.dcpa_nm
        )
    }
}

impl From<&VesselBreach> for ReportVesselBreach {
    fn from(b: &VesselBreach) -> Self {
        ReportVesselBreach {
            vessel: b.vessel,
            t_s: b.t_s,
            distance_nm: b.distance_nm,
            required_nm: b.required_nm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafield::traffic::colregs::{Encounter, Role, Rule};
    use seafield::traffic::compliance::Side;

    fn report(encounter: Encounter, compliance: Compliance) -> EncounterReport {
        EncounterReport {
            vessel: 2,
            encounter,
            role: encounter.role(),
            rule: encounter.role().map(Role::rule),
            dangerous_from_s: Some(60.0),
            first_alteration: Some(Alteration {
                t_s: 90.0,
                side: Side::Port,
                size_deg: 12.5,
            }),
            dcpa_nm: 0.4567,
            tcpa_s: 600.0,
            compliance,
        }
    }

    #[test]
    fn every_encounter_role_and_compliance_has_its_word() {
        for (e, name) in [
            (Encounter::Safe, "safe"),
            (Encounter::HeadOn, "head_on"),
            (Encounter::CrossingGiveWay, "crossing_give_way"),
            (Encounter::CrossingStandOn, "crossing_stand_on"),
            (Encounter::Overtaking, "overtaking"),
            (Encounter::BeingOvertaken, "being_overtaken"),
        ] {
            let r = ReportEncounter::new(&report(e, Compliance::Complied));
            assert_eq!(r.encounter, name);
            assert_eq!(r.role.as_deref(), e.role().map(Role::name));
            assert_eq!(r.compliance, "complied");
            assert!(r.breaches.is_empty());
        }
        let r = ReportEncounter::new(&report(Encounter::HeadOn, Compliance::NotApplicable));
        assert_eq!(r.compliance, "not_applicable");
        assert_eq!(r.role.as_deref(), Some("give_way"));
        assert_eq!(r.rule, Some(Rule::GiveWay.number()));
        assert_eq!(r.first_alteration.as_ref().unwrap().side, "port");
        assert_eq!(
            r.summary(),
            "#2 head-on give-way not applicable (DCPA 0.46 Nm)"
        );
    }

    #[test]
    fn every_breach_is_one_line() {
        let all = vec![
            Breach::TooClose {
                t_s: 330.0,
                distance_nm: 0.5,
                required_nm: 1.1,
            },
            Breach::NoAction,
            Breach::LateAction { t_s: 600.0 },
            Breach::SmallAlteration {
                size_deg: 12.5,
                min_deg: 30.0,
            },
            Breach::AlteredToPort {
                t_s: 90.0,
                rule: Rule::HeadOn,
                starboard_open: true,
            },
            Breach::CrossedAhead { t_s: 900.0 },
            Breach::StandOnAlteredEarly {
                t_s: 30.0,
                conflict: None,
            },
        ];
        let r = ReportEncounter::new(&report(
            Encounter::CrossingGiveWay,
            Compliance::Breached(all.clone()),
        ));
        assert_eq!(r.compliance, "breached");
        assert_eq!(r.breaches.len(), all.len());
        for line in &r.breaches {
            assert!(!line.contains('\n') && !line.is_empty(), "{line}");
        }
        assert_eq!(
            r.breaches[0],
            "rule 8(d): came within the required 1.100 Nm at t=330 s (least 0.500 Nm)"
        );
        assert!(r.breaches[3].contains("12.5°") && r.breaches[3].contains("30"));
        assert_eq!(r.summary(), "#2 crossing give-way breached (DCPA 0.46 Nm)");
        assert!(!r.explained);
    }

    #[test]
    fn a_breach_another_vessel_called_for_is_explained() {
        use seafield::traffic::compliance::Conflict;
        let early = |conflict| Breach::StandOnAlteredEarly {
            t_s: 30.0,
            conflict,
        };
        let r = ReportEncounter::new(&report(
            Encounter::CrossingStandOn,
            Compliance::Breached(vec![early(Some(Conflict::ActingAloneFor(1)))]),
        ));
        assert!(r.explained);
        assert_eq!(
            r.breaches[0],
            "rule 17(a)(i): stand-on vessel altered course at t=30 s, before she may act \
             alone, acting alone for vessels[1] under rule 17(a)(ii) (the rules conflict; \
             keeping clear came first)"
        );
        assert_eq!(
            r.summary(),
            "#2 crossing stand-on breached, rules in conflict (DCPA 0.46 Nm)"
        );
        // One unexplained breach beside it, and the whole is not.
        let r = ReportEncounter::new(&report(
            Encounter::CrossingStandOn,
            Compliance::Breached(vec![
                early(Some(Conflict::GivingWayTo(0))),
                Breach::CrossedAhead { t_s: 900.0 },
            ]),
        ));
        assert!(!r.explained);
    }
}
