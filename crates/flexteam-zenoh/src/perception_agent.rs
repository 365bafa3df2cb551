//! The perception agent as a program: classifies every robot's images at the positions asked, and publishes what it saw to every coordinator of the cell.

use crate::ZenohError;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use crate::task::LoadedTask;
use flexteam_perception as perception;
use flexteam_protocol::{
    Control, ControlCommand, ImageHeader, Message, Observation, Perceived, ProtocolError, SeenAt,
    VERSION, keys::Keys,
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
    hands_at_work: bool,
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
                    Ok(h) => match perceive(&task, &h, payload, hands_at_work) {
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

/// Classifies one image at the positions its header asks about; a hand over a position is
/// reported as one (`unknown` with `hand`) only when `hands_at_work` (the cell file's
/// `[perception] hands_at_work`): the coordinators then take it for someone working there.
pub fn perceive(
    task: &LoadedTask,
    h: &ImageHeader,
    pixels: Vec<u8>,
    hands_at_work: bool,
) -> Result<Perceived, ZenohError> {
    let malformed = |message: String| ProtocolError::Malformed {
        kind: "image",
        message,
    };
    let want = (h.width as usize) * (h.height as usize) * 3;
    if pixels.len() != want {
        return Err(malformed(format!(
            "{} bytes of pixels for a {}×{} RGB8 image ({want} expected)",
            pixels.len(),
            h.width,
            h.height
        ))
        .into());
    }
    let image = image::RgbImage::from_raw(h.width, h.height, pixels)
        .ok_or_else(|| malformed("the pixels do not make an image".to_string()))?;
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
            let hand = hands_at_work && s.hand();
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use flexteam_protocol::{PositionRef, VERSION, XY};

    const ONE: &str = r##"<task name="one" format="1">
  <workcell><position id="a" x="0.4" y="0"/><position id="b" x="0.6" y="0"/></workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects><object id="p" type="part" at="a"/></objects>
  <operations><operation id="m" template="pick-and-place" object="p" from="a" to="b"/></operations>
</task>"##;

    /// The header of a `w`×`h` image over `a` of [`ONE`].
    fn header(w: u32, h: u32) -> ImageHeader {
        ImageHeader {
            v: VERSION,
            session: "s".into(),
            seq: 1,
            robot: "r1".into(),
            t: 1.0,
            camera: XY { x: 0.4, y: 0.0 },
            width: w,
            height: h,
            positions: vec![PositionRef {
                id: "a".into(),
                x: 0.4,
                y: 0.0,
            }],
        }
    }

    /// An image whose pixels do not fill its header's size is a malformed message, said
    /// as one (it was a bare string, outside the crate's error type).
    #[test]
    fn pixels_short_of_the_header_size_are_a_malformed_image() {
        let task = LoadedTask::from_xml("one.xml", ONE).unwrap();
        let err = perceive(&task, &header(4, 2), vec![0; 23], true).unwrap_err();
        assert_eq!(
            err.to_string(),
            "malformed image message: 23 bytes of pixels for a 4×2 RGB8 image (24 expected)"
        );
    }

    /// What perception reports at `a`, under the camera, with a skin-coloured hand over it.
    fn hand_over_a(hands_at_work: bool) -> Observation {
        let task = LoadedTask::from_xml("one.xml", ONE).unwrap();
        let (w, h) = (320u32, 240u32);
        let mut pixels = Vec::with_capacity((w * h * 3) as usize);
        for r in 0..h {
            for c in 0..w {
                let hand = (130..190).contains(&c) && (90..150).contains(&r);
                pixels.extend(if hand {
                    [214, 164, 132]
                } else {
                    [120, 122, 125]
                });
            }
        }
        let header = header(w, h);
        let p = perceive(&task, &header, pixels, hands_at_work).unwrap();
        p.seen[0].observation.clone()
    }

    /// A cell whose people reach across other places says so, and its hands then tell the
    /// coordinators nothing but "cannot see".
    #[test]
    fn a_hand_is_reported_as_one_unless_the_cell_says_hands_prove_no_work() {
        assert_eq!(hand_over_a(true), Observation::Unknown { hand: true });
        assert_eq!(hand_over_a(false), Observation::Unknown { hand: false });
    }
}
