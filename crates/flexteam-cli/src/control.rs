//! `flexteam control`: pause, resume or stop a running team, or hand it an edited task model.

use crate::agent::{CellArg, load_task};
use anyhow::{Result, bail};
use flexteam_protocol::{Control, ControlCommand, keys::Keys};
use flexteam_zenoh::bus::Bus;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(clap::Args, Debug)]
pub struct ControlArgs {
    #[command(subcommand)]
    what: What,
    /// The cell file (TOML) of the running team; default: the bundled virtual cell.
    #[arg(long, value_name = "CELL.toml", global = true)]
    cell: Option<PathBuf>,
}

#[derive(clap::Subcommand, Debug)]
enum What {
    /// Finish the current motion, then wait; nothing is lost.
    Pause,
    /// Continue after a pause.
    Resume,
    /// End the run; the journal records it as stopped.
    Stop,
    /// Continue with an edited model: what is done stays done (seen done again).
    Reload { task: PathBuf },
}

pub fn run(args: ControlArgs) -> Result<u8> {
    let cell = CellArg { cell: args.cell }.read()?;
    let keys = Keys::new(&cell.name)?;
    // A reload's model: its file and operations, checked against what the robots are doing.
    let mut reloading = None;
    let command = match args.what {
        What::Pause => ControlCommand::Pause,
        What::Resume => ControlCommand::Resume,
        What::Stop => ControlCommand::Stop,
        What::Reload { task } => {
            let t = load_task(&task)?;
            reloading = Some((task, t.op_ids()));
            ControlCommand::Reload {
                name: t.name,
                xml: t.xml,
            }
        }
    };
    let (tx, _rx) = std::sync::mpsc::channel();
    let bus = Bus::open(&cell.network, false, keys.clone(), tx)?;
    // A message published before this session has joined the cell would reach nobody:
    // wait until some agent of the cell is visible.
    let until = Instant::now() + Duration::from_secs(5);
    loop {
        if !bus
            .alive(&keys.alive_of("*"), Duration::from_millis(300))?
            .is_empty()
        {
            break;
        }
        if Instant::now() > until {
            bail!(
                "no agent of cell `{}` answers on {}: is a run going?",
                cell.name,
                cell.network.connect.join(", ")
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    if let Some((file, ops)) = &reloading {
        refuse_dropping_work_in_progress(&bus, &keys, file, ops)?;
    }
    bus.publish(&keys.control(), &Control::new(command))?;
    std::thread::sleep(Duration::from_millis(200));
    bus.close();
    Ok(0)
}

/// Refuses a reload whose model no longer has an operation a robot is carrying out (its
/// claim, held from right before the dispatch to the result, says so). A robot in the
/// middle of a motion cannot be told that its operation does not exist; it finishes it,
/// and then the reload can go. Such a reload used to be sent, and `flexteam run` ended
/// with an error on the robot's result, leaving its agents running (regression test
/// `a_reload_that_drops_the_operation_in_progress_is_refused`).
fn refuse_dropping_work_in_progress(
    bus: &Bus,
    keys: &Keys,
    file: &Path,
    ops: &[String],
) -> Result<()> {
    let mut busy: Vec<(String, String)> = bus
        .alive(&keys.all_claims(), Duration::from_millis(300))?
        .iter()
        .filter_map(|k| keys.parse_claim(k))
        .filter(|(op, _)| !ops.contains(op))
        .collect();
    busy.sort();
    busy.dedup();
    if busy.is_empty() {
        return Ok(());
    }
    let said: Vec<String> = busy
        .iter()
        .map(|(op, robot)| format!("{robot} is executing `{op}`"))
        .collect();
    bail!(
        "reload refused: {}, which {} does not have; an operation in progress cannot be removed. Wait until it is done (the run prints `executed {}`), then reload again; nothing was sent",
        said.join(", "),
        file.display(),
        busy[0].0
    );
}
