//! The Zenoh session of one agent: opened from the cell's network settings, publishing and subscribing protocol messages into one inbox.
//!
//! Every subscription delivers into a single `std::sync::mpsc` channel of [`Inbound`], so
//! that each agent is one plain loop over `recv_timeout`: no async runtime in the agents'
//! code, and the order in which one agent sees events is the order they arrived.

use crate::cell_file::Network;
use crate::{ZenohError, error::zerr};
use flexteam_protocol::{Message, keys::Keys};
use std::sync::mpsc::Sender;
use std::time::Duration;
use zenoh::Wait;
use zenoh::sample::SampleKind;

/// What an agent's subscriptions deliver.
#[derive(Debug)]
pub enum Inbound {
    /// A sample on a subscribed key: its key, payload and attachment.
    Sample {
        tag: &'static str,
        key: String,
        payload: Vec<u8>,
        attachment: Option<Vec<u8>>,
    },
    /// A liveliness token appeared (`alive`) or disappeared.
    Liveliness {
        tag: &'static str,
        key: String,
        alive: bool,
    },
}

/// Builds the Zenoh configuration of an agent: peer mode, no multicast scouting (it would
/// answer on every interface) and the cell's endpoints, over the cell's Zenoh
/// configuration file when it names one.
///
/// The file is a base (TLS certificates, access control), not the whole story: the
/// endpoints and the settings below are always the cell file's, so that one file serves
/// the hub and every agent, each listening where it should.
pub fn config(network: &Network, hub: bool) -> Result<zenoh::Config, ZenohError> {
    let mut c = match &network.zenoh_config {
        Some(path) => zenoh::Config::from_file(path).map_err(|e| {
            ZenohError::Zenoh(format!(
                "the cell file's zenoh_config {}: not a valid Zenoh configuration (JSON5): {}",
                path.display(),
                without_source_location(&e.to_string())
            ))
        })?,
        None => zenoh::Config::default(),
    };
    let set = |c: &mut zenoh::Config, k: &str, v: &str| {
        c.insert_json5(k, v)
            .map_err(|e| ZenohError::Zenoh(format!("setting {k}: {e}")))
    };
    // The hub is a router: it forwards between agents that have not (yet) connected to
    // each other directly, such as agents started before it.
    set(&mut c, "mode", if hub { "\"router\"" } else { "\"peer\"" })?;
    set(&mut c, "scouting/multicast/enabled", "false")?;
    let listen = if hub {
        &network.listen
    } else {
        &network.peer_listen
    };
    set(&mut c, "listen/endpoints", &json_list(listen))?;
    // A hub must start even while its own listen endpoint is also in `connect`.
    let connect: Vec<String> = if hub {
        network
            .connect
            .iter()
            .filter(|e| !network.listen.contains(e))
            .cloned()
            .collect()
    } else {
        network.connect.clone()
    };
    set(&mut c, "connect/endpoints", &json_list(&connect))?;
    // Keep trying to reach the hub: agents may start before it.
    set(&mut c, "connect/timeout_ms", "{ router: -1, peer: -1 }")?;
    // And try again within a second of losing it (Zenoh backs off to 4 s): a resumed run
    // looks for the agents of the run it continues, and must find them before it would
    // start a second set.
    set(
        &mut c,
        "connect/retry",
        "{ period_init_ms: 500, period_max_ms: 1000, period_increase_factor: 2 }",
    )?;
    set(
        &mut c,
        "connect/exit_on_failure",
        "{ router: false, peer: false }",
    )?;
    set(
        &mut c,
        "listen/exit_on_failure",
        "{ router: true, peer: true }",
    )?;
    // A peer that stops answering (a frozen process, a cut cable) is declared gone
    // after 3 s instead of Zenoh's 10: its liveliness tokens go with it, so its
    // claims are released and its coordinator notices a lost hardware agent soon.
    set(&mut c, "transport/link/tx/lease", "3000")?;
    // Whatever the file says, these agents speak the protocol on their own keys only.
    set(&mut c, "adminspace/enabled", "false")?;
    Ok(c)
}

/// Zenoh's error text ends with where in its own source it was raised (`... at
/// /root/.cargo/registry/src/.../zenoh-config-1.10.2/src/lib.rs:1504`): no use to a user.
fn without_source_location(text: &str) -> &str {
    match text.rfind(" at ") {
        Some(i) if text[i..].contains(".rs:") => text[..i].trim_end(),
        _ => text,
    }
}

fn json_list(items: &[String]) -> String {
    serde_json::to_string(items).unwrap_or_else(|_| "[]".to_string())
}

/// An open session, with the cell's keys and the agent's inbox.
pub struct Bus {
    pub session: zenoh::Session,
    pub keys: Keys,
    inbox: Sender<Inbound>,
    subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    /// The cell's claim arbiter, run by the hub.
    _arbiter: Option<crate::arbiter::Arbiter>,
}

impl std::fmt::Debug for Bus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bus")
            .field("cell", &self.keys.cell())
            .field("zid", &self.session.zid())
            .finish()
    }
}

impl Bus {
    pub fn open(
        network: &Network,
        hub: bool,
        keys: Keys,
        inbox: Sender<Inbound>,
    ) -> Result<Bus, ZenohError> {
        Bus::open_with(config(network, hub)?, hub, keys, inbox)
    }

    /// [`Bus::open`] with a configuration already made by [`config`], for a caller that
    /// tells a bad configuration apart from a session that cannot open.
    pub fn open_with(
        config: zenoh::Config,
        hub: bool,
        keys: Keys,
        inbox: Sender<Inbound>,
    ) -> Result<Bus, ZenohError> {
        let session = zenoh::open(config)
            .wait()
            .map_err(zerr("opening the Zenoh session"))?;
        let arbiter = if hub {
            Some(crate::arbiter::Arbiter::start(&session, &keys)?)
        } else {
            None
        };
        Ok(Bus {
            session,
            keys,
            inbox,
            subscribers: Vec::new(),
            _arbiter: arbiter,
        })
    }

    /// Delivers every sample on `key` to the inbox, tagged.
    pub fn subscribe(&mut self, key: &str, tag: &'static str) -> Result<(), ZenohError> {
        let tx = self.inbox.clone();
        let sub = self
            .session
            .declare_subscriber(key.to_string())
            .callback(move |s| {
                let _ = tx.send(Inbound::Sample {
                    tag,
                    key: s.key_expr().as_str().to_string(),
                    payload: s.payload().to_bytes().into_owned(),
                    attachment: s.attachment().map(|a| a.to_bytes().into_owned()),
                });
            })
            .wait()
            .map_err(zerr("subscribing"))?;
        self.subscribers.push(sub);
        Ok(())
    }

    /// Delivers the appearance and disappearance of liveliness tokens under `key`,
    /// starting with those alive now.
    pub fn watch(&mut self, key: &str, tag: &'static str) -> Result<(), ZenohError> {
        let tx = self.inbox.clone();
        let sub = self
            .session
            .liveliness()
            .declare_subscriber(key.to_string())
            .history(true)
            .callback(move |s| {
                let _ = tx.send(Inbound::Liveliness {
                    tag,
                    key: s.key_expr().as_str().to_string(),
                    alive: s.kind() == SampleKind::Put,
                });
            })
            .wait()
            .map_err(zerr("watching liveliness"))?;
        self.subscribers.push(sub);
        Ok(())
    }

    pub fn publish<M: Message>(&self, key: &str, message: &M) -> Result<(), ZenohError> {
        self.session
            .put(key.to_string(), message.encode())
            .wait()
            .map_err(zerr("publishing"))
    }

    /// Publishes raw bytes with raw bytes as the attachment (a trace line and its number).
    pub fn publish_raw_with(
        &self,
        key: &str,
        payload: Vec<u8>,
        attachment: Vec<u8>,
    ) -> Result<(), ZenohError> {
        self.session
            .put(key.to_string(), payload)
            .attachment(attachment)
            .wait()
            .map_err(zerr("publishing"))
    }

    /// Publishes raw bytes with a message as the attachment (images).
    pub fn publish_with<M: Message>(
        &self,
        key: &str,
        payload: Vec<u8>,
        attachment: &M,
    ) -> Result<(), ZenohError> {
        self.session
            .put(key.to_string(), payload)
            .attachment(attachment.encode())
            .wait()
            .map_err(zerr("publishing"))
    }

    /// Whether this session is linked to the cell's hub (a router) now. Links to other
    /// agents are not enough: peers do not forward for each other, so an agent cut off
    /// from the hub is invisible to those it has no direct link with.
    pub fn linked_to_hub(&self) -> bool {
        self.session.info().routers_zid().wait().next().is_some()
    }

    /// Whether anyone subscribes to `key` now, as this session's routing knows it. A
    /// message put before the subscriber's declaration arrived would be lost, so agents
    /// ask this before they rely on a peer they have just seen appear.
    pub fn has_subscribers(&self, key: &str) -> Result<bool, ZenohError> {
        let publisher = self
            .session
            .declare_publisher(key.to_string())
            .wait()
            .map_err(zerr("declaring a publisher"))?;
        let status = publisher
            .matching_status()
            .wait()
            .map_err(zerr("asking for subscribers"))?;
        Ok(status.matching())
    }

    pub fn token(&self, key: &str) -> Result<zenoh::liveliness::LivelinessToken, ZenohError> {
        self.session
            .liveliness()
            .declare_token(key.to_string())
            .wait()
            .map_err(zerr("declaring a liveliness token"))
    }

    /// The keys of the liveliness tokens alive under `key` now, as the network knows them
    /// (those that answered within `timeout`).
    pub fn alive(&self, key: &str, timeout: Duration) -> Result<Vec<String>, ZenohError> {
        let replies = self
            .session
            .liveliness()
            .get(key.to_string())
            .timeout(timeout)
            .wait()
            .map_err(zerr("querying liveliness"))?;
        let mut out = Vec::new();
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                out.push(sample.key_expr().as_str().to_string());
            }
        }
        Ok(out)
    }

    /// Asks the hub's claim arbiter (a query on `key` with `parameters`): its answer, or
    /// `None` if none came within `timeout`.
    pub fn ask_arbiter(
        &self,
        key: &str,
        parameters: &str,
        timeout: Duration,
    ) -> Result<Option<String>, ZenohError> {
        let replies = self
            .session
            .get(format!("{key}?{parameters}"))
            .timeout(timeout)
            .wait()
            .map_err(zerr("asking the claim arbiter"))?;
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                return Ok(Some(
                    String::from_utf8_lossy(&sample.payload().to_bytes()).into_owned(),
                ));
            }
        }
        Ok(None)
    }

    /// Closes the session, so that peers see this agent's tokens go at once.
    pub fn close(self) {
        let Bus {
            session,
            subscribers,
            _arbiter,
            ..
        } = self;
        drop(_arbiter);
        drop(subscribers);
        let _ = session.close().wait();
    }
}
