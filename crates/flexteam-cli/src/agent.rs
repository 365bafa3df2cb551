//! `flexteam agent ...`: start one agent of a cell as its own process (virtual cell, hardware, perception, coordinator), on this machine or another.

use crate::stderr;
use anyhow::{Context, Result, bail};
use flexteam_protocol::keys::Keys;
use flexteam_sim::{Scenario, Strategy};
use flexteam_zenoh::{
    CellFile, LoadedTask, coordinator, hardware_bridge, perception_agent, virtual_cell,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(clap::Args, Debug)]
pub struct AgentArgs {
    #[command(subcommand)]
    kind: AgentKind,
}

/// Where an agent finds its cell.
#[derive(clap::Args, Debug, Clone)]
pub struct CellArg {
    /// The cell file (TOML): name, robots, network endpoints; default: the bundled virtual cell on loopback.
    #[arg(long, value_name = "CELL.toml")]
    pub cell: Option<PathBuf>,
}

impl CellArg {
    pub fn read(&self) -> Result<CellFile> {
        Ok(match &self.cell {
            // Paths inside a cell file are relative to its folder.
            Some(p) => CellFile::parse(
                &crate::files::read_cell(p)?,
                &p.display().to_string(),
                p.parent().unwrap_or(Path::new(".")),
            )?,
            None => CellFile::default_cell()?,
        })
    }
}

#[derive(clap::Subcommand, Debug)]
enum AgentKind {
    /// The virtual cell: the simulator in wall-clock time, with simulated people, behind the robot-controller protocol.
    VirtualCell {
        task: PathBuf,
        #[command(flatten)]
        cell: CellArg,
        /// Write the physical trace (JSON Lines, as `flexteam simulate --trace`) here, line by line.
        #[arg(long, value_name = "FILE.jsonl")]
        trace: Option<PathBuf>,
        /// Replace an existing trace file.
        #[arg(long)]
        force: bool,
        /// Listen on the cell's hub endpoints (when no `flexteam run` does).
        #[arg(long)]
        hub: bool,
    },
    /// A robot's hardware agent. flexteam ships the one for the virtual cell (`--virtual-cell`); for a real robot, write one to docs/agent-protocol.md (examples/agents/ has a Python one).
    Hardware {
        #[arg(long)]
        robot: String,
        /// Bridge to the virtual cell's robot controller.
        #[arg(long)]
        virtual_cell: bool,
        #[command(flatten)]
        cell: CellArg,
    },
    /// The perception agent: classifies every robot's images.
    Perception {
        task: PathBuf,
        #[arg(long, default_value = "p1")]
        id: String,
        #[command(flatten)]
        cell: CellArg,
    },
    /// A robot's coordination agent alone (no journal): for a robot that joins a running team from another process or machine.
    Coordinator {
        task: PathBuf,
        #[arg(long)]
        robot: String,
        /// `memory` or `paper` (default: the cell file's).
        #[arg(long)]
        strategy: Option<String>,
        #[command(flatten)]
        cell: CellArg,
    },
}

pub(crate) fn load_task(path: &Path) -> Result<LoadedTask> {
    let xml = crate::files::read_model(path)?;
    Ok(LoadedTask::from_xml(&path.display().to_string(), &xml)?)
}

fn log(agent: &str) -> impl FnMut(&str) + '_ {
    move |m| stderr(&format!("flexteam agent {agent}: {m}\n"))
}

/// A session id unique per start of an agent.
pub(crate) fn session_id(robot: &str) -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    format!(
        "{robot}-{}-{:x}",
        std::process::id(),
        now & 0xffff_ffff_ffff
    )
}

/// The cell file's `strategy`, with the file named when it is not one a run can use.
pub(crate) fn cell_strategy(cell: &CellFile) -> Result<Strategy> {
    strategy(&cell.strategy).with_context(|| format!("cell file {}", cell.source))
}

/// Refuses a robot the cell file does not name: nothing would ever answer it (an agent of
/// robot `r9` in a cell of `robot-1` waited forever without a word).
pub(crate) fn in_cell(cell: &CellFile, robot: &str) -> Result<()> {
    flexteam_protocol::keys::check_name("robot", robot)?;
    if !cell.robots.iter().any(|r| r == robot) {
        bail!(
            "robot `{robot}` is not in the cell ({}: {}); add it to the cell file's `robots`, or name one of those",
            cell.source,
            cell.robots.join(", ")
        );
    }
    Ok(())
}

pub(crate) fn strategy(name: &str) -> Result<Strategy> {
    let Ok(s) = name.parse::<Strategy>() else {
        bail!("unknown strategy `{name}`: a run uses `memory` (the default) or `paper`");
    };
    if s.needs_truth() {
        bail!("strategy `{name}` needs the simulator's true state; a run uses `memory` or `paper`");
    }
    Ok(s)
}

/// The people of a virtual cell: its scenario file, else `humans` people; its robots are the cell's.
pub(crate) fn scenario(cell: &CellFile) -> Result<Scenario> {
    Ok(scenario_and_its_robots(cell)?.0)
}

/// [`scenario`], and the robots the scenario file itself has (none without a file), which
/// the cell's replace: what the file says of them is what a run does not use.
pub(crate) fn scenario_and_its_robots(
    cell: &CellFile,
) -> Result<(Scenario, Vec<flexteam_sim::RobotConfig>)> {
    let v = cell.virtual_cell.as_ref().context(
        "the cell file has no [virtual] section: this cell is real, there is nothing to simulate",
    )?;
    let mut s = match &v.scenario {
        Some(p) => {
            let text = crate::files::read_scenario(p)
                .with_context(|| format!("the scenario that cell file {} names", cell.source))?;
            Scenario::from_toml(&text).with_context(|| format!("scenario {}", p.display()))?
        }
        None => Scenario::team(v.humans as usize, 0),
    };
    // The cell's robots, whatever the scenario names: the coordinators use the cell's names.
    let own = std::mem::take(&mut s.robots);
    let template = own.first().cloned();
    s.robots = cell
        .robots
        .iter()
        .map(|id| {
            let mut r = template
                .clone()
                .unwrap_or_else(|| flexteam_sim::RobotConfig::new(id.clone()));
            r.id = id.clone();
            r
        })
        .collect();
    // A real-time cell runs until stopped: the simulator's limits do not end it.
    s.stall_after_s = f64::MAX / 4.0;
    s.max_time_s = f64::MAX / 4.0;
    Ok((s, own))
}

pub fn run(args: AgentArgs) -> Result<u8> {
    match args.kind {
        AgentKind::VirtualCell {
            task,
            cell,
            trace,
            force,
            hub,
        } => {
            let cell = cell.read()?;
            let task = load_task(&task)?;
            let scenario = scenario(&cell)?;
            let v = cell.virtual_cell.clone().context("no [virtual] section")?;
            let mut out = match &trace {
                Some(p) => Some(crate::files::create_output(p, force)?),
                None => None,
            };
            let mut on_trace = |line: &str| {
                if let Some(f) = out.as_mut() {
                    let _ = writeln!(f, "{line}");
                    let _ = f.flush();
                }
            };
            let keys = Keys::new(&cell.name)?;
            let opts = virtual_cell::VirtualOptions {
                seed: v.seed,
                speed: v.speed,
                hub,
                coordinators: Some(cell_strategy(&cell)?),
            };
            let result = virtual_cell::run(
                &cell.network,
                keys,
                &task,
                &scenario,
                &opts,
                &mut on_trace,
                &mut log("virtual-cell"),
            )?;
            stderr(&format!(
                "flexteam agent virtual-cell: stopped at {:.1} s; {}\n",
                result.report.makespan_s,
                if result.report.completed {
                    "every operation done"
                } else {
                    "not every operation done"
                }
            ));
            Ok(0)
        }
        AgentKind::Hardware {
            robot,
            virtual_cell,
            cell,
        } => {
            if !virtual_cell {
                bail!(
                    "flexteam ships the hardware agent of the virtual cell only (--virtual-cell); for a real robot, write an agent to docs/agent-protocol.md (examples/agents/hardware_agent.py is one in Python)"
                );
            }
            let cell = cell.read()?;
            in_cell(&cell, &robot)?;
            hardware_bridge::run(
                &cell.network,
                Keys::new(&cell.name)?,
                &robot,
                &mut log("hardware"),
            )?;
            Ok(0)
        }
        AgentKind::Perception { task, id, cell } => {
            let cell = cell.read()?;
            flexteam_protocol::keys::check_name("perception agent id", &id)?;
            let task = Arc::new(load_task(&task)?);
            perception_agent::run(
                &cell.network,
                Keys::new(&cell.name)?,
                &id,
                task,
                cell.hands_at_work,
                &mut log("perception"),
            )?;
            Ok(0)
        }
        AgentKind::Coordinator {
            task,
            robot,
            strategy: s,
            cell,
        } => {
            let cell = cell.read()?;
            in_cell(&cell, &robot)?;
            let task = Arc::new(load_task(&task)?);
            let spec = coordinator::CoordinatorSpec {
                session: session_id(&robot),
                robot,
                strategy: match s.as_deref() {
                    Some(name) => strategy(name)?,
                    None => cell_strategy(&cell)?,
                },
                network: cell.network.clone(),
                keys: Keys::new(&cell.name)?,
                hub: false,
                since: 0.0,
                verify_max_age_s: cell.verify_max_age_s,
            };
            let (tx, rx) = std::sync::mpsc::channel();
            let printer = std::thread::spawn(move || {
                for e in rx {
                    crate::execution::print_event(&e, false);
                }
            });
            let ending = coordinator::run(spec, task, Some(tx));
            let _ = printer.join();
            ending?;
            Ok(0)
        }
    }
}
