//! The bench's checks of routes against other vessels: an independent distance check at
//! every moment, the closest approach per vessel, the planner's own breach records and its
//! compliance reports, and their aggregates and table.
//!
//! # Why two distance checks
//! The violation check samples every step densely (own ship interpolated linearly between
//! route points, the vessel moved from its t = 0 position by its own course and speed),
//! with no code in common with the planner's checks; the closest approach per vessel is
//! the closed form of `seafield::traffic::cpa::closest_to_route` (closest_on_step over every segment). A
//! violation is counted when either comes below the required distance (safety + the
//! vessel's radius): sampling cannot overshoot the true minimum, and the closed form
//! cannot miss it.
//!
//! # Units
//! Nm, seconds, knots.

use std::collections::BTreeMap;

use seafield::generate::encounters::{CLASSES, class_name};
use seafield::traffic::colregs::Role;
use seafield::traffic::compliance::{Breach, Compliance, EncounterReport};
use seafield::traffic::cpa::{Mover, closest_to_route};
use seafield::units::{SECONDS_PER_HOUR, course_to_unit};
use seafield::{Plan, Scenario, TrajectoryPoint, Vessel};
use serde::Serialize;

/// Sub-intervals each route step is sampled at by the violation check.
pub const SAMPLES_PER_STEP: usize = 32;

/// One vessel's figures in one scenario.
#[derive(Debug, Serialize)]
pub struct VesselRow {
    /// Index into the scenario's vessels.
    pub vessel: usize,
    /// The class the generator drew the vessel for; `null` for files.
    pub intended: Option<&'static str>,
    /// Safety distance + the vessel's radius, Nm.
    pub required_nm: f64,
    /// Least distance over the route, closed form, Nm, centre to centre.
    pub dcpa_nm: f64,
    /// When it happened, s.
    pub tcpa_s: f64,
    /// Least distance of the dense sampling, Nm.
    pub sampled_min_nm: f64,
    /// Either distance below `required_nm` (less the tolerance).
    pub violation: bool,
    /// From the planner's encounter report, when it gives one: the class when the
    /// encounter first became dangerous.
    pub class: Option<&'static str>,
    /// Own role then: `give_way` or `stand_on`.
    pub role: Option<&'static str>,
    /// `not_applicable`, `complied` or `breached`.
    pub compliance: Option<&'static str>,
    /// The breaches of the rules, first what broke first.
    pub breaches: Vec<String>,
    /// Breached, and every breach explained by another vessel's rule or by safety
    /// ([`Compliance::explained`]).
    pub explained: bool,
}

/// A scenario's figures against its vessels.
#[derive(Debug, Serialize)]
pub struct TrafficRow {
    /// Number of vessels.
    pub vessels: usize,
    /// Some vessel came closer than its required distance at some moment.
    pub violation: bool,
    /// The least (distance − required) over every vessel and moment, Nm.
    pub least_margin_nm: f64,
    /// Steps the planner recorded as not keeping the distance (`plan.vessel_breaches`).
    pub vessel_breaches: usize,
    /// The planner gave encounter reports (`plan.encounters` non-empty).
    pub reported: bool,
    /// Per vessel.
    pub per_vessel: Vec<VesselRow>,
}

/// Own ship's position at `t_s` between route points `a` and `b`, linearly.
fn own_at(a: &TrajectoryPoint, b: &TrajectoryPoint, t_s: f64) -> seafield::Vec2 {
    let span = b.t_s - a.t_s;
    if span <= 0.0 {
        return a.position;
    }
    a.position + (b.position - a.position) * ((t_s - a.t_s) / span)
}

/// The vessel at `t_s`, from its own course and speed (not via `Mover`).
fn vessel_at(v: &Vessel, t_s: f64) -> seafield::Vec2 {
    v.position + course_to_unit(v.course_deg) * (v.speed_kn * t_s / SECONDS_PER_HOUR)
}

/// The least sampled distance between the route and `v`.
fn sampled_min(points: &[TrajectoryPoint], v: &Vessel) -> f64 {
    match points {
        [] => f64::INFINITY,
        [p] => p.position.distance(vessel_at(v, p.t_s)),
        _ => points
            .windows(2)
            .flat_map(|w| {
                (0..=SAMPLES_PER_STEP).map(move |k| {
                    let t = w[0].t_s + (w[1].t_s - w[0].t_s) * k as f64 / SAMPLES_PER_STEP as f64;
                    own_at(&w[0], &w[1], t).distance(vessel_at(v, t))
                })
            })
            .fold(f64::INFINITY, f64::min),
    }
}

/// The closest approach to `v` over the route (closed form per segment,
/// [`closest_to_route`]): distance, time.
fn closest(points: &[TrajectoryPoint], v: &Vessel) -> (f64, f64) {
    closest_to_route(points, &Mover::from_vessel(v))
        .map_or((f64::INFINITY, 0.0), |a| (a.distance_nm, a.time_s))
}

/// The figures of `plan` against the scenario's vessels; `None` without vessels.
/// `intended` holds the generated classes (empty for files); `tolerance_nm` is the
/// rounding allowed below the required distance.
pub fn evaluate(
    s: &Scenario,
    plan: &Plan,
    intended: &[&'static str],
    tolerance_nm: f64,
) -> Option<TrafficRow> {
    if s.vessels.is_empty() {
        return None;
    }
    let safety = s.planner.safety_distance_nm;
    let reports: BTreeMap<usize, &EncounterReport> =
        plan.encounters.iter().map(|e| (e.vessel, e)).collect();
    let per_vessel: Vec<VesselRow> = s
        .vessels
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let required = safety + v.radius_nm;
            let (dcpa, tcpa) = closest(&plan.points, v);
            let sampled = sampled_min(&plan.points, v);
            let report = reports.get(&i);
            VesselRow {
                vessel: i,
                intended: intended.get(i).copied(),
                required_nm: required,
                dcpa_nm: dcpa,
                tcpa_s: tcpa,
                sampled_min_nm: sampled,
                violation: dcpa.min(sampled) < required - tolerance_nm,
                class: report.map(|r| class_name(r.encounter)),
                role: report.and_then(|r| r.role).map(|r| match r {
                    Role::GiveWay => "give_way",
                    Role::StandOn => "stand_on",
                }),
                compliance: report.map(|r| Compliance::name(&r.compliance)),
                breaches: match report.map(|r| &r.compliance) {
                    Some(Compliance::Breached(b)) => b.iter().map(Breach::describe).collect(),
                    _ => Vec::new(),
                },
                explained: report.is_some_and(|r| r.compliance.explained()),
            }
        })
        .collect();
    let least_margin_nm = per_vessel
        .iter()
        .map(|r| r.dcpa_nm.min(r.sampled_min_nm) - r.required_nm)
        .fold(f64::INFINITY, f64::min);
    Some(TrafficRow {
        vessels: per_vessel.len(),
        violation: per_vessel.iter().any(|r| r.violation),
        least_margin_nm,
        vessel_breaches: plan.vessel_breaches.len(),
        reported: !plan.encounters.is_empty(),
        per_vessel,
    })
}

/// Compliance of one class over the dangerous encounters reported.
#[derive(Debug, Default, Serialize)]
pub struct ClassCompliance {
    /// Reported encounters of the class that became dangerous (not `not_applicable`).
    pub dangerous: usize,
    /// Of those, complied.
    pub complied: usize,
    /// `complied` as a percentage of `dangerous`.
    pub complied_pct: Option<f64>,
    /// Of the others, those whose every breach another vessel's rule or safety called
    /// for (the rules conflicted).
    pub explained: usize,
}

/// The traffic figures of a category, or of all.
#[derive(Debug, Default, Serialize)]
pub struct TrafficAggregate {
    /// Scenarios with vessels.
    pub scenarios: usize,
    /// Vessels in them.
    pub vessels: usize,
    /// Scenarios with a violation (must be 0).
    pub violations: usize,
    /// Scenarios where the planner recorded a vessel breach.
    pub breached_scenarios: usize,
    /// Steps so recorded, in all.
    pub breach_steps: usize,
    /// Scenarios with encounter reports from the planner.
    pub reported_scenarios: usize,
    /// Per class (by the planner's report), when any scenario has reports.
    pub compliance: Option<BTreeMap<&'static str, ClassCompliance>>,
    /// Scenarios reached, and their share.
    pub reached: usize,
    /// `reached` as a percentage of `scenarios`.
    pub reached_pct: Option<f64>,
    /// Least closest approach over every vessel, Nm.
    pub dcpa_min_nm: Option<f64>,
    /// Its 10th percentile (nearest rank), Nm.
    pub dcpa_p10_nm: Option<f64>,
    /// Its median (nearest rank), Nm.
    pub dcpa_median_nm: Option<f64>,
    /// Least (distance − required) over every vessel and moment, Nm.
    pub least_margin_nm: Option<f64>,
    /// 1 / mean planning time: one thread's rate, plans per second.
    pub plans_per_s: Option<f64>,
}

/// The value at fraction `q` of sorted `v`, nearest rank.
fn quantile(v: &[f64], q: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    Some(v[rank - 1])
}

/// Aggregates the rows with vessels: (traffic figures, reached, plan time µs) each.
pub fn aggregate<'a>(
    rows: impl Iterator<Item = (&'a TrafficRow, bool, f64)>,
) -> Option<TrafficAggregate> {
    let mut a = TrafficAggregate::default();
    let mut dcpas = Vec::new();
    let mut times = Vec::new();
    let mut classes: BTreeMap<&'static str, ClassCompliance> = BTreeMap::new();
    for (t, reached, time_us) in rows {
        a.scenarios += 1;
        a.vessels += t.vessels;
        a.violations += usize::from(t.violation);
        a.breached_scenarios += usize::from(t.vessel_breaches > 0);
        a.breach_steps += t.vessel_breaches;
        a.reached += usize::from(reached);
        times.push(time_us);
        a.least_margin_nm = Some(
            a.least_margin_nm
                .map_or(t.least_margin_nm, |m| m.min(t.least_margin_nm)),
        );
        if t.reported {
            a.reported_scenarios += 1;
        }
        for v in &t.per_vessel {
            dcpas.push(v.dcpa_nm);
            if let (Some(class), Some(c)) = (v.class, v.compliance) {
                if c != "not_applicable" {
                    let e = classes.entry(class).or_default();
                    e.dangerous += 1;
                    e.complied += usize::from(c == "complied");
                    e.explained += usize::from(v.explained);
                }
            }
        }
    }
    if a.scenarios == 0 {
        return None;
    }
    if a.reported_scenarios > 0 {
        for e in classes.values_mut() {
            e.complied_pct =
                (e.dangerous > 0).then(|| 100.0 * e.complied as f64 / e.dangerous as f64);
        }
        a.compliance = Some(classes);
    }
    dcpas.sort_by(f64::total_cmp);
    a.dcpa_min_nm = dcpas.first().copied();
    a.dcpa_p10_nm = quantile(&dcpas, 0.1);
    a.dcpa_median_nm = quantile(&dcpas, 0.5);
    a.reached_pct = Some(100.0 * a.reached as f64 / a.scenarios as f64);
    let mean_us = times.iter().sum::<f64>() / times.len() as f64;
    a.plans_per_s = (mean_us > 0.0).then(|| 1e6 / mean_us);
    Some(a)
}

/// The compliance columns' headers, one per class.
const CLASS_HEADERS: [&str; 5] = [
    "head-on",
    "crossing give-way",
    "crossing stand-on",
    "overtaking",
    "overtaken",
];

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// The encounter table: one row per category with vessels, a rule, the total.
pub fn table(categories: &[(&str, &TrafficAggregate)], total: &TrafficAggregate) -> String {
    let mut header = vec![
        "encounters",
        "scenarios",
        "vessels",
        "violations",
        "breaches",
        "reached",
    ];
    header.extend(CLASS_HEADERS);
    header.extend([
        "dcpa min",
        "dcpa p10",
        "dcpa median",
        "margin min",
        "plans/s",
    ]);
    let line = |name: &str, a: &TrafficAggregate| {
        let mut cells = vec![
            name.to_owned(),
            a.scenarios.to_string(),
            a.vessels.to_string(),
            a.violations.to_string(),
            if a.breach_steps > 0 {
                format!("{} ({} steps)", a.breached_scenarios, a.breach_steps)
            } else {
                "0".into()
            },
            match a.reached_pct {
                Some(p) => format!("{} ({p:.1}%)", a.reached),
                None => "-".into(),
            },
        ];
        for class in CLASSES {
            cells.push(match &a.compliance {
                // No reports from the planner at all.
                None => "–".into(),
                Some(m) => match m.get(class_name(class)) {
                    Some(c) if c.dangerous > 0 => format!(
                        "{:.1}% ({}/{})",
                        c.complied_pct.unwrap_or(0.0),
                        c.complied,
                        c.dangerous
                    ),
                    _ => "-".into(),
                },
            });
        }
        cells.extend([
            opt(a.dcpa_min_nm, 3),
            opt(a.dcpa_p10_nm, 3),
            opt(a.dcpa_median_nm, 3),
            opt(a.least_margin_nm, 3),
            opt(a.plans_per_s, 0),
        ]);
        cells
    };
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|h| (*h).to_owned()).collect()];
    rows.extend(categories.iter().map(|(n, a)| line(n, a)));
    let body = rows.len();
    rows.push(line("total", total));
    super::render(&rows, body)
}

/// One line under the encounter table: of the dangerous encounters of each class that
/// were not complied with, how many broke a rule only where another vessel's rule or
/// safety came first (`explained/not complied`); empty when none was breached.
pub fn explained_line(total: &TrafficAggregate) -> String {
    let Some(m) = &total.compliance else {
        return String::new();
    };
    let cells: Vec<String> = CLASSES
        .iter()
        .zip(CLASS_HEADERS)
        .filter_map(|(&class, header)| {
            let c = m.get(class_name(class))?;
            let breached = c.dangerous - c.complied;
            (breached > 0).then(|| format!("{header} {}/{breached}", c.explained))
        })
        .collect();
    if cells.is_empty() {
        return String::new();
    }
    format!(
        "not complied but explained (another vessel's rule or safety came first): {}\n",
        cells.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafield::Vec2;

    fn pt(t_s: f64, x: f64, y: f64) -> TrajectoryPoint {
        TrajectoryPoint {
            t_s,
            position: Vec2::new(x, y),
            course_deg: 0.0,
        }
    }

    /// A route straight through a vessel's path is a violation by both checks, and the
    /// closed form and the sampling agree on where.
    #[test]
    fn a_route_through_a_vessel_is_a_violation() {
        // Own ship north at 12 kn from (0, 0); the vessel crosses eastward at 12 kn from
        // (-1, 1): they meet at (0, 1) at 300 s.
        let route = [pt(0.0, 0.0, 0.0), pt(300.0, 0.0, 1.0), pt(600.0, 0.0, 2.0)];
        let v = Vessel {
            position: Vec2::new(-1.0, 1.0),
            course_deg: 90.0,
            speed_kn: 12.0,
            radius_nm: 0.1,
        };
        let (d, t) = closest(&route, &v);
        assert!(d < 1e-9 && (t - 300.0).abs() < 1e-6, "{d} {t}");
        assert!(sampled_min(&route, &v) < 1e-9);
        // Far to the east instead: both see 5 Nm or more.
        let far = Vessel {
            position: Vec2::new(5.0, 0.0),
            course_deg: 0.0,
            speed_kn: 12.0,
            radius_nm: 0.1,
        };
        assert!((closest(&route, &far).0 - 5.0).abs() < 1e-9);
        assert!((sampled_min(&route, &far) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.1), Some(1.0));
        assert_eq!(quantile(&v, 0.5), Some(5.0));
        assert_eq!(quantile(&v, 1.0), Some(10.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[3.0], 0.1), Some(3.0));
    }
}
