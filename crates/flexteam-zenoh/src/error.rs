//! The adapter crate's one error type.

use std::fmt;

/// Why an agent could not start or had to stop.
#[derive(Debug)]
pub enum ZenohError {
    /// The cell file: which file, where, what to do.
    Cell { file: String, message: String },
    /// Zenoh refused a configuration, a session, a declaration or a publication.
    Zenoh(String),
    /// The task model could not be loaded or does not fit the cell.
    Model(String),
    /// A peer sent something this agent cannot act on.
    Protocol(flexteam_protocol::ProtocolError),
    /// The coordination agent or the virtual cell reported an error.
    Engine(String),
    /// Nobody answered in time (an agent that never appeared).
    Timeout(String),
    /// Another agent already does this agent's job in the cell.
    AlreadyRunning(String),
}

impl fmt::Display for ZenohError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ZenohError::Cell { file, message } => write!(f, "cell file {file}: {message}"),
            ZenohError::Zenoh(m) => write!(f, "zenoh: {m}"),
            ZenohError::Model(m) => write!(f, "{m}"),
            ZenohError::Protocol(e) => write!(f, "{e}"),
            ZenohError::Engine(m) => write!(f, "{m}"),
            ZenohError::Timeout(m) | ZenohError::AlreadyRunning(m) => write!(f, "{m}"),
        }
    }
}

// No `source()`: every message already ends with its cause, and the binary prints the
// chain (`{:#}`), which then said it twice ("Is a directory (os error 21): Is a directory
// (os error 21)").
impl std::error::Error for ZenohError {}

impl From<flexteam_protocol::ProtocolError> for ZenohError {
    fn from(e: flexteam_protocol::ProtocolError) -> Self {
        ZenohError::Protocol(e)
    }
}

/// Zenoh's errors are boxed trait objects; their text is what a user can act on, once the
/// place in Zenoh's source that each of them names is taken out.
pub(crate) fn zerr(context: &str) -> impl Fn(zenoh::Error) -> ZenohError + '_ {
    move |e| {
        ZenohError::Zenoh(format!(
            "{context}: {}",
            without_source_places(&e.to_string())
        ))
    }
}

/// `text` without the ` at /…/zenoh-link-1.10.2/src/lib.rs:183` that Zenoh's errors end
/// with: a path on the machine that built the program, which tells a user nothing.
fn without_source_places(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(" at ") {
        let after = &rest[i + 4..];
        let word_end = after.find(char::is_whitespace).unwrap_or(after.len());
        // The place, without what closes the sentence or a bracket around it.
        let place = after[..word_end].trim_end_matches(['.', ',', ';', ')', ']']);
        let is_place = place
            .rsplit_once(".rs:")
            .is_some_and(|(_, line)| !line.is_empty() && line.bytes().all(|b| b.is_ascii_digit()));
        if is_place {
            out.push_str(&rest[..i]);
            let closing = &after[place.len()..];
            rest = closing.strip_prefix('.').unwrap_or(closing);
        } else {
            out.push_str(&rest[..i + 4]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::without_source_places;

    #[test]
    fn zenohs_source_places_are_taken_out_of_its_messages() {
        for (given, said) in [
            (
                "Unicast not supported for udp protocol at /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/zenoh-link-1.10.2/src/lib.rs:183.",
                "Unicast not supported for udp protocol",
            ),
            (
                "a at src/a.rs:1. - Caused by b at src/b.rs:22",
                "a - Caused by b",
            ),
            (
                "[127.0.0.1:17699: Address already in use (os error 98) at /r/zenoh-link-commons-1.10.2/src/tcp.rs:61.])",
                "[127.0.0.1:17699: Address already in use (os error 98)])",
            ),
            ("looked at the table at noon", "looked at the table at noon"),
            ("at x.rs:", "at x.rs:"),
        ] {
            assert_eq!(without_source_places(given), said);
        }
    }
}
