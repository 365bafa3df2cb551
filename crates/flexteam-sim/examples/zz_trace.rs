//! Temporary: prints one run's trace.
#![allow(clippy::print_stdout)]
use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let xml = std::fs::read_to_string(&a[1]).expect("xml");
    let humans: usize = a[2].parse().expect("h");
    let seed: u64 = a[3].parse().expect("seed");
    let strategy: Strategy = a
        .get(4)
        .map(|s| s.parse().expect("s"))
        .unwrap_or(Strategy::Memory);
    let registry = Registry::default();
    let model = flexteam_model::load(&xml, &registry).expect("m");
    let cell = Cell::new(&model, &registry).expect("c");
    let r = simulate(
        &cell,
        &Scenario::team(humans, 1),
        strategy,
        seed,
        &RunOptions::default(),
    )
    .expect("r");
    for l in &r.trace {
        println!("{l}");
    }
    println!("{:?}", r.report);
}
