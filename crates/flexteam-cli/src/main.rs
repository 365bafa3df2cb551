//! `flexteam`: the command line of the flexteam task-model tools.
// The doc comments of the clap types are the `--help` text, where `<pre>` and
// `<workspace>` are meant literally, not as HTML.
#![allow(rustdoc::invalid_html_tags)]

mod agent;
mod bench;
mod control;
mod execution;
mod export;
mod files;
mod import;
mod parallel;
mod render;
mod replay;
mod run_monitor;
mod scale;
mod schedule;
mod simulate;
mod studio;
mod trace_feed;
mod zenoh_bench;

use anyhow::{Result, bail};
use clap::{Parser, Subcommand};
use flexteam_model::{Registry, generate};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "flexteam",
    version,
    about = "Model a task once; let a team of humans and robots carry it out as equal partners."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate task models and report every problem at once.
    Check {
        /// Task model files (XML).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// `human` renders each problem with its source line; `json` is for the studio and scripts.
        #[arg(long, value_enum, default_value_t = OutputFormat::Human)]
        format: OutputFormat,
    },
    /// Supplement every operation with its generated <pre>/<post> conditions.
    Conditions {
        /// The task model (.xml); it is only read, unless --in-place.
        file: PathBuf,
        /// Write the result here instead of standard output.
        #[arg(short, long, conflicts_with = "in_place")]
        output: Option<PathBuf>,
        /// Rewrite FILE itself (atomically: a temporary file, then a rename).
        #[arg(long)]
        in_place: bool,
        /// Replace OUTPUT if it exists.
        #[arg(long, requires = "output")]
        force: bool,
    },
    /// Write a new task model from a generator; without a generator, list them.
    New {
        #[command(subcommand)]
        generator: Option<Generator>,
    },
    /// Write the precedence graph (with start and goal nodes) for other tools.
    Export {
        /// dot (Graphviz), graphml (yEd, networkx) or mermaid (Markdown).
        #[arg(long = "to", value_enum)]
        to: export::Format,
        /// The task model (.xml) whose precedence graph to write.
        file: PathBuf,
        /// Write here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Replace OUTPUT if it exists.
        #[arg(long, requires = "output")]
        force: bool,
    },
    /// Open the studio in the browser: edit task models, simulate them, watch live runs.
    Studio(studio::StudioArgs),
    /// Run the task in the simulated cell with robots and humans, and report who did what.
    Simulate(simulate::SimulateArgs),
    /// Check a recorded run: replay its trace from the task's initial state.
    Replay(replay::ReplayArgs),
    /// Import a published precedence graph (SALBP .IN2, .alb, PSPLIB .sm) as a task model.
    Import(import::ImportArgs),
    /// Critical path, lower bound and a centralized list schedule for K equal agents.
    Schedule(schedule::ScheduleArgs),
    /// Compare strategies on the same seeds, per task and team size (and imported graphs against scheduling bounds).
    Bench(bench::BenchArgs),
    /// Execute the task for real with the cell's robots and people (by default a virtual cell on loopback), journaled.
    Run(execution::RunArgs),
    /// Start one agent of a cell as its own process (virtual cell, hardware, perception, coordinator).
    Agent(agent::AgentArgs),
    /// Pause, resume or stop a running team, or hand it an edited model.
    Control(control::ControlArgs),
}

#[derive(Subcommand, Debug)]
enum Generator {
    /// The paper's Task 2: bottles onto a pallet, each sealed with a lid, optionally stamped.
    Palletizing {
        /// How many bottles (and lids).
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
        bottles: u32,
        /// Stamp each lid once it is on its bottle.
        #[arg(long)]
        stamp: bool,
        /// Write here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Replace OUTPUT if it exists.
        #[arg(long, requires = "output")]
        force: bool,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum OutputFormat {
    Human,
    Json,
}

/// Exit statuses: 0 valid, 1 invalid model, 2 unreadable file or bad command line.
const INVALID: u8 = 1;
const UNREADABLE: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(UNREADABLE)
        }
    }
}

fn stdout(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        // A closed pipe (`| head`) is the reader's choice, not an error.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// Shows why a model was refused: every diagnostic, the count, and what was not done.
fn report_invalid(
    name: &str,
    src: &str,
    diagnostics: &[flexteam_model::Diagnostic],
    outcome: &str,
) {
    stderr(&render::human(
        name,
        src,
        diagnostics,
        std::io::stderr().is_terminal(),
    ));
    stderr(&format!(
        "{}\n{outcome}\n",
        render::summary(name, diagnostics)
    ));
}

/// Reads a model that is to be run; `None` (after showing why) when it is invalid.
fn load_model(
    path: &std::path::Path,
    registry: &Registry,
) -> Result<Option<(String, String, flexteam_model::ValidModel)>> {
    let src = files::read_model(path)?;
    let name = path.display().to_string();
    match flexteam_model::load(&src, registry) {
        Ok(model) => Ok(Some((name, src, model))),
        Err(flexteam_model::Error::Invalid(d)) => {
            report_invalid(
                &name,
                &src,
                &d,
                &format!("nothing run: fix the model first (`flexteam check {name}`)"),
            );
            Ok(None)
        }
        Err(e) => Err(e.into()),
    }
}

fn stderr(text: &str) {
    let _ = std::io::stderr().write_all(text.as_bytes());
}

fn run(cli: Cli) -> Result<u8> {
    let registry = Registry::default();
    match cli.command {
        Command::Check { files, format } => check(&files, format, &registry),
        Command::Studio(args) => studio::run(args),
        Command::Simulate(args) => simulate::run(args, &registry),
        Command::Replay(args) => replay::run(args, &registry),
        Command::Import(args) => import::run(args, &registry),
        Command::Schedule(args) => schedule::run(args, &registry),
        Command::Bench(args) => bench::run(args, &registry),
        Command::Run(args) => execution::run(args),
        Command::Agent(args) => agent::run(args),
        Command::Control(args) => control::run(args),
        Command::Conditions {
            file,
            output,
            in_place,
            force,
        } => {
            let src = files::read_model(&file)?;
            let name = file.display().to_string();
            match flexteam_model::conditions::supplement(&src, &registry) {
                Ok(out) => {
                    if in_place {
                        if out != src {
                            // Reading dropped a byte order mark; the user's file keeps it.
                            const BOM: &[u8] = b"\xef\xbb\xbf";
                            let had_bom = std::fs::read(&file)?.starts_with(BOM);
                            let mut bytes = if had_bom { BOM.to_vec() } else { Vec::new() };
                            bytes.extend_from_slice(out.as_bytes());
                            files::write_atomic(&file, &bytes)?;
                        }
                    } else if let Some(o) = output {
                        files::distinct_outputs(&[&file], &[("-o", &o)]).map_err(|e| {
                            anyhow::anyhow!(
                                "{e}, or give --in-place to add the conditions to the file itself"
                            )
                        })?;
                        files::write_new(&o, out.as_bytes(), force)?;
                    } else {
                        stdout(&out)?;
                    }
                    Ok(0)
                }
                Err(flexteam_model::Error::Invalid(d)) => {
                    report_invalid(
                        &name,
                        &src,
                        &d,
                        "no file written: fix the errors above first",
                    );
                    Ok(INVALID)
                }
                Err(e) => Err(e.into()),
            }
        }
        Command::New { generator: None } => {
            let mut s = String::from("Generators:\n");
            for g in generate::GENERATORS {
                s.push_str(&format!(
                    "  {:<14} {}\n  {:<14} usage: {}\n",
                    g.name, g.summary, "", g.usage
                ));
            }
            stdout(&s)?;
            Ok(0)
        }
        Command::New {
            generator:
                Some(Generator::Palletizing {
                    bottles,
                    stamp,
                    output,
                    force,
                }),
        } => {
            let task = generate::palletizing(bottles as usize, stamp);
            let xml = flexteam_model::write::to_xml(&task);
            match output {
                Some(o) => files::write_new(&o, xml.as_bytes(), force)?,
                None => stdout(&xml)?,
            }
            Ok(0)
        }
        Command::Export {
            to,
            file,
            output,
            force,
        } => {
            let src = files::read_model(&file)?;
            let name = file.display().to_string();
            let report = flexteam_model::check_source(&src, &registry);
            let valid = report.is_valid();
            let Some(task) = report.task else {
                stderr(&render::human(
                    &name,
                    &src,
                    &report.diagnostics,
                    std::io::stderr().is_terminal(),
                ));
                return Ok(INVALID);
            };
            if !valid {
                stderr(&format!(
                    "{}; exporting the graph as written (run `flexteam check` for details)\n",
                    render::summary(&name, &report.diagnostics)
                ));
                // An edge to an operation that does not exist cannot be drawn: said, so
                // that the drawing is not taken for the whole graph.
                let ids: std::collections::HashSet<&str> =
                    task.operations.iter().map(|o| o.id.as_str()).collect();
                for e in &task.edges {
                    let missing: Vec<&str> = [e.from.as_str(), e.to.as_str()]
                        .into_iter()
                        .filter(|id| !ids.contains(id))
                        .collect();
                    if !missing.is_empty() {
                        stderr(&format!(
                            "note: the edge from `{}` to `{}` is left out: there is no operation `{}`\n",
                            e.from,
                            e.to,
                            missing.join("` or `")
                        ));
                    }
                }
            }
            let text = export::export(&task, to);
            if let Some(o) = &output {
                files::distinct_outputs(&[&file], &[("-o", o)])?;
            }
            match output {
                Some(o) => files::write_new(&o, text.as_bytes(), force)?,
                None => stdout(&text)?,
            }
            Ok(0)
        }
    }
}

fn check(files: &[PathBuf], format: OutputFormat, registry: &Registry) -> Result<u8> {
    let mut status = 0u8;
    let mut json: Vec<serde_json::Value> = Vec::new();
    let color = std::io::stdout().is_terminal();
    let mut human = String::new();
    for file in files {
        let name = file.display().to_string();
        let src = match files::read_model(file) {
            Ok(s) => s,
            Err(e) => {
                stderr(&format!("error: {e:#}\n"));
                if format == OutputFormat::Json {
                    json.push(serde_json::to_value(render::JsonUnreadable::new(
                        &name, &e,
                    ))?);
                }
                status = UNREADABLE;
                continue;
            }
        };
        let report = flexteam_model::check_source(&src, registry);
        if !report.is_valid() {
            status = status.max(INVALID);
        }
        match format {
            OutputFormat::Json => {
                for d in &report.diagnostics {
                    json.push(serde_json::to_value(render::JsonDiagnostic {
                        file: &name,
                        diagnostic: d,
                    })?);
                }
            }
            OutputFormat::Human => {
                human.push_str(&render::human(&name, &src, &report.diagnostics, color));
                human.push_str(&render::summary(&name, &report.diagnostics));
                human.push('\n');
            }
        }
    }
    match format {
        OutputFormat::Json => stdout(&format!("{}\n", serde_json::to_string_pretty(&json)?))?,
        OutputFormat::Human => stdout(&human)?,
    }
    if files.is_empty() {
        bail!("no files to check");
    }
    Ok(status)
}
