//! Tests of the whole figure: SVG content, equal scale, PNG text, large scenarios.

use super::*;
use resvg::tiny_skia;
use seafield::{
    Circle, EscapeStrategy, Goal, Obstacle, Outcome, PlannerConfig, Polygon, Ship, StuckReason,
    TrajectoryPoint, Vec2, plan::Escape,
};

/// The sample scenario: north from (0, 0) to (0, 12) past two islets.
fn scenario() -> Scenario {
    Scenario {
        name: Some("Two islets".into()),
        ship: Ship {
            position: Vec2::ZERO,
            course_deg: 0.0,
            speed_kn: 10.0,
            max_turn_rate_deg_per_min: None,
        },
        goal: Goal {
            position: Vec2::new(0.0, 12.0),
            radius_nm: 0.2,
        },
        obstacles: vec![
            Obstacle::Circle(Circle {
                center: Vec2::new(0.3, 4.0),
                radius_nm: 0.3,
            }),
            Obstacle::Circle(Circle {
                center: Vec2::new(-0.5, 8.0),
                radius_nm: 0.4,
            }),
        ],
        vessels: vec![],
        colregs: Default::default(),
        planner: PlannerConfig::default(),
    }
}

/// A curved route from (0, 0) to (0, 12): x = -1.1·sin(π·y/6)·…, a point every 30 s.
fn curved_plan() -> Plan {
    let n = 150;
    let points = (0..=n)
        .map(|i| {
            let y = 12.0 * i as f64 / n as f64;
            let x = -1.1 * (std::f64::consts::PI * y / 8.0).sin() * (1.0 - y / 12.0) * 1.6;
            TrajectoryPoint {
                t_s: 30.0 * i as f64,
                position: Vec2::new(x, y),
                course_deg: 0.0,
            }
        })
        .collect();
    Plan {
        outcome: Outcome::Reached,
        points,
        escapes: vec![],
        guide: None,
        encounters: vec![],
        vessel_breaches: vec![],
    }
}

fn opts() -> PlotOptions {
    PlotOptions::default()
}

fn decode(png: &[u8]) -> tiny_skia::Pixmap {
    tiny_skia::Pixmap::decode_png(png).expect("the PNG decodes")
}

/// Pixels darker than mid-grey in a rectangle.
fn dark_pixels(p: &tiny_skia::Pixmap, x0: u32, y0: u32, x1: u32, y1: u32) -> usize {
    let mut n = 0;
    for y in y0..y1.min(p.height()) {
        for x in x0..x1.min(p.width()) {
            let c = p.pixel(x, y).expect("inside");
            let luma = 0.299 * f64::from(c.red())
                + 0.587 * f64::from(c.green())
                + 0.114 * f64::from(c.blue());
            if luma < 110.0 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn svg_has_the_title_the_legend_and_the_route() {
    let (svg, drawn) = render(&scenario(), &curved_plan(), &opts()).expect("renders");
    assert!(
        svg.starts_with("<svg width=\"900\" height=\"900\" viewBox=\"0 0 3600 3600\""),
        "{}",
        &svg[..120]
    );
    assert!(svg.contains(">\nTwo islets\n</text>"), "title text");
    assert!(svg.contains("reached"), "status in the subtitle");
    assert!(svg.contains("min clearance"), "clearance in the subtitle");
    for entry in [
        "route (ticks every",
        "obstacle",
        "safety distance (1 Nm)",
        "detection range (1.5 Nm)",
        "start",
        "goal (d1 = 0.2 Nm)",
    ] {
        assert!(svg.contains(entry), "legend entry {entry}");
        assert!(
            drawn.legend.iter().any(|l| l.starts_with(entry)),
            "{entry} in {:?}",
            drawn.legend
        );
    }
    assert!(
        !drawn
            .legend
            .iter()
            .any(|l| l.contains("guide") || l.contains("escape") || l.contains("potential"))
    );
    assert!(
        svg.contains("x (Nm, east)") && svg.contains("y (Nm, north)"),
        "axis titles"
    );
    // The route is one continuous polyline in the route's colour with many points.
    let route = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#C62828\""))
        .map(|l| l.matches(',').count())
        .max()
        .expect("a route polyline");
    assert!(route > 100, "{route} points");
    // Time ticks every 10 minutes over 75 minutes.
    for t in ["10 min", "30 min", "1 h", "1 h 10 min"] {
        assert!(svg.contains(&format!(">\n{t}\n</text>")), "tick label {t}");
    }
    assert_eq!(drawn.obstacles_drawn, 2);
}

#[test]
fn title_comes_from_the_options_then_the_name_then_a_default() {
    let s = scenario();
    let p = curved_plan();
    let o = PlotOptions {
        title: Some("Figure 5: passing two islets".into()),
        ..opts()
    };
    assert_eq!(
        render(&s, &p, &o).expect("renders").1.title,
        "Figure 5: passing two islets"
    );
    assert_eq!(
        render(&s, &p, &opts()).expect("renders").1.title,
        "Two islets"
    );
    let unnamed = Scenario {
        name: None,
        ..scenario()
    };
    let (svg, d) = render(&unnamed, &p, &opts()).expect("renders");
    assert_eq!(d.title, "seafield route");
    assert!(svg.contains("seafield route"));
}

#[test]
fn both_axes_have_the_same_scale() {
    for (w, h) in [(900, 900), (1400, 700), (600, 1100), (333, 901)] {
        let o = PlotOptions {
            width_px: w,
            height_px: h,
            ..opts()
        };
        let (_, d) = render(&scenario(), &curved_plan(), &o).expect("renders");
        let (x, y) = d.chart_px_per_nm;
        assert!((x - y).abs() <= 1e-9 * x, "{w}x{h}: {x} vs {y} px per Nm");
        assert!((d.frame.px_per_nm_x() - d.frame.px_per_nm_y()).abs() <= 1e-9 * x);
        assert!((d.frame.scale() - x).abs() <= 1e-9 * x);
        assert_eq!(d.mapping_error_px, 0, "our mapping is plotters' mapping");
        // Everything that must be seen is in view.
        let v = d.frame.view;
        for p in [
            Vec2::ZERO,
            Vec2::new(0.0, 12.2),
            Vec2::new(0.3, 5.8),
            Vec2::new(-0.5, 9.9),
        ] {
            assert!(v.contains(p), "{w}x{h}: {p:?} outside {v:?}");
        }
    }
}

#[test]
fn png_decodes_at_the_requested_size() {
    for (w, h) in [(900, 900), (640, 480)] {
        let o = PlotOptions {
            width_px: w,
            height_px: h,
            ..opts()
        };
        let p = decode(&render_png(&scenario(), &curved_plan(), &o).expect("renders"));
        assert_eq!((p.width(), p.height()), (w, h));
    }
}

#[test]
fn png_really_has_text() {
    let s = scenario();
    let p = curved_plan();
    let with_title = decode(&render_png(&s, &p, &opts()).expect("renders"));
    // The title band (without the north arrow at the right) has dark glyph pixels.
    let title_px = dark_pixels(&with_title, 200, 8, 700, 36);
    assert!(
        title_px > 400,
        "only {title_px} dark pixels in the title band"
    );
    // A longer title darkens more of the band: the text is rendered, not a fixed shape.
    let o = PlotOptions {
        title: Some("A much longer title, drawn in the same band".into()),
        ..opts()
    };
    let longer = decode(&render_png(&s, &p, &o).expect("renders"));
    let longer_px = dark_pixels(&longer, 100, 8, 800, 36);
    assert!(longer_px > title_px + 300, "{longer_px} vs {title_px}");
    // Axis labels: the x-axis title under the plot.
    let axis_px = dark_pixels(&with_title, 380, 865, 560, 895);
    assert!(
        axis_px > 100,
        "only {axis_px} dark pixels at the x-axis title"
    );
}

#[test]
fn field_map_is_drawn_under_everything() {
    let o = PlotOptions {
        field: true,
        ..opts()
    };
    let (svg, d) = render(&scenario(), &curved_plan(), &o).expect("renders");
    assert!(d.legend.iter().any(|l| l.starts_with("potential")));
    assert!(d.legend.iter().any(|l| l == "infinite potential"));
    // Infinite cells (inside the safety distance) in their dark colour, as exact discs.
    assert!(svg.contains("fill=\"#3A3F4B\""));
    let cells = svg.matches("<rect").count();
    assert!(cells > 1000, "{cells} rects");
    assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
    let png = decode(&render_png(&scenario(), &curved_plan(), &o).expect("renders"));
    // The map colours the plot: the middle of the figure is not white.
    let c = png.pixel(700, 700).expect("inside");
    assert!(c.red() < 250 || c.green() < 250 || c.blue() < 250);
}

#[test]
fn guide_escapes_and_polygons_are_drawn() {
    let mut s = scenario();
    s.obstacles.push(Obstacle::Polygon(Polygon::new(vec![
        Vec2::new(2.0, 5.0),
        Vec2::new(3.5, 5.5),
        Vec2::new(3.0, 7.0),
        Vec2::new(2.4, 6.2),
    ])));
    // A U with a slot narrower than twice the safety distance: the offset outline folds,
    // so the ring is contoured instead.
    s.obstacles.push(Obstacle::Polygon(Polygon::new(vec![
        Vec2::new(-5.0, 1.0),
        Vec2::new(-3.0, 1.0),
        Vec2::new(-3.0, 3.0),
        Vec2::new(-3.9, 3.0),
        Vec2::new(-3.9, 1.5),
        Vec2::new(-4.1, 1.5),
        Vec2::new(-4.1, 3.0),
        Vec2::new(-5.0, 3.0),
    ])));
    let mut p = curved_plan();
    p.guide = Some(vec![
        Vec2::ZERO,
        Vec2::new(-1.2, 4.0),
        Vec2::new(0.9, 8.0),
        Vec2::new(0.0, 12.0),
    ]);
    p.escapes = vec![Escape {
        step: 40,
        position: p.points[40].position,
        strategy: EscapeStrategy::Guide,
    }];
    p.outcome = Outcome::Stuck {
        reason: StuckReason::NoCourse {
            at: Vec2::new(-1.2, 4.0),
            turn_limited: false,
        },
    };
    let (svg, d) = render(&s, &p, &opts()).expect("renders");
    assert!(
        d.legend.iter().any(|l| l == "global guide"),
        "{:?}",
        d.legend
    );
    assert!(
        d.legend.iter().any(|l| l == "escape (guide)"),
        "{:?}",
        d.legend
    );
    assert!(svg.contains("stuck: no course keeps the safety distance at (-1.200, 4.000) Nm"));
    assert!(
        svg.contains(">\nstuck  ·  length"),
        "status first in the subtitle"
    );
    assert!(svg.contains("1 escape"));
    assert_eq!(d.obstacles_drawn, 4);
    let png = decode(
        &render_png(
            &s,
            &p,
            &PlotOptions {
                field: true,
                ..opts()
            },
        )
        .expect("renders"),
    );
    assert_eq!(png.width(), 900);
}

#[test]
fn odd_plans_still_draw() {
    let s = scenario();
    let empty = Plan {
        outcome: Outcome::StepLimit,
        points: vec![],
        escapes: vec![],
        guide: None,
        encounters: vec![],
        vessel_breaches: vec![],
    };
    let svg = render_svg(&s, &empty, &opts()).expect("renders");
    assert!(svg.contains("step limit"));
    let one = Plan {
        points: vec![TrajectoryPoint {
            t_s: 0.0,
            position: Vec2::ZERO,
            course_deg: 0.0,
        }],
        ..empty.clone()
    };
    render_svg(
        &s,
        &one,
        &PlotOptions {
            field: true,
            ..opts()
        },
    )
    .expect("renders");
    let mut nan = curved_plan();
    nan.points[10].position = Vec2::new(f64::NAN, 3.0);
    nan.points[11].t_s = f64::NAN;
    render_png(&s, &nan, &opts()).expect("renders");
    let alone = Scenario {
        obstacles: vec![],
        ..scenario()
    };
    let (svg, d) = render(&alone, &curved_plan(), &opts()).expect("renders");
    assert!(!d.legend.iter().any(|l| l == "obstacle"));
    assert!(!svg.contains("min clearance"));
}

#[test]
fn sizes_outside_the_limits_are_refused() {
    for (w, h) in [(0, 900), (900, 10), (100_000, 900)] {
        let o = PlotOptions {
            width_px: w,
            height_px: h,
            ..opts()
        };
        assert!(matches!(
            render_svg(&scenario(), &curved_plan(), &o),
            Err(PlotError::InvalidSize { .. })
        ));
    }
}

/// 200 000 circles on a 60 × 60 Nm square around the route.
fn crowded() -> Scenario {
    scattered(60.0)
}

/// 200 000 circles on a `side` × `side` Nm square around the route.
fn scattered(side: f64) -> Scenario {
    let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let obstacles = (0..200_000)
        .map(|_| {
            let center = Vec2::new(side * (rnd() - 0.5), 6.0 + side * (rnd() - 0.5));
            Obstacle::Circle(Circle {
                center,
                radius_nm: 0.01 + 0.04 * rnd(),
            })
        })
        .collect();
    Scenario {
        name: Some("crowded".into()),
        obstacles,
        ..scenario()
    }
}

#[test]
fn two_hundred_thousand_circles_stay_small_and_fast() {
    let s = crowded();
    let p = curved_plan();
    let t = std::time::Instant::now();
    let (svg, d) = render(&s, &p, &opts()).expect("renders");
    let took = t.elapsed();
    eprintln!("200 000 circles: SVG of {} bytes in {took:?}", svg.len());
    assert!(took.as_secs_f64() < 30.0, "took {took:?}");
    assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
    assert_eq!(d.obstacles_drawn, view::MAX_DRAWN_OBSTACLES);
    assert!(
        svg.contains("200\u{2009}000 in all"),
        "the note says obstacles were left out"
    );
    let png = decode(&raster::svg_to_png(&svg, 900, 900).expect("rasterises"));
    assert_eq!(png.width(), 900);
}

#[test]
fn two_hundred_thousand_scattered_circles_with_the_field() {
    // About a hundred in view: each gets its own rings, and the field only looks at those.
    let s = scattered(1000.0);
    let t = std::time::Instant::now();
    let (svg, d) = render(
        &s,
        &curved_plan(),
        &PlotOptions {
            field: true,
            ..opts()
        },
    )
    .expect("renders");
    eprintln!(
        "200 000 scattered circles with the field: SVG of {} bytes in {:?}",
        svg.len(),
        t.elapsed()
    );
    assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
    assert!(
        d.obstacles_drawn > 20 && d.obstacles_drawn <= view::MAX_SEPARATE_RINGS,
        "{}",
        d.obstacles_drawn
    );
    assert!(svg.contains("obstacles in view"));
}

#[test]
#[ignore = "writes /tmp/seafield-plot-test-*.png to look at"]
fn write_test_figures() {
    let mut s = scenario();
    s.obstacles.push(Obstacle::Polygon(Polygon::new(vec![
        Vec2::new(2.0, 5.0),
        Vec2::new(3.5, 5.5),
        Vec2::new(3.0, 7.0),
        Vec2::new(2.4, 6.2),
    ])));
    s.obstacles.push(Obstacle::Polygon(Polygon::new(vec![
        Vec2::new(-5.0, 1.0),
        Vec2::new(-3.0, 1.0),
        Vec2::new(-3.0, 3.0),
        Vec2::new(-3.9, 3.0),
        Vec2::new(-3.9, 1.5),
        Vec2::new(-4.1, 1.5),
        Vec2::new(-4.1, 3.0),
        Vec2::new(-5.0, 3.0),
    ])));
    let mut p = curved_plan();
    p.guide = Some(vec![
        Vec2::ZERO,
        Vec2::new(-1.2, 4.0),
        Vec2::new(0.9, 8.0),
        Vec2::new(0.0, 12.0),
    ]);
    p.escapes = vec![Escape {
        step: 40,
        position: p.points[40].position,
        strategy: EscapeStrategy::Guide,
    }];
    p.outcome = Outcome::Stuck {
        reason: StuckReason::NoCourse {
            at: Vec2::new(-1.2, 4.0),
            turn_limited: false,
        },
    };
    std::fs::write(
        "/tmp/seafield-plot-test-mixed.svg",
        render_svg(&s, &p, &opts()).unwrap(),
    )
    .unwrap();
    std::fs::write(
        "/tmp/seafield-plot-test-mixed.png",
        render_png(&s, &p, &opts()).unwrap(),
    )
    .unwrap();
    let f = PlotOptions {
        field: true,
        width_px: 1200,
        height_px: 800,
        ..opts()
    };
    std::fs::write(
        "/tmp/seafield-plot-test-mixed-field.png",
        render_png(&s, &p, &f).unwrap(),
    )
    .unwrap();
    let c = crowded();
    std::fs::write(
        "/tmp/seafield-plot-test-crowded.png",
        render_png(&c, &curved_plan(), &opts()).unwrap(),
    )
    .unwrap();
    let sc = scattered(1000.0);
    std::fs::write(
        "/tmp/seafield-plot-test-scattered-field.png",
        render_png(
            &sc,
            &curved_plan(),
            &PlotOptions {
                field: true,
                ..opts()
            },
        )
        .unwrap(),
    )
    .unwrap();
}

#[test]
#[ignore = "writes /tmp/seafield-plot-test-*.png to look at"]
fn write_more_test_figures() {
    let s = scenario();
    let p = curved_plan();
    let small = PlotOptions {
        width_px: 420,
        height_px: 320,
        ..opts()
    };
    std::fs::write(
        "/tmp/seafield-plot-test-small.png",
        render_png(&s, &p, &small).unwrap(),
    )
    .unwrap();
    // Eastbound along a coast, 40 Nm, 4 hours.
    let mut coast = vec![Vec2::new(-5.0, -8.0)];
    for i in 0..=90 {
        let x = -5.0 + i as f64 * 0.55;
        coast.push(Vec2::new(
            x,
            -2.5 + 0.8 * (x * 0.7).sin() + 0.3 * (x * 2.3).cos(),
        ));
    }
    coast.push(Vec2::new(45.0, -8.0));
    let east = Scenario {
        name: Some("Along the coast".into()),
        ship: Ship {
            position: Vec2::ZERO,
            course_deg: 90.0,
            speed_kn: 10.0,
            max_turn_rate_deg_per_min: None,
        },
        goal: Goal {
            position: Vec2::new(40.0, 0.5),
            radius_nm: 0.3,
        },
        obstacles: vec![
            Obstacle::Polygon(Polygon::new(coast)),
            Obstacle::Circle(Circle {
                center: Vec2::new(15.0, 1.0),
                radius_nm: 0.6,
            }),
            Obstacle::Circle(Circle {
                center: Vec2::new(28.0, -0.2),
                radius_nm: 0.4,
            }),
        ],
        vessels: vec![],
        colregs: Default::default(),
        planner: PlannerConfig::default(),
    };
    let n = 480;
    let points: Vec<TrajectoryPoint> = (0..=n)
        .map(|i| {
            let x = 40.0 * i as f64 / n as f64;
            let y = 0.5 * x / 40.0 + 1.6 * (-(x - 15.0).powi(2) / 6.0).exp()
                - 1.5 * (-(x - 28.0).powi(2) / 5.0).exp() * 0.0
                + 1.2 * (-(x - 28.0).powi(2) / 5.0).exp();
            TrajectoryPoint {
                t_s: 30.0 * i as f64,
                position: Vec2::new(x, y),
                course_deg: 90.0,
            }
        })
        .collect();
    let ep = Plan {
        outcome: Outcome::Reached,
        points,
        escapes: vec![],
        guide: None,
        encounters: vec![],
        vessel_breaches: vec![],
    };
    let wide = PlotOptions {
        width_px: 1600,
        height_px: 700,
        ..opts()
    };
    std::fs::write(
        "/tmp/seafield-plot-test-east.png",
        render_png(&east, &ep, &wide).unwrap(),
    )
    .unwrap();
    std::fs::write(
        "/tmp/seafield-plot-test-east-field.png",
        render_png(
            &east,
            &ep,
            &PlotOptions {
                field: true,
                ..wide
            },
        )
        .unwrap(),
    )
    .unwrap();
}
