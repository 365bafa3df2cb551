//! Criterion benches of whole simulated runs, images rendered and classified: the budgets of issue 3.
//!
//! - 1,000 seeded runs of `examples/palletizing.xml` with one human and one robot: < 3 s of CPU.
//! - one robot-only run of a generated 10,000-operation palletizing model: < 3 s; and of a
//!   1,000-operation one, to show the growth (ratio at most 12).

use criterion::{Criterion, criterion_group, criterion_main};
use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};
use std::hint::black_box;
use std::time::Duration;

fn cell(xml: &str) -> Cell {
    let registry = Registry::default();
    let model = flexteam_model::load(xml, &registry).expect("valid model");
    Cell::new(&model, &registry).expect("cell")
}

fn options() -> RunOptions {
    RunOptions {
        trace: false,
        ..RunOptions::default()
    }
}

fn bench(c: &mut Criterion) {
    let xml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/palletizing.xml"
    ))
    .expect("example");
    let example = cell(&xml);
    let team = Scenario::team(1, 1);
    let mut g = c.benchmark_group("palletizing.xml, 1 robot + 1 human");
    g.sample_size(10).warm_up_time(Duration::from_secs(1));
    g.bench_function("1000 seeded runs", |b| {
        b.iter(|| {
            let mut images = 0;
            for seed in 1..=1000 {
                let r = simulate(&example, &team, Strategy::Paper, seed, &options()).expect("run");
                images += r.report.images;
            }
            black_box(images)
        });
    });
    g.finish();

    let mut g = c.benchmark_group("generated palletizing, 1 robot");
    g.sample_size(10).warm_up_time(Duration::from_secs(1));
    for bottles in [500usize, 5000] {
        let model = cell(&flexteam_model::write::to_xml(
            &flexteam_model::generate::palletizing(bottles, false),
        ));
        // A gantry-sized cell takes hours of simulated time: lift the 3600 s limit.
        let mut alone = Scenario::team(0, 1);
        alone.max_time_s = 1.0e9;
        let ops = bottles * 2;
        let check = simulate(&model, &alone, Strategy::Paper, 1, &options()).expect("run");
        assert!(
            check.report.completed,
            "{ops} operations: {:?}",
            check.report
        );
        g.bench_function(format!("{ops} operations, one run"), |b| {
            b.iter(|| simulate(&model, &alone, Strategy::Paper, 1, &options()).expect("run"));
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
