//! Prints `memory`'s ratios to `paper` and `oracle` on the bundled examples (issue 5's targets), for iterating on the strategy.
//!
//! ```text
//! cargo run --release -p flexteam-sim --example compare [SEEDS] [PACE]
//! ```
//!
//! For each example and 0, 1, 2 humans (pace PACE, default 1.0), runs SEEDS seeds
//! (default 100) of each strategy and prints medians: sensor operations and makespan as
//! ratios, invalid dispatches and stalls as counts. A chain task (a to b, stamp, b to c)
//! and a stacked palletizing variant are added, as the stall targets ask. `flexteam bench`
//! is the user-facing tool; this is the quick loop behind it.

#![allow(clippy::print_stdout)]

use flexteam_model::Registry;
use flexteam_sim::{Cell, HumanConfig, RunOptions, RunReport, Scenario, Strategy, simulate};
use std::path::PathBuf;

const CHAIN: &str = r##"<task name="chain" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="A" x="0.3" y="-0.4"/><position id="B" x="0.6" y="0"/><position id="C" x="0.3" y="0.4"/>
  </workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects><object id="p" type="part" at="A"/></objects>
  <operations>
    <operation id="a" template="pick-and-place" object="p" from="A" to="B"/>
    <operation id="s" template="stamp" object="p" at="B"/>
    <operation id="b" template="pick-and-place" object="p" from="B" to="C"/>
  </operations>
  <precedence><edge from="a" to="s"/><edge from="s" to="b"/></precedence>
</task>"##;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

fn scenario(humans: usize, pace: f64) -> Scenario {
    let mut s = Scenario::team(0, 1);
    for i in 1..=humans {
        let mut h = HumanConfig::new(format!("human-{i}"));
        h.pace = pace;
        s.humans.push(h);
    }
    s
}

fn runs(cell: &Cell, s: &Scenario, strategy: Strategy, seeds: u64) -> Vec<RunReport> {
    let options = RunOptions {
        trace: false,
        ..RunOptions::default()
    };
    (1..=seeds)
        .map(|seed| match simulate(cell, s, strategy, seed, &options) {
            Ok(r) => r.report,
            Err(e) => panic!("{} seed {seed}: {e}", strategy.name()),
        })
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100);
    let pace: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1.0);
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut tasks: Vec<(String, String)> = ["assembly", "palletizing", "stamping"]
        .iter()
        .map(|n| {
            let path = dir.join(format!("{n}.xml"));
            let xml = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (n.to_string(), xml)
        })
        .collect();
    tasks.push(("chain".into(), CHAIN.into()));
    let registry = Registry::default();
    println!(
        "{seeds} seeds, pace {pace}; medians; ratios are memory/paper and memory/oracle\n\
         {:<12} {:>2} | {:>6} {:>6} {:>6} {:>6} | {:>7} {:>7} {:>7} {:>6} {:>6} | {:>5} {:>5} {:>5} | {:>4}",
        "task",
        "h",
        "sens_p",
        "sens_m",
        "ratio",
        "target",
        "mk_p",
        "mk_m",
        "mk_o",
        "m/p",
        "m/o",
        "inv_p",
        "inv_m",
        "inv_o",
        "stl_m"
    );
    for (name, xml) in &tasks {
        let model = match flexteam_model::load(xml, &registry) {
            Ok(m) => m,
            Err(e) => panic!("{name}: {e}"),
        };
        let cell = match Cell::new(&model, &registry) {
            Ok(c) => c,
            Err(e) => panic!("{name}: {e}"),
        };
        for humans in 0..=2 {
            let s = scenario(humans, pace);
            let p = runs(&cell, &s, Strategy::Paper, seeds);
            let m = runs(&cell, &s, Strategy::Memory, seeds);
            let o = runs(&cell, &s, Strategy::Oracle, seeds);
            let med = |v: &[RunReport], f: fn(&RunReport) -> f64| median(v.iter().map(f).collect());
            let sens = |r: &RunReport| r.sensor_ops as f64;
            let mk = |r: &RunReport| r.makespan_s;
            let inv = |v: &[RunReport]| v.iter().map(|r| r.invalid_dispatches).sum::<u64>();
            let stalls = m.iter().filter(|r| r.stalled || !r.completed).count();
            let (sp, sm) = (med(&p, sens), med(&m, sens));
            let (mp, mm, mo) = (med(&p, mk), med(&m, mk), med(&o, mk));
            println!(
                "{:<12} {:>2} | {:>6.1} {:>6.1} {:>6.2} {:>6} | {:>7.1} {:>7.1} {:>7.1} {:>6.2} {:>6.2} | {:>5} {:>5} {:>5} | {:>4}",
                name,
                humans,
                sp,
                sm,
                sm / sp,
                if humans == 0 { "0.30" } else { "0.40" },
                mp,
                mm,
                mo,
                mm / mp,
                mm / mo,
                inv(&p),
                inv(&m),
                inv(&o),
                stalls
            );
        }
    }
}
