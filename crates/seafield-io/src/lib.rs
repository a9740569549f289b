//! # seafield-io
//!
//! File formats for [`seafield`]: scenarios in TOML or JSON, the JSON report of a plan, the
//! route as CSV, and safe file output. It works over strings, readers and writers, with a few
//! small path helpers; it knows nothing of command lines. [`ais`] reads AIS targets from
//! NMEA 0183 `!AIVDM` sentences and places them in a frame as vessels. [`export`] writes a
//! planned route as GeoJSON, GPX 1.1 or RTZ 1.1 and reads routes back to be checked.
//!
//! # Scenario format
//! ```toml
//! name = "free text"                  # optional
//! [ship]
//! position = [0.0, 0.0]               # [x, y] Nm, x east, y north
//! course = 0.0                        # degrees true
//! speed = 10.0                        # knots, > 0
//! max_turn_rate = 60.0                # optional, degrees per minute; absent = unlimited
//! [goal]
//! position = [0.0, 12.0]
//! radius = 0.2                        # optional: d1, Nm
//! [planner]                           # every key optional, defaults from PlannerConfig
//! attraction = 1.0                    # kp
//! repulsion = 0.3                     # ko
//! detection_range = 1.5               # Nm, > safety_distance
//! safety_distance = 1.0               # Nm
//! time_step = 30.0                    # s
//! max_steps = 20000
//! escape = "guide"                    # guide, wall-follow, random, none
//! follow_guide = false
//! repulsion_from = "safety-boundary"  # or "obstacle"
//! circulation = 1.0                   # >= 0; 0 is the paper's field
//! seed = 1
//! [[obstacles]]
//! kind = "circle"
//! center = [0.3, 4.0]
//! radius = 0.2
//! [[obstacles]]
//! kind = "polygon"
//! vertices = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]  # open or closed ring, either winding
//! [[vessels]]                         # other ships, on straight lines at constant speed
//! position = [0.0, 20.0]
//! course = 180.0
//! speed = 12.0
//! radius = 0.1                        # optional, default 0
//! [colregs]                           # every key optional, defaults from ColregsConfig
//! head_on_bearing = 6.0               # degrees: head-on within ±this of each bow
//! head_on_course = 10.0               # degrees: and courses within this of reciprocal
//! overtaking_abaft_beam = 22.5        # degrees abaft the beam (rule 13)
//! min_alteration = 30.0               # degrees: a readily apparent alteration (rule 8)
//! horizon = 1200.0                    # s: dangerous only with TCPA within this
//! stand_on_act_tcpa = 360.0           # s: the stand-on ship may act (rule 17(a)(ii))
//! stand_on_act_range = 2.0            # Nm: ... or when this near
//! [frame]                             # optional: a geographic scenario
//! origin = { lat = 60.0, lon = 4.5 }  # WGS84 degrees; then any position above may be
//!                                     # { lat = .., lon = .. } as well as [x, y]
//! ```
//! With a `[frame]`, positions are projected about the origin (azimuthal equidistant,
//! [`seafield::frame`]), must be within [`seafield::frame::MAX_RADIUS_NM`] of it, and the
//! scenario to plan with has its keep-away lengths inflated by the projection's scale error
//! ([`seafield::Frame::for_planning`]); [`read_scenario_file`] returns both.
//! JSON has the same keys and nesting (`{"ship": {"position": [0, 0], ...}, "obstacles":
//! [{"kind": "circle", ...}]}`); `null` is the same as an absent key where the key is
//! optional, and refused where it is required (`ship.speed: expected a number, found
//! null`). Integers are accepted wherever a number is.
//!
//! # Errors
//! Every [`ScenarioError`] displays as one line naming the file (when read from one), the
//! field path (`obstacles[2].radius`, 0-based) and the bad value:
//! `x.toml: ship.speed = -3: must be greater than 0`,
//! `x.toml: planner.time_stp: unknown key (did you mean 'time_step'?)`.
//!
//! # Example
//! ```
//! use seafield_io::{parse_scenario, Format, Report};
//!
//! let scenario = parse_scenario(
//!     r#"
//!     [ship]
//!     position = [0, 0]
//!     course = 0
//!     speed = 10
//!     [goal]
//!     position = [0, 12]
//!     "#,
//!     Format::Toml,
//! )?;
//! let plan = seafield::plan(&scenario)?;
//! let metrics = seafield::metrics::evaluate(&plan.points, &scenario.obstacles);
//! let json = seafield_io::report_to_json(&Report::new(&scenario, &plan, &metrics));
//! assert!(json.contains("\"status\""));
//!
//! let err = parse_scenario("[ship]\nspeed = \"fast\"\n", Format::Toml).unwrap_err();
//! assert_eq!(err.to_string(), r#"ship.speed: expected a number, found a string "fast""#);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod ais;
mod batched;
pub mod chart;
mod csv;
mod error;
pub mod export;
mod input;
mod output;
mod planning;
mod report;
mod scenario;
mod scenario_writer;
mod schema;
mod tables;
mod text;
mod traffic;

pub use csv::{
    ROUTE_CSV_GEO_HEADER, ROUTE_CSV_HEADER, write_route_csv, write_route_csv_in_frame,
    write_scenario_route_csv,
};
pub use error::{ScenarioError, ScenarioErrorKind};
pub use input::{MAX_INPUT_BYTES, read_input};
pub use output::{OutputError, Staged, check_writable, write_atomic, write_file_atomic};
pub use planning::{Planned, plan_report};
pub use report::{
    EscapePoint, GeoPoint, PROJECTION, Report, ReportFrame, ReportPoint, read_report,
    report_to_json, write_report,
};
pub use scenario::{
    ChartSet, Format, LoadedChart, ScenarioFile, parse_scenario, parse_scenario_bytes,
    parse_scenario_file, parse_scenario_file_bytes, read_scenario, read_scenario_file,
    read_scenario_file_with,
};
pub use scenario_writer::{scenario_to_json, scenario_to_toml};
pub use traffic::{ReportAlteration, ReportEncounter, ReportVesselBreach};
