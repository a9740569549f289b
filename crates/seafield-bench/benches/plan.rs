//! Planning benchmarks: the paper's four situations, and a long route past thousands of
//! obstacles split into its stages (parse, plan, metrics, report) to show where the time
//! goes. Run with `cargo bench -p seafield-bench`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use seafield_bench::{examples_dir, long_route};

fn paper_situations(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper");
    for n in 1..=4 {
        let path = examples_dir().join(format!("paper/situation-{n}.toml"));
        let scenario = seafield_io::read_scenario(&path).expect("bundled example parses");
        g.bench_function(format!("situation-{n}"), |b| {
            b.iter(|| seafield::plan(black_box(&scenario)).expect("valid"))
        });
    }
    g.finish();
}

fn long_route_stages(c: &mut Criterion) {
    let scenario = long_route(10_000, 3_000, 7);
    let planner = seafield::Planner::new(&scenario).expect("valid");
    let plan = planner.plan();
    eprintln!(
        "long route: {} after {} steps, {} obstacles",
        plan.outcome.status(),
        plan.steps(),
        scenario.obstacles.len()
    );
    let mut g = c.benchmark_group("long_route_3000_obstacles");
    g.sample_size(20);
    g.bench_function("plan", |b| b.iter(|| planner.plan()));
    g.bench_function("index_and_plan", |b| {
        b.iter(|| seafield::plan(black_box(&scenario)).expect("valid"))
    });
    g.bench_function("metrics", |b| {
        b.iter(|| seafield::metrics::evaluate(&plan.points, &scenario.obstacles))
    });
    // The rest of `seafield plan`: parsing the file, writing the report, and the bare
    // file reads and writes as the floor they are compared with.
    let text = seafield_io::scenario_to_toml(&scenario);
    let metrics = seafield::metrics::evaluate(&plan.points, &scenario.obstacles);
    let report = seafield_io::report_to_json(&seafield_io::Report::new(&scenario, &plan, &metrics));
    let dir = std::env::temp_dir().join("seafield-bench");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (scenario_file, report_file) = (dir.join("long.toml"), dir.join("report.json"));
    std::fs::write(&scenario_file, &text).expect("write scenario");
    eprintln!(
        "long route: scenario {} bytes, report {} bytes",
        text.len(),
        report.len()
    );
    g.bench_function("parse_toml", |b| {
        b.iter(|| {
            seafield_io::parse_scenario(black_box(&text), seafield_io::Format::Toml)
                .expect("parses")
        })
    });
    g.bench_function("report_json", |b| {
        b.iter(|| {
            seafield_io::report_to_json(&seafield_io::Report::new(&scenario, &plan, &metrics))
        })
    });
    g.bench_function("file_read_and_write_only", |b| {
        b.iter(|| {
            let bytes = std::fs::read(&scenario_file).expect("read");
            std::fs::write(&report_file, report.as_bytes()).expect("write");
            bytes.len()
        })
    });
    g.finish();
}

criterion_group!(benches, paper_situations, long_route_stages);
criterion_main!(benches);
