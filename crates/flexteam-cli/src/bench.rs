//! `flexteam bench`: every strategy on the same seeds, per task and team size, with ratios to `paper` and `oracle`; with `--imported`, the published graphs of `../shared/benchmarks` against scheduling bounds.
//!
//! This module finds the files, runs the simulations on every core (the runner shared with
//! `simulate --runs`) and writes the outputs; `flexteam-bench` does the arithmetic and the
//! rendering. Output files are never replaced without `--force`, and that is checked
//! before anything runs, so a long bench does not end in a refusal.

use crate::{INVALID, files, load_model, parallel, render, scale, stderr, stdout};
use anyhow::{Context, Result, bail};
use flexteam_bench::imported::{self, Imported, Timing};
use flexteam_bench::{Bench, Settings, TaskSource};
use flexteam_import::{Format, ImportOptions};
use flexteam_model::{Registry, Task};
use flexteam_sim::{Cell, RunOptions, RunReport, Scenario, Strategy, simulate};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The team sizes of the imported section (issue 7: 1 robot and 1 to 3 humans).
const IMPORTED_HUMANS: [usize; 3] = [1, 2, 3];
/// More humans than this in `--humans` is a typo, not an experiment.
const MAX_HUMANS: usize = 100;

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Task models (XML). Default: every model in the workspace's examples/, one per task name.
    tasks: Vec<PathBuf>,
    /// Comma-separated strategies, in the order of the rows [default: every strategy: paper,memory,oracle,verified-oracle].
    #[arg(long, value_name = "LIST", value_parser = parse_strategies)]
    strategies: Option<StrategyList>,
    /// Comma-separated team sizes: how many humans work with the one robot.
    #[arg(long, value_name = "LIST", value_parser = parse_humans, default_value = "0,1,2")]
    humans: HumanList,
    /// Run seeds 1..N for every strategy and team size.
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    seeds: u64,
    /// Print the tables as one JSON document instead of text.
    #[arg(long)]
    json: bool,
    /// Write a self-contained HTML page with the tables and box plots per strategy.
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Write the tables as Markdown, with the command that regenerates them (docs/benchmarks.md).
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
    /// Also run every graph of <workspace>/../shared/benchmarks (1 robot, 1 to 3 humans)
    /// against the lower bound and the list schedule.
    #[arg(long)]
    imported: bool,
    /// The folder of published graphs for --imported (implies --imported).
    #[arg(long, value_name = "DIR")]
    benchmarks: Option<PathBuf>,
    /// Seeds 1..N for the imported graphs, whose runs are long (implies --imported) [default: --seeds].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    imported_seeds: Option<u64>,
    /// Replace existing --report and --markdown files.
    #[arg(long)]
    force: bool,
    /// Instead of the tables: `memory` on generated tasks of these numbers of operations
    /// (comma-separated, e.g. 1000,10000,100000), for time, peak memory and time per
    /// coordination step. --markdown writes docs/scale.md's table.
    #[arg(long, value_name = "LIST", value_parser = scale::parse_sizes, conflicts_with_all = ["tasks", "strategies", "report", "imported", "benchmarks", "imported_seeds"])]
    scale: Option<scale::Sizes>,
    /// Instead of the tables: the coordination round trip and claim over Zenoh on loopback
    /// with these numbers of robots (comma-separated, e.g. 1,2,4,8), and the overhead as a
    /// share of robot time. --markdown writes the table to a file.
    #[arg(long, value_name = "LIST", value_parser = crate::zenoh_bench::parse_robots, conflicts_with_all = ["tasks", "strategies", "report", "imported", "benchmarks", "imported_seeds", "scale"])]
    zenoh: Option<crate::zenoh_bench::RobotCounts>,
    /// One size of --scale, run in a process of its own (internal).
    #[arg(long, value_name = "N", hide = true)]
    scale_child: Option<usize>,
    /// The humans of a --scale-child run (internal).
    #[arg(long, value_name = "N", hide = true, default_value_t = 0)]
    scale_humans: usize,
}

/// `--strategies`, parsed and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyList(Vec<Strategy>);

/// `--humans`, parsed and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanList(Vec<usize>);

fn known_strategies() -> String {
    Strategy::ALL
        .iter()
        .map(|s| s.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The items of a comma-separated list; an empty item (`a,,b`, a trailing comma) is an error.
fn items<'a>(list: &'a str, example: &str) -> Result<Vec<&'a str>, String> {
    let parts: Vec<&str> = list.split(',').map(str::trim).collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!(
            "`{list}` has an empty item; separate the items by single commas, e.g. {example}"
        ));
    }
    Ok(parts)
}

fn parse_strategies(list: &str) -> Result<StrategyList, String> {
    let mut out: Vec<Strategy> = Vec::new();
    for name in items(list, "paper,oracle")? {
        // The engine's names, so a new strategy is accepted as soon as the engine has it.
        let s: Strategy = name.parse().map_err(|_| {
            format!(
                "unknown strategy `{name}`; the strategies are {}",
                known_strategies()
            )
        })?;
        if out.contains(&s) {
            return Err(format!("`{name}` is listed twice"));
        }
        out.push(s);
    }
    Ok(StrategyList(out))
}

fn parse_humans(list: &str) -> Result<HumanList, String> {
    let mut out: Vec<usize> = Vec::new();
    for item in items(list, "0,1,2")? {
        let n: usize = item.parse().map_err(|_| {
            format!("`{item}` is not a number of humans; give whole numbers such as 0,1,2")
        })?;
        if n > MAX_HUMANS {
            return Err(format!(
                "{n} humans is more than the {MAX_HUMANS} a bench runs"
            ));
        }
        if out.contains(&n) {
            return Err(format!("{n} humans is listed twice"));
        }
        out.push(n);
    }
    Ok(HumanList(out))
}

/// A task to run: its cell, how the output names it, and the scenario limits it needs.
struct Loaded {
    source: TaskSource,
    cell: Cell,
    /// `stall_after_s` and `max_time_s`, when not the defaults (imported graphs).
    limits: Option<(f64, f64)>,
}

impl Loaded {
    fn scenario(&self, humans: usize) -> Scenario {
        let mut s = Scenario::team(humans, 1);
        if let Some((stall, max)) = self.limits {
            s.stall_after_s = stall;
            s.max_time_s = max;
        }
        s
    }
}

/// One simulation.
struct Job {
    /// Index into the examples, or (with `imported`) into the imported graphs.
    task: usize,
    imported: bool,
    humans: usize,
    strategy: Strategy,
    seed: u64,
}

pub fn run(args: BenchArgs, registry: &Registry) -> Result<u8> {
    let strategies: Vec<Strategy> = args
        .strategies
        .clone()
        .map_or_else(|| Strategy::ALL.to_vec(), |s| s.0);
    let names: Vec<String> = strategies.iter().map(|s| s.name().to_string()).collect();
    let imported_on = args.imported || args.benchmarks.is_some() || args.imported_seeds.is_some();
    let imported_seeds = args.imported_seeds.unwrap_or(args.seeds);
    if let Some(n) = args.scale_child {
        return scale::child(n, args.scale_humans, registry);
    }
    check_outputs(&args)?;
    if let Some(robots) = &args.zenoh {
        return crate::zenoh_bench::run(&robots.0, args.markdown.as_deref(), args.force, registry);
    }
    if let Some(sizes) = &args.scale {
        return scale::run(&sizes.0, args.json, args.markdown.as_deref(), args.force);
    }

    let root = workspace_root();
    let Some(tasks) = load_tasks(&args.tasks, &root, registry)? else {
        return Ok(INVALID);
    };
    let (bench_dir, bench_name) = match &args.benchmarks {
        Some(d) => (d.clone(), d.display().to_string()),
        None => (
            root.join("../shared/benchmarks"),
            "../shared/benchmarks".to_string(),
        ),
    };
    let graphs = if imported_on {
        load_graphs(&bench_dir, registry)?
    } else {
        Vec::new()
    };
    let timing = if imported_on {
        probe_timing(registry)?
    } else {
        Timing::default()
    };

    // The long graphs first: threads that finish early then pick up the short runs.
    let mut jobs: Vec<Job> = Vec::new();
    for (task, _) in graphs.iter().enumerate() {
        push_jobs(
            &mut jobs,
            task,
            true,
            &IMPORTED_HUMANS,
            &strategies,
            imported_seeds,
        );
    }
    for (task, _) in tasks.iter().enumerate() {
        push_jobs(
            &mut jobs,
            task,
            false,
            &args.humans.0,
            &strategies,
            args.seeds,
        );
    }
    let options = RunOptions {
        trace: false,
        images: false,
        ..RunOptions::default()
    };
    let results = parallel::map(&jobs, "runs", |j| {
        let list = if j.imported { &graphs } else { &tasks };
        let task = &list[j.task];
        let scenario = task.scenario(j.humans);
        simulate(&task.cell, &scenario, j.strategy, j.seed, &options).map(|r| r.report)
    })?;
    let mut example_runs: Vec<RunReport> = Vec::new();
    let mut graph_runs: Vec<Vec<RunReport>> = vec![Vec::new(); graphs.len()];
    for (j, r) in jobs.iter().zip(results) {
        let list = if j.imported { &graphs } else { &tasks };
        let report = r.map_err(|e| {
            anyhow::anyhow!(
                "{}, strategy {}, {} humans, seed {}: {e}",
                list[j.task].source.file,
                j.strategy,
                j.humans,
                j.seed
            )
        })?;
        if j.imported {
            graph_runs[j.task].push(report);
        } else {
            example_runs.push(report);
        }
    }

    let imported = imported_on
        .then(|| -> Result<Imported> {
            let mut rows = Vec::new();
            for (g, runs) in graphs.iter().zip(&graph_runs) {
                for &h in &IMPORTED_HUMANS {
                    let scenario = g.scenario(h);
                    let robot = scenario
                        .robots
                        .first()
                        .context("a scenario without its robot")?;
                    let durations = imported::durations(&g.cell, robot, timing, h > 0);
                    let y = imported::yardsticks(&g.cell, &durations, 1 + h)
                        .map_err(|e| anyhow::anyhow!("{}: {e}", g.source.file))?;
                    let mine: Vec<RunReport> =
                        runs.iter().filter(|r| r.humans == h).cloned().collect();
                    rows.push(imported::graph_row(
                        &g.source.file,
                        (1, h),
                        y,
                        (scenario.stall_after_s, scenario.max_time_s),
                        &mine,
                        &names,
                    ));
                }
            }
            Ok(Imported {
                dir: bench_name.clone(),
                timing,
                humans: IMPORTED_HUMANS.to_vec(),
                seeds: imported_seeds,
                strategies: names.clone(),
                rows,
            })
        })
        .transpose()?;

    let scenario = Scenario::team(0, 1);
    let bench = Bench {
        settings: Settings {
            command: command(&args, &names, false),
            regenerate: command(&args, &names, true),
            tasks: tasks.iter().map(|t| t.source.clone()).collect(),
            strategies: names.clone(),
            humans: args.humans.0.clone(),
            robots: 1,
            seeds: args.seeds,
            stall_after_s: scenario.stall_after_s,
            max_time_s: scenario.max_time_s,
        },
        tables: flexteam_bench::tables(&example_runs, &names),
        imported,
    };
    if let Some(path) = &args.report {
        let html = flexteam_bench::html::document(&bench);
        files::write_new(path, html.as_bytes(), args.force)?;
    }
    if let Some(path) = &args.markdown {
        let md = flexteam_bench::render::markdown(&bench);
        files::write_new(path, md.as_bytes(), args.force)?;
    }
    if args.json {
        let doc = flexteam_bench::json::document(&bench);
        stdout(&format!("{}\n", serde_json::to_string_pretty(&doc)?))?;
    } else {
        stdout(&flexteam_bench::render::text(&bench))?;
    }
    Ok(0)
}

fn push_jobs(
    jobs: &mut Vec<Job>,
    task: usize,
    imported: bool,
    humans: &[usize],
    strategies: &[Strategy],
    seeds: u64,
) {
    for &h in humans {
        for &strategy in strategies {
            for seed in 1..=seeds {
                jobs.push(Job {
                    task,
                    imported,
                    humans: h,
                    strategy,
                    seed,
                });
            }
        }
    }
}

/// Refuses to start when an output would be replaced without `--force`, or could not be written.
fn check_outputs(args: &BenchArgs) -> Result<()> {
    let inputs: Vec<&Path> = args.tasks.iter().map(PathBuf::as_path).collect();
    let outputs = files::given(&[("--report", &args.report), ("--markdown", &args.markdown)]);
    files::distinct_outputs(&inputs, &outputs)?;
    for path in [&args.report, &args.markdown].into_iter().flatten() {
        if path.exists() && !args.force {
            bail!(
                "{} already exists; choose another name, or add --force to replace it",
                path.display()
            );
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
            && !dir.is_dir()
        {
            bail!(
                "cannot write {}: the folder {} does not exist",
                path.display(),
                dir.display()
            );
        }
    }
    Ok(())
}

/// The nearest folder, from the current one up, whose Cargo.toml is a workspace's; else
/// the current folder. `examples/` and `../shared/benchmarks` are found from there, so the
/// bench runs the same from any folder of the checkout.
fn workspace_root() -> PathBuf {
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    cwd.ancestors()
        .find(|d| {
            std::fs::read_to_string(d.join("Cargo.toml"))
                .is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
        })
        .map(Path::to_path_buf)
        .unwrap_or(cwd)
}

/// The given models, or every `examples/*.xml`; one per task name (a `*.conditions.xml`
/// twin is the same task with its conditions written out, and would be a second table of
/// the same figures). `None` when a model is invalid (after showing why).
fn load_tasks(given: &[PathBuf], root: &Path, registry: &Registry) -> Result<Option<Vec<Loaded>>> {
    let mut paths: Vec<(PathBuf, String)> = if given.is_empty() {
        let dir = root.join("examples");
        let entries = std::fs::read_dir(&dir).with_context(|| {
            format!(
                "no TASK given and cannot read {}; give task files, or run in the flexteam workspace",
                dir.display()
            )
        })?;
        let mut found: Vec<String> = Vec::new();
        for e in entries {
            let name = e?.file_name().to_string_lossy().into_owned();
            if name.ends_with(".xml") {
                found.push(name);
            }
        }
        // Plain models before their twins, so a twin is the one skipped.
        found.sort_by_key(|n| (n.ends_with(".conditions.xml"), n.clone()));
        found
            .into_iter()
            .map(|n| (dir.join(&n), format!("examples/{n}")))
            .collect()
    } else {
        given
            .iter()
            .map(|p| (p.clone(), p.display().to_string()))
            .collect()
    };
    if paths.is_empty() {
        bail!("no task models in {}", root.join("examples").display());
    }
    let mut loaded: Vec<Loaded> = Vec::new();
    for (path, shown) in paths.drain(..) {
        let Some((name, src, model)) = load_model(&path, registry)? else {
            return Ok(None);
        };
        if !model.warnings.is_empty() {
            stderr(&render::human(
                &name,
                &src,
                &model.warnings,
                std::io::stderr().is_terminal(),
            ));
        }
        if let Some(first) = loaded.iter().find(|l| l.source.task == model.task.name) {
            if !given.is_empty() {
                stderr(&format!(
                    "note: {shown} is task `{}` again (as {}); benched once\n",
                    model.task.name, first.source.file
                ));
            }
            continue;
        }
        let cell = Cell::new(&model, registry).map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
        loaded.push(Loaded {
            source: TaskSource {
                file: shown,
                task: model.task.name.clone(),
            },
            cell,
            limits: None,
        });
    }
    // Tables in the order of the files as listed (examples sorted by name).
    if given.is_empty() {
        loaded.sort_by(|a, b| a.source.file.cmp(&b.source.file));
    }
    Ok(Some(loaded))
}

/// The importer for a data file, by its extension.
fn format_of(path: &Path) -> Option<Format> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "in2" => Some(Format::Salbp),
        "alb" => Some(Format::Alb),
        "sm" => Some(Format::Psplib),
        _ => None,
    }
}

/// Every data file under `dir` (sorted, subfolders included), imported with its task
/// times as duration hints and ready to simulate.
fn load_graphs(dir: &Path, registry: &Registry) -> Result<Vec<Loaded>> {
    let mut found: Vec<PathBuf> = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d).with_context(|| {
            format!(
                "cannot read the benchmarks folder {}; give it with --benchmarks DIR",
                d.display()
            )
        })?;
        for e in entries {
            let path = e?.path();
            if path.is_dir() {
                stack.push(path);
            } else if format_of(&path).is_some() {
                found.push(path);
            }
        }
    }
    found.sort();
    if found.is_empty() {
        bail!("no .IN2, .alb or .sm files in {}", dir.display());
    }
    let mut out = Vec::with_capacity(found.len());
    for path in found {
        let shown = path
            .strip_prefix(dir)
            .unwrap_or(&path)
            .to_string_lossy()
            .replace('\\', "/");
        let format = format_of(&path).context("a data file without a known extension")?;
        let data = crate::import::read_data(&path)?;
        let options = ImportOptions {
            name: path
                .file_stem()
                .map_or_else(|| "imported".into(), |s| s.to_string_lossy().into_owned()),
            source: path
                .file_name()
                .map_or_else(|| shown.clone(), |s| s.to_string_lossy().into_owned()),
            ..ImportOptions::default()
        };
        let (task, durations) = flexteam_import::import(format, &data, &options)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let cell = hinted_cell(task, &durations, registry)
            .with_context(|| format!("{}: the imported model", path.display()))?;
        let defaults = Scenario::default();
        let times: Vec<f64> = durations.iter().flatten().copied().collect();
        out.push(Loaded {
            source: TaskSource {
                file: shown,
                task: options.name,
            },
            cell,
            limits: Some(imported::limits(
                &times,
                defaults.stall_after_s,
                defaults.max_time_s,
            )),
        });
    }
    Ok(out)
}

/// The model with each duration as both hints (the published times do not say who does
/// the task), read back through the model crate as any file would be.
fn hinted_cell(mut task: Task, durations: &[Option<f64>], registry: &Registry) -> Result<Cell> {
    for (op, d) in task.operations.iter_mut().zip(durations) {
        op.robot_duration_s = *d;
        op.human_duration_s = *d;
    }
    let xml = flexteam_model::write::to_xml(&task);
    let model = match flexteam_model::load(&xml, registry) {
        Ok(m) => m,
        Err(flexteam_model::Error::Invalid(d)) => {
            stderr(&render::human(&task.name, &xml, &d, false));
            bail!("it does not pass `flexteam check`: please report this bug");
        }
        Err(e) => return Err(e.into()),
    };
    Cell::new(&model, registry).map_err(|e| anyhow::anyhow!("{e}"))
}

/// Finds out whether the simulator takes durations from the hints: one operation hinted
/// far longer than its nominal time (a few seconds), done by a robot alone and by a human
/// alone. The yardsticks must use what the simulator uses, and this stays right when the
/// simulator starts honouring hints, without a change here.
fn probe_timing(registry: &Registry) -> Result<Timing> {
    // Long against the nominal ~3 s, short against the 120 s stall limit.
    const HINT_S: f64 = 60.0;
    let graph = flexteam_import::parse_salbp(b"1\n60\n-1,-1\n")
        .map_err(|e| anyhow::anyhow!("the timing probe: {e}"))?;
    let (task, _) = flexteam_import::to_task(
        &graph,
        &ImportOptions {
            name: "probe".into(),
            ..ImportOptions::default()
        },
    );
    let cell = hinted_cell(task, &[Some(HINT_S)], registry).context("the timing probe")?;
    let options = RunOptions {
        trace: false,
        ..RunOptions::default()
    };
    let makespan = |scenario: Scenario| -> Result<f64> {
        let r = simulate(&cell, &scenario, Strategy::Oracle, 1, &options)
            .map_err(|e| anyhow::anyhow!("the timing probe: {e}"))?;
        Ok(r.report.makespan_s)
    };
    Ok(Timing {
        robot_hints: makespan(Scenario::team(0, 1))? > HINT_S / 2.0,
        human_hints: makespan(Scenario::team(1, 0))? > HINT_S / 2.0,
    })
}

/// A word as a shell reads it: as is when it is safe, else in single quotes.
fn shell_word(s: &str) -> String {
    let safe = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./,=+:@%".contains(c));
    if safe {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The command with every setting spelled out (defaults included, so it means the same
/// when the defaults change); `regenerate` adds `--force`.
fn command(args: &BenchArgs, strategies: &[String], regenerate: bool) -> String {
    let mut words: Vec<String> = vec!["flexteam".into(), "bench".into()];
    for t in &args.tasks {
        words.push(shell_word(&t.display().to_string()));
    }
    words.push("--strategies".into());
    words.push(strategies.join(","));
    words.push("--humans".into());
    words.push(
        args.humans
            .0
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(","),
    );
    words.push("--seeds".into());
    words.push(args.seeds.to_string());
    match &args.benchmarks {
        Some(d) => {
            words.push("--imported".into());
            words.push("--benchmarks".into());
            words.push(shell_word(&d.display().to_string()));
        }
        None if args.imported || args.imported_seeds.is_some() => words.push("--imported".into()),
        None => {}
    }
    if let Some(n) = args.imported_seeds {
        words.push("--imported-seeds".into());
        words.push(n.to_string());
    }
    if args.json {
        words.push("--json".into());
    }
    for (flag, path) in [("--report", &args.report), ("--markdown", &args.markdown)] {
        if let Some(p) = path {
            words.push(flag.into());
            words.push(shell_word(&p.display().to_string()));
        }
    }
    if args.force || regenerate {
        words.push("--force".into());
    }
    words.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_are_checked() {
        assert_eq!(
            parse_strategies("oracle,paper"),
            Ok(StrategyList(vec![Strategy::Oracle, Strategy::Paper]))
        );
        let e = parse_strategies("paper,bogus").expect_err("unknown");
        assert!(
            e.contains("unknown strategy `bogus`") && e.contains("paper"),
            "{e}"
        );
        assert!(parse_strategies("paper,paper").is_err());
        assert!(parse_strategies("paper,").is_err());
        assert!(parse_strategies("").is_err());
        assert_eq!(parse_humans("2, 0"), Ok(HumanList(vec![2, 0])));
        assert!(parse_humans("1,x").is_err());
        assert!(parse_humans("-1").is_err());
        assert!(parse_humans("1,1").is_err());
        assert!(parse_humans("1000").is_err());
    }

    #[test]
    fn shell_words() {
        assert_eq!(shell_word("docs/benchmarks.md"), "docs/benchmarks.md");
        assert_eq!(shell_word("my file.md"), "'my file.md'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
    }

    #[test]
    fn data_files_by_extension() {
        assert_eq!(format_of(Path::new("a/SCHOLL.IN2")), Some(Format::Salbp));
        assert_eq!(format_of(Path::new("n=20_1.alb")), Some(Format::Alb));
        assert_eq!(format_of(Path::new("j301_1.sm")), Some(Format::Psplib));
        assert_eq!(format_of(Path::new("j30_optimum.csv")), None);
        assert_eq!(format_of(Path::new("README")), None);
    }
}
