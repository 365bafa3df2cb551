//! The key expressions of a cell: where each message is published and which liveliness tokens exist.
//!
//! Everything of one cell lives under `flexteam/<cell>/`, so that several cells can share
//! one Zenoh network and an access-control rule can be written per cell. Cell and robot
//! names are checked ([`check_name`]); operation ids, which come from a user's model, are
//! percent-encoded ([`encode_op`]) because `*`, `$`, `#`, `?` and `/` mean something in a
//! key expression.

use crate::ProtocolError;

/// The root of every key.
pub const ROOT: &str = "flexteam";

/// The kinds of agent that declare a liveliness token.
pub const AGENT_KINDS: &[&str] = &["coordinator", "hardware", "perception", "cell"];

/// The longest cell or robot name, in bytes: a name runs through every key of the cell,
/// and Zenoh aborts the process on a key longer than its 64 KiB batch.
pub const MAX_NAME_BYTES: usize = 255;

/// Refuses a cell or robot name that is not a plain key chunk, or is too long for one.
pub fn check_name(what: &'static str, name: &str) -> Result<(), ProtocolError> {
    if name.len() > MAX_NAME_BYTES {
        return Err(ProtocolError::LongName {
            what,
            bytes: name.len(),
        });
    }
    let ok = !name.is_empty()
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.'));
    if ok {
        Ok(())
    } else {
        Err(ProtocolError::BadName {
            what,
            name: name.to_string(),
        })
    }
}

/// An operation id as one key chunk: bytes outside `[A-Za-z0-9_.-]` become `%XX`.
pub fn encode_op(op: &str) -> String {
    let mut out = String::with_capacity(op.len());
    for b in op.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.') {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    // A key chunk cannot be empty; a lone `%` is never an escape, so it stands for "".
    if out.is_empty() {
        out.push('%');
    }
    out
}

/// The inverse of [`encode_op`]; `None` for a chunk [`encode_op`] cannot have written.
pub fn decode_op(chunk: &str) -> Option<String> {
    if chunk == "%" {
        return Some(String::new());
    }
    let bytes = chunk.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = chunk.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The keys of one cell.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Keys {
    cell: String,
}

impl Keys {
    pub fn new(cell: &str) -> Result<Keys, ProtocolError> {
        check_name("cell name", cell)?;
        Ok(Keys {
            cell: cell.to_string(),
        })
    }

    pub fn cell(&self) -> &str {
        &self.cell
    }

    fn base(&self) -> String {
        format!("{ROOT}/{}", self.cell)
    }

    /// Coordinator → hardware agent: [`crate::HardwareCommand`].
    pub fn command(&self, robot: &str) -> String {
        format!("{}/robot/{robot}/command", self.base())
    }

    /// Hardware agent → coordinator: [`crate::HardwareResult`].
    pub fn result(&self, robot: &str) -> String {
        format!("{}/robot/{robot}/result", self.base())
    }

    /// Hardware agent → perception agent: the raw RGB8 pixels, with an
    /// [`crate::ImageHeader`] as the sample's attachment.
    pub fn image(&self, robot: &str) -> String {
        format!("{}/robot/{robot}/image", self.base())
    }

    /// Every robot's images, for the perception agent.
    pub fn images(&self) -> String {
        format!("{}/robot/*/image", self.base())
    }

    /// Perception agent → every coordinator: [`crate::Perceived`].
    pub fn seen(&self, robot: &str) -> String {
        format!("{}/robot/{robot}/seen", self.base())
    }

    /// Every robot's observations: what a coordinator subscribes to, so that one robot's
    /// image updates the others' beliefs.
    pub fn all_seen(&self) -> String {
        format!("{}/robot/*/seen", self.base())
    }

    /// Coordinator → monitors and journal: [`crate::RunEvent`].
    pub fn event(&self, robot: &str) -> String {
        format!("{}/robot/{robot}/event", self.base())
    }

    pub fn all_events(&self) -> String {
        format!("{}/robot/*/event", self.base())
    }

    /// The liveliness token a robot holds while it is about to execute, or executes, `op`.
    pub fn claim(&self, op: &str, robot: &str) -> String {
        format!("{}/claim/{}/{robot}", self.base(), encode_op(op))
    }

    /// Every claim in the cell.
    pub fn all_claims(&self) -> String {
        format!("{}/claim/*/*", self.base())
    }

    /// Splits a claim key into (operation id, robot).
    pub fn parse_claim(&self, key: &str) -> Option<(String, String)> {
        self.parse_op_robot("claim", key)
    }

    /// Splits `<base>/<kind>/<op>/<robot>` into (operation id, robot).
    fn parse_op_robot(&self, kind: &str, key: &str) -> Option<(String, String)> {
        let rest = key.strip_prefix(&format!("{}/{kind}/", self.base()))?;
        let (op, robot) = rest.split_once('/')?;
        Some((decode_op(op)?, robot.to_string()))
    }

    /// The hub's claim arbiter, asked by `robot` for `op`: a query here is answered with
    /// the robot that holds `op` (the asker if it got it); with the parameter `release`,
    /// it gives the asker's hold up.
    pub fn arbiter(&self, op: &str, robot: &str) -> String {
        format!("{}/arbiter/{}/{robot}", self.base(), encode_op(op))
    }

    /// Every question to the arbiter.
    pub fn all_arbiter(&self) -> String {
        format!("{}/arbiter/*/*", self.base())
    }

    /// Splits an arbiter key into (operation id, robot).
    pub fn parse_arbiter(&self, key: &str) -> Option<(String, String)> {
        self.parse_op_robot("arbiter", key)
    }

    /// The robot named by a coordinator's `alive` token.
    pub fn parse_alive_coordinator(&self, key: &str) -> Option<String> {
        let robot = key.strip_prefix(&format!("{}/alive/coordinator/", self.base()))?;
        (!robot.is_empty() && !robot.contains('/')).then(|| robot.to_string())
    }

    /// The liveliness token of a running agent (`kind` one of [`AGENT_KINDS`]).
    pub fn alive(&self, kind: &str, id: &str) -> String {
        format!("{}/alive/{kind}/{id}", self.base())
    }

    pub fn alive_of(&self, kind: &str) -> String {
        format!("{}/alive/{kind}/*", self.base())
    }

    /// Operator → every agent: [`crate::Control`].
    pub fn control(&self) -> String {
        format!("{}/control", self.base())
    }

    /// The virtual cell's robot controller: what a hardware agent for the virtual cell
    /// forwards the coordinator's commands to ([`crate::HardwareCommand`]).
    pub fn virtual_do(&self, robot: &str) -> String {
        format!("{}/virtual/robot/{robot}/do", self.base())
    }

    /// Every virtual robot's commands, for the virtual cell.
    pub fn virtual_do_any(&self) -> String {
        format!("{}/virtual/robot/*/do", self.base())
    }

    /// The robot a `virtual/robot/<robot>/do` key is for.
    pub fn parse_virtual_do(&self, key: &str) -> Option<String> {
        let rest = key.strip_prefix(&format!("{}/virtual/robot/", self.base()))?;
        rest.strip_suffix("/do").map(str::to_string)
    }

    /// The virtual robot controller's answers ([`crate::HardwareResult`]).
    pub fn virtual_done(&self, robot: &str) -> String {
        format!("{}/virtual/robot/{robot}/done", self.base())
    }

    /// The virtual camera's images (pixels and [`crate::ImageHeader`], as on [`Keys::image`]).
    pub fn virtual_image(&self, robot: &str) -> String {
        format!("{}/virtual/robot/{robot}/image", self.base())
    }

    /// The virtual cell's trace, one JSON line per sample, in the simulator's trace format;
    /// each sample's attachment is its line's number (decimal, from 0).
    pub fn virtual_trace(&self) -> String {
        format!("{}/virtual/trace", self.base())
    }

    /// `flexteam run` → the virtual cell: publish the trace again from the line numbered
    /// by the payload (decimal, from 0): the lines a hub that was down never recorded.
    pub fn virtual_trace_resend(&self) -> String {
        format!("{}/virtual/trace/resend", self.base())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn names_with_key_syntax_are_refused() {
        for bad in ["", "a/b", "a*", "$x", "a b", "c#", "?"] {
            assert!(check_name("robot", bad).is_err(), "{bad:?}");
        }
        for good in ["cell-1", "robot_2", "ur5.left"] {
            assert!(check_name("robot", good).is_ok(), "{good:?}");
        }
        // Regression: a 66,000-character cell name aborted `flexteam run` inside Zenoh.
        assert!(check_name("robot", &"r".repeat(MAX_NAME_BYTES)).is_ok());
        let long = check_name("cell name", &"a".repeat(66_000)).expect_err("too long");
        assert_eq!(
            long.to_string(),
            "cell name is 66000 bytes long; a name may have at most 255"
        );
    }

    /// Regression: the empty id was written `%00`, which is also the escape of a NUL byte.
    #[test]
    fn an_empty_id_and_a_nul_byte_have_different_chunks() {
        assert_ne!(encode_op(""), encode_op("\0"));
        assert_eq!(decode_op(&encode_op("\0")), Some("\0".to_string()));
        assert_eq!(decode_op(&encode_op("")), Some(String::new()));
    }

    #[test]
    fn an_arbiter_key_names_its_operation_and_robot() {
        let keys = Keys::new("lab").unwrap();
        let key = keys.arbiter("place lid/2*", "r1");
        assert_eq!(key, "flexteam/lab/arbiter/place%20lid%2F2%2A/r1");
        assert_eq!(
            keys.parse_arbiter(&key),
            Some(("place lid/2*".to_string(), "r1".to_string()))
        );
        assert_eq!(keys.parse_arbiter("flexteam/lab/claim/a/r1"), None);
        assert_eq!(
            keys.parse_alive_coordinator(&keys.alive("coordinator", "r2")),
            Some("r2".to_string())
        );
        assert_eq!(
            keys.parse_alive_coordinator(&keys.alive("hardware", "r2")),
            None
        );
    }

    #[test]
    fn a_claim_key_names_its_operation_and_robot() {
        let keys = Keys::new("lab").unwrap();
        let key = keys.claim("place lid/2*", "r1");
        assert_eq!(key, "flexteam/lab/claim/place%20lid%2F2%2A/r1");
        assert_eq!(
            keys.parse_claim(&key),
            Some(("place lid/2*".to_string(), "r1".to_string()))
        );
        assert_eq!(keys.parse_claim("flexteam/other/claim/a/r1"), None);
    }

    proptest! {
        #[test]
        fn op_ids_round_trip_through_one_key_chunk(op in ".{0,24}") {
            let chunk = encode_op(&op);
            prop_assert!(check_name("op", &chunk.replace('%', "_")).is_ok());
            prop_assert_eq!(decode_op(&chunk), Some(op));
        }
    }
}
