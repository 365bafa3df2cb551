//! `flexteam control`: pause, resume or stop a running team, or hand it an edited task model.

use crate::agent::{CellArg, load_task};
use anyhow::{Result, bail};
use flexteam_protocol::{Control, ControlCommand, keys::Keys};
use flexteam_zenoh::bus::Bus;
use std::path::PathBuf;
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
    let command = match args.what {
        What::Pause => ControlCommand::Pause,
        What::Resume => ControlCommand::Resume,
        What::Stop => ControlCommand::Stop,
        What::Reload { task } => {
            let t = load_task(&task)?;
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
    bus.publish(&keys.control(), &Control::new(command))?;
    std::thread::sleep(Duration::from_millis(200));
    bus.close();
    Ok(0)
}
