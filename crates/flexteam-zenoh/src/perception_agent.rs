//! The perception agent as a program: classifies every robot's images at the positions asked, and publishes what it saw to every coordinator of the cell.

use crate::ZenohError;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use crate::task::LoadedTask;
use flexteam_perception as perception;
use flexteam_protocol::{
    Control, ControlCommand, ImageHeader, Message, Observation, Perceived, SeenAt, VERSION,
    keys::Keys,
};
use std::sync::Arc;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// Something the agent could not classify, for its log; it keeps running.
pub type Log<'a> = &'a mut dyn FnMut(&str);

/// Runs until an operator stops the cell.
pub fn run(
    network: &Network,
    keys: Keys,
    id: &str,
    mut task: Arc<LoadedTask>,
    log: Log<'_>,
) -> Result<(), ZenohError> {
    let (tx, rx) = mpsc::channel();
    let mut bus = Bus::open(network, false, keys.clone(), tx)?;
    bus.subscribe(&keys.images(), "image")?;
    bus.subscribe(&keys.control(), "control")?;
    let _alive = bus.token(&keys.alive("perception", id))?;
    loop {
        let msg = match rx.recv_timeout(Duration::from_millis(200)) {
            Ok(m) => m,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => break,
        };
        let Inbound::Sample {
            tag,
            payload,
            attachment,
            ..
        } = msg
        else {
            continue;
        };
        match tag {
            "control" => match Control::decode(&payload).map(|c| c.command) {
                Ok(ControlCommand::Stop) => break,
                Ok(ControlCommand::Reload { name, xml }) => match LoadedTask::from_xml(&name, &xml)
                {
                    Ok(t) => task = Arc::new(t),
                    Err(e) => log(&format!("reload refused, keeping the running model: {e}")),
                },
                Ok(_) => {}
                Err(e) => log(&format!("ignored a control message: {e}")),
            },
            "image" => {
                let Some(header) = attachment else {
                    log("an image without its header (attachment): ignored");
                    continue;
                };
                match ImageHeader::decode(&header) {
                    Ok(h) => match perceive(&task, &h, payload) {
                        Ok(p) => bus.publish(&keys.seen(&h.robot), &p)?,
                        Err(why) => log(&format!("image {} of {}: {why}", h.seq, h.robot)),
                    },
                    Err(e) => log(&e.to_string()),
                }
            }
            _ => {}
        }
    }
    bus.close();
    Ok(())
}

/// Classifies one image at the positions its header asks about.
pub fn perceive(task: &LoadedTask, h: &ImageHeader, pixels: Vec<u8>) -> Result<Perceived, String> {
    let want = (h.width as usize) * (h.height as usize) * 3;
    if pixels.len() != want {
        return Err(format!(
            "{} bytes of pixels for a {}×{} RGB8 image ({want} expected)",
            pixels.len(),
            h.width,
            h.height
        ));
    }
    let image = image::RgbImage::from_raw(h.width, h.height, pixels)
        .ok_or_else(|| "the pixels do not make an image".to_string())?;
    let queries: Vec<perception::Query> = h
        .positions
        .iter()
        .map(|p| perception::Query::new(p.id.clone(), p.x, p.y))
        .collect();
    let seen = perception::classify_detailed(
        &image,
        perception::CameraPose::new(h.camera.x, h.camera.y),
        &task.cell.calibration,
        &task.cell.palette,
        &queries,
    );
    let seen = h
        .positions
        .iter()
        .zip(seen)
        .map(|(p, s)| {
            let hand = s.hand();
            SeenAt {
                position: p.id.clone(),
                observation: match s.seen {
                    perception::Seen::Empty => Observation::Empty,
                    perception::Seen::Object { type_id, stamped } => Observation::Object {
                        object_type: type_id,
                        stamped,
                    },
                    perception::Seen::Unknown => Observation::Unknown { hand },
                },
            }
        })
        .collect();
    Ok(Perceived {
        v: VERSION,
        session: h.session.clone(),
        seq: h.seq,
        robot: h.robot.clone(),
        t: h.t,
        camera: h.camera,
        seen,
    })
}
