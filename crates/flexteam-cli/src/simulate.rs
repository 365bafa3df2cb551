//! `flexteam simulate`: run a task model in the simulated cell and report who did what, how long it took and what the robot spent its time on.
//!
//! Outputs are never silently replaced: an existing `--trace` file, or an `--images`
//! folder that already holds files, is refused unless `--force` is given.

use crate::{INVALID, UNREADABLE, files, load_model, parallel, render, stderr, stdout, studio};
use anyhow::{Context, Result, bail};
use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, RunResult, Scenario, Strategy, simulate};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The task model (XML).
    task: PathBuf,
    /// Scenario file (TOML): robots, humans, joins, leaves, breaks, limits.
    #[arg(long, conflicts_with_all = ["humans", "robots"])]
    scenario: Option<PathBuf>,
    /// Without --scenario: this many simulated humans (human-1, ...), present the whole time (at most 10000).
    #[arg(long, default_value_t = 0, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(0..=flexteam_sim::MAX_TEAM_HUMANS as u64))]
    humans: usize,
    /// Without --scenario: this many robots (robot-1, ...; at most 1000).
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(0..=flexteam_sim::MAX_TEAM_ROBOTS as u64))]
    robots: usize,
    /// How the robot coordinates: `memory` (remembers and forgets, verified dispatches), `paper` (the paper's algorithm), `oracle` (reads the true state: a yardstick) or `verified-oracle` (the oracle, taking the images that verify each dispatch: what verifying costs).
    #[arg(long, value_enum, default_value_t = StrategyArg::Memory)]
    strategy: StrategyArg,
    /// Seed of the first run (default: the scenario's `seed`, else 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Run seeds seed .. seed+N-1, on all cores.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    runs: u64,
    /// Print {"runs": [...], "summary": {...}} instead of the summary text.
    #[arg(long)]
    json: bool,
    /// Write the run's events as JSON Lines (one run only).
    #[arg(long, value_name = "FILE.jsonl")]
    trace: Option<PathBuf>,
    /// Write every camera image as PNG into this folder (one run only).
    #[arg(long, value_name = "DIR")]
    images: Option<PathBuf>,
    /// Write a self-contained HTML page: a Gantt chart of every agent and the run's figures (one run only).
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Replace an existing trace or report file, and the images of an earlier run in the images folder.
    #[arg(long)]
    force: bool,
    /// Pace the run by the wall clock and print each trace event (a JSON line, as in --trace) as it happens. The simulation itself is computed first, deterministically; only the events' delivery is paced.
    #[arg(long, conflicts_with_all = ["json", "images"])]
    realtime: bool,
    /// With --realtime: simulated seconds per wall-clock second (1 is real time, 10 ten times faster).
    #[arg(long, default_value_t = 1.0, requires = "realtime")]
    speed: f64,
    /// With --realtime: serve the studio's live monitor on this address (127.0.0.1:0 picks a free port) and keep serving after the run until Ctrl-C.
    #[arg(long, value_name = "ADDR", requires = "realtime")]
    monitor: Option<String>,
    /// With --monitor: every request must carry this token (required for a non-loopback address).
    #[arg(long, requires = "monitor")]
    token: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum StrategyArg {
    Paper,
    Memory,
    Oracle,
    VerifiedOracle,
}

impl From<StrategyArg> for Strategy {
    fn from(s: StrategyArg) -> Strategy {
        match s {
            StrategyArg::Paper => Strategy::Paper,
            StrategyArg::Memory => Strategy::Memory,
            StrategyArg::Oracle => Strategy::Oracle,
            StrategyArg::VerifiedOracle => Strategy::VerifiedOracle,
        }
    }
}

pub fn run(args: SimulateArgs, registry: &Registry) -> Result<u8> {
    let Some((name, src, model)) = load_model(&args.task, registry)? else {
        return Ok(INVALID);
    };
    if !model.warnings.is_empty() {
        // A warning (a position out of reach) often explains what the run then shows.
        stderr(&render::human(
            &name,
            &src,
            &model.warnings,
            std::io::stderr().is_terminal(),
        ));
    }
    let scenario = match &args.scenario {
        Some(path) => {
            let text = crate::files::read_scenario(path)?;
            match Scenario::from_toml(&text) {
                Ok(s) => s,
                Err(e) => {
                    stderr(&format!("error: {}: {e}\n", path.display()));
                    return Ok(UNREADABLE);
                }
            }
        }
        None => {
            if args.humans == 0 && args.robots == 0 {
                // Said in the flags' terms: the scenario's message names file sections the
                // user never wrote.
                bail!(
                    "--robots 0 with no --humans: nobody would work; give --humans N, or leave --robots at 1"
                );
            }
            // Published task times run to thousands of seconds: with the hints, the default
            // limits grow with them, as in `bench --imported`, so that a long operation is
            // not taken for a stall.
            let mut s = Scenario::team(args.humans, args.robots);
            s.fit_to_hints(&model.task);
            s
        }
    };
    if args.runs > 1 && (args.trace.is_some() || args.images.is_some() || args.report.is_some()) {
        bail!(
            "--trace, --images and --report record a single run; drop --runs, or give --runs 1 with the --seed to record"
        );
    }
    let outputs = crate::files::given(&[
        ("--trace", &args.trace),
        ("--report", &args.report),
        ("--images", &args.images),
    ]);
    let inputs: Vec<&Path> = std::iter::once(args.task.as_path())
        .chain(args.scenario.as_deref())
        .collect();
    crate::files::distinct_outputs(&inputs, &outputs)?;
    for t in [&args.trace, &args.report].into_iter().flatten() {
        crate::files::check_new(t, args.force)?;
    }
    if let Some(dir) = &args.images {
        prepare_image_dir(dir, args.force)?;
    }
    let cell = Cell::new(&model, registry).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    // Like a model warning, a colour the camera cannot tell from another explains what the
    // run then shows: a stall, in silence.
    for w in cell.colour_warnings() {
        stderr(&format!("warning: {name}: {w}\n"));
    }
    // Said of the file (or the team asked for) before any run: each run would refuse it,
    // under its seed's name.
    if let Err(e) = cell.check_scenario(&scenario) {
        let of = args.scenario.as_ref().map_or_else(
            || format!("--robots {}", args.robots),
            |p| p.display().to_string(),
        );
        stderr(&format!("error: {of}: {e}\n"));
        return Ok(UNREADABLE);
    }
    let strategy: Strategy = args.strategy.into();
    let first = args.seed.unwrap_or(scenario.seed);
    if first.checked_add(args.runs - 1).is_none() {
        bail!(
            "--runs {} from seed {first} would go past the largest seed ({}); start from a smaller --seed",
            args.runs,
            u64::MAX
        );
    }
    let options = RunOptions {
        trace: args.trace.is_some() || args.report.is_some(),
        images: args.images.is_some(),
        ..RunOptions::default()
    };
    let (results, model) = if args.realtime {
        if args.runs > 1 {
            bail!("--realtime plays a single run; drop --runs");
        }
        let prepared = flexteam_studio::simulate::Prepared {
            model,
            cell,
            scenario,
            strategy,
            seed: first,
        };
        let ran = flexteam_studio::simulate::run(prepared, true)
            .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        realtime(&ran, &args)?;
        (vec![ran.result], ran.prepared.model)
    } else {
        let results = run_all(&cell, &scenario, strategy, first, args.runs, &options)?;
        (results, model)
    };

    // The recorded run's trace, as written to `--trace` and drawn by `--report`.
    let trace_text = results.first().map(|r| {
        let mut text = r.trace.join("\n");
        text.push('\n');
        text
    });
    if let (Some(path), Some(text)) = (&args.trace, &trace_text) {
        files::write_new(path, text.as_bytes(), args.force)?;
    }
    if let (Some(dir), Some(r)) = (&args.images, results.first()) {
        for c in &r.images {
            let png = flexteam_render::encode_png(&c.image)
                .map_err(|e| anyhow::anyhow!("image {}: {e}", c.index))?;
            let file = dir.join(format!("{:05}-{}.png", c.index, c.agent));
            files::write_atomic(&file, &png)?;
        }
    }
    if let (Some(path), Some(r), Some(text)) = (&args.report, results.first(), &trace_text) {
        let run = run_json(r)?;
        let html = flexteam_report::render_run(&model.task, &model.conditions, text, &run)
            .map_err(|e| anyhow::anyhow!("cannot draw the report: {e}"))?;
        files::write_new(path, html.as_bytes(), args.force)?;
    }
    if args.json {
        let reports: Vec<flexteam_sim::RunReport> =
            results.iter().map(|r| r.report.clone()).collect();
        let runs = results
            .iter()
            .map(run_json)
            .collect::<Result<Vec<_>, _>>()?;
        let doc = serde_json::json!({
            "runs": runs,
            "summary": flexteam_sim::summary(&reports),
        });
        stdout(&format!("{}\n", serde_json::to_string_pretty(&doc)?))?;
    } else {
        let ops: Vec<&str> = model
            .task
            .operations
            .iter()
            .map(|o| o.id.as_str())
            .collect();
        stdout(&human_summary(&results, &args, &ops))?;
    }
    Ok(0)
}

/// `--realtime`: prints each event when its time comes (× speed) and, with `--monitor`,
/// serves the live run to the studio's monitor, which then stays up until Ctrl-C.
fn realtime(ran: &flexteam_studio::simulate::Ran, args: &SimulateArgs) -> Result<()> {
    let speed = flexteam_studio::live::check_speed(Some(args.speed))
        .map_err(|e| anyhow::anyhow!("--speed: {e}"))?;
    let monitor = match &args.monitor {
        Some(text) => {
            let addr = studio::parse_bind("--monitor", text)?;
            studio::check_bind(
                addr,
                args.token.as_deref(),
                "--monitor",
                "watch the simulation",
            )?;
            Some(addr)
        }
        None => None,
    };
    let token = args.token.clone().filter(|t| !t.is_empty());
    studio::runtime()?.block_on(async {
        let state = flexteam_studio::AppState::new(None, token.clone());
        let server = match monitor {
            Some(addr) => Some(studio::Server::bind(addr, state.clone(), "--monitor").await?),
            None => None,
        };
        let run = state.live().start(ran, speed);
        if let Some(s) = &server {
            let url = studio::page_url(s.addr, token.as_deref(), None, Some(&run.id));
            stderr(&format!("flexteam monitor: {url}\n"));
            studio::warn_if_placeholder();
        }
        let mut follower = run.follow();
        loop {
            tokio::select! {
                next = follower.next() => {
                    let Some(message) = next else { break };
                    if let flexteam_studio::api::LiveMessage::Event { event, .. } = message {
                        stdout(&format!("{}\n", serde_json::to_string(&event)?))?;
                    }
                }
                r = tokio::signal::ctrl_c() => {
                    r.context("cannot wait for Ctrl-C")?;
                    bail!("interrupted");
                }
            }
        }
        if let Some(s) = server {
            stderr("the run is over; the monitor keeps showing it until Ctrl-C\n");
            s.until_ctrl_c().await?;
        }
        Ok(())
    })
}

/// An images folder is created if missing; an existing one must be empty unless `force`.
fn prepare_image_dir(dir: &Path, force: bool) -> Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            bail!("{} exists and is not a folder", dir.display());
        }
        let occupied = std::fs::read_dir(dir)
            .with_context(|| format!("cannot read {}", dir.display()))?
            .next()
            .is_some();
        if occupied && !force {
            bail!(
                "{} is not empty; choose an empty or new folder, or add --force to write into it",
                dir.display()
            );
        }
        if force {
            // Images of an earlier run would be mistaken for this one's; only files named
            // the way this command names them are removed, nothing else in the folder.
            for entry in
                std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?
            {
                let path = entry?.path();
                if path
                    .file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(is_camera_image_name)
                {
                    std::fs::remove_file(&path).with_context(|| {
                        format!("cannot remove the old image {}", path.display())
                    })?;
                }
            }
        }
    } else {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    Ok(())
}

/// `00012-robot-1.png`: the names `--images` gives camera images.
fn is_camera_image_name(name: &str) -> bool {
    let Some(stem) = name.strip_suffix(".png") else {
        return false;
    };
    let (index, agent) = stem.split_at(stem.len().min(5));
    index.len() == 5
        && index.bytes().all(|b| b.is_ascii_digit())
        && agent.starts_with('-')
        && agent.len() > 1
}

/// Runs the seeds on every core, results in seed order; a progress bar on a terminal.
fn run_all(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    first: u64,
    runs: u64,
    options: &RunOptions,
) -> Result<Vec<RunResult>> {
    let seeds: Vec<u64> = (0..runs).map(|i| first.wrapping_add(i)).collect();
    let results = parallel::map(&seeds, "runs", |&seed| {
        simulate(cell, scenario, strategy, seed, options)
    })?;
    seeds
        .iter()
        .zip(results)
        .map(|(seed, r)| r.map_err(|e| anyhow::anyhow!("seed {seed}: {e}")))
        .collect()
}

/// One RUN of `--json`: the spec's report, then the operations the robots gave up on
/// (`memory`'s bounded retries, which the spec says are reported to the user), each with its
/// operation, so that a script sees them as the terminal's summary shows them.
fn run_json(r: &RunResult) -> serde_json::Result<serde_json::Value> {
    let mut v = serde_json::to_value(&r.report)?;
    if let serde_json::Value::Object(m) = &mut v {
        let gave_up: Vec<serde_json::Value> = r
            .gave_up
            .iter()
            .map(|g| {
                serde_json::json!({
                    "t": g.t,
                    "agent": g.agent,
                    "op": g.op,
                    "failures": g.failures,
                    "reason": g.reason,
                })
            })
            .collect();
        m.insert("gave_up".into(), gave_up.into());
    }
    Ok(v)
}

/// `ops`: the task's operation ids, for what a run that did not complete left undone.
fn human_summary(results: &[RunResult], args: &SimulateArgs, ops: &[&str]) -> String {
    let mut s = String::new();
    let Some(first) = results.first() else {
        return s;
    };
    let r = &first.report;
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    s.push_str(&format!(
        "{}: strategy {}, {}, {}\n",
        r.task,
        r.strategy,
        plural(r.robots, "robot"),
        plural(r.humans, "human")
    ));
    if results.len() == 1 {
        let outcome = if r.completed {
            format!("completed in {:.1} s", r.makespan_s)
        } else if r.stalled {
            format!(
                "STALLED: no operation completed for a while; stopped at {:.1} s",
                r.makespan_s
            )
        } else {
            format!("not completed within {:.1} s", r.makespan_s)
        };
        s.push_str(&format!("seed {}: {outcome}\n", r.seed));
        if !r.completed {
            // What was left, by name: "stalled" alone sent the user looking for it.
            let undone: Vec<&str> = ops
                .iter()
                .copied()
                .filter(|op| !first.done.iter().any(|d| d.op == *op))
                .collect();
            // A few names point the user at the problem; 40,000 made one line of 450 KB.
            const SHOWN: usize = 20;
            if undone.len() > SHOWN {
                s.push_str(&format!(
                    "not done: {} and {} more\n",
                    undone[..SHOWN].join(", "),
                    undone.len() - SHOWN
                ));
            } else if !undone.is_empty() {
                s.push_str(&format!("not done: {}\n", undone.join(", ")));
            }
        }
        s.push('\n');
        s.push_str("who did what:\n");
        for (agent, n) in &r.done_by.0 {
            let ops: Vec<&str> = first
                .done
                .iter()
                .filter(|d| &d.agent == agent)
                .map(|d| d.op.as_str())
                .collect();
            s.push_str(&format!("  {agent:<12} {:>3}  {}\n", n, ops.join(", ")));
        }
        s.push_str(&format!(
            "\nsensor operations: {} ({} images), camera travel {:.2} m\n",
            r.sensor_ops, r.images, r.camera_travel_m
        ));
        let t = &r.robot_time_s;
        s.push_str(&format!(
            "robot time: executing {:.1} s, sensing {:.1} s, idle {:.1} s\n",
            t.executing, t.sensing, t.idle
        ));
        s.push_str(&format!(
            "failed dispatches: {}, invalid dispatches: {}, time near people: {:.1} s\n",
            r.failed_dispatches, r.invalid_dispatches, r.near_human_s
        ));
        for g in &first.gave_up {
            s.push_str(&format!(
                "{} gave up `{}` at {:.1} s after {} failures ({}); left to the people for now\n",
                g.agent, g.op, g.t, g.failures, g.reason
            ));
        }
        if let Some(p) = &args.trace {
            s.push_str(&format!("trace written to {}\n", p.display()));
        }
        if let Some(p) = &args.report {
            s.push_str(&format!("report written to {}\n", p.display()));
        }
        if let Some(p) = &args.images {
            s.push_str(&format!(
                "{} images written to {}\n",
                first.images.len(),
                p.display()
            ));
        }
        return s;
    }
    let reports: Vec<&flexteam_sim::RunReport> = results.iter().map(|r| &r.report).collect();
    let n = reports.len();
    let completed = reports.iter().filter(|r| r.completed).count();
    let stalled = reports.iter().filter(|r| r.stalled).count();
    s.push_str(&format!(
        "{n} runs (seeds {}..{}): {completed} completed, {stalled} stalled\n",
        reports[0].seed,
        reports[n - 1].seed
    ));
    let stat = |f: &dyn Fn(&flexteam_sim::RunReport) -> f64| {
        let mut xs: Vec<f64> = reports.iter().map(|r| f(r)).collect();
        xs.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            xs[n / 2]
        } else {
            (xs[n / 2 - 1] + xs[n / 2]) / 2.0
        };
        format!("median {median:.1}, min {:.1}, max {:.1}", xs[0], xs[n - 1])
    };
    s.push_str(&format!("makespan s:        {}\n", stat(&|r| r.makespan_s)));
    s.push_str(&format!(
        "sensor operations: {}\n",
        stat(&|r| r.sensor_ops as f64)
    ));
    s.push_str(&format!(
        "robot executing s: {}\n",
        stat(&|r| r.robot_time_s.executing)
    ));
    s.push_str(&format!(
        "robot sensing s:   {}\n",
        stat(&|r| r.robot_time_s.sensing)
    ));
    s.push_str(&format!(
        "robot idle s:      {}\n",
        stat(&|r| r.robot_time_s.idle)
    ));
    s.push_str(&format!(
        "failed dispatches: {} in all, invalid dispatches: {} in all\n",
        reports.iter().map(|r| r.failed_dispatches).sum::<u64>(),
        reports.iter().map(|r| r.invalid_dispatches).sum::<u64>()
    ));
    s
}
