//! The claim arbiter the cell's hub runs: the one place that decides which robot may execute an operation.
//!
//! Liveliness tokens alone cannot decide that. Two robots that declare a token and then
//! look for each other's see each other only if the declarations arrive in time, and on
//! a loaded machine they did not: both went ahead (the regression round of
//! `tests/claims.rs`). The arbiter answers claims one at a time, in the order they reach
//! it, so the first asker holds the operation until it gives it up or its coordinator's
//! session ends; everyone else is told who holds it. It lives in the hub because every
//! agent of a cell is linked to the hub anyway: a cell without its hub cannot work.

use crate::{ZenohError, error::zerr};
use flexteam_protocol::keys::Keys;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};
use zenoh::Wait;
use zenoh::sample::SampleKind;

/// The query parameter that gives a hold up.
pub const RELEASE: &str = "release";

/// Who holds which operation: the arbiter's whole state, without IO.
#[derive(Debug, Default)]
pub struct Holds {
    by_op: HashMap<String, String>,
}

impl Holds {
    /// `robot` asks for `op`: the holder afterwards (`robot` itself if it was free).
    pub fn ask(&mut self, op: &str, robot: &str) -> String {
        self.by_op
            .entry(op.to_string())
            .or_insert_with(|| robot.to_string())
            .clone()
    }

    /// `robot` gives `op` up; nothing happens if someone else holds it.
    pub fn release(&mut self, op: &str, robot: &str) {
        if self.by_op.get(op).is_some_and(|h| h == robot) {
            self.by_op.remove(op);
        }
    }

    /// `robot`'s coordinator is gone: whatever it held is free.
    pub fn robot_gone(&mut self, robot: &str) {
        self.by_op.retain(|_, h| h != robot);
    }

    pub fn holder(&self, op: &str) -> Option<&str> {
        self.by_op.get(op).map(String::as_str)
    }
}

/// The running arbiter: a queryable on the arbiter's keys and a watch on coordinators.
pub struct Arbiter {
    _queryable: zenoh::query::Queryable<()>,
    _coordinators: zenoh::pubsub::Subscriber<()>,
}

impl std::fmt::Debug for Arbiter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Arbiter")
    }
}

impl Arbiter {
    pub fn start(session: &zenoh::Session, keys: &Keys) -> Result<Arbiter, ZenohError> {
        let holds = Arc::new(Mutex::new(Holds::default()));
        let (h, k) = (holds.clone(), keys.clone());
        let queryable = session
            .declare_queryable(keys.all_arbiter())
            .callback(move |query| {
                let key = query.key_expr().clone();
                let Some((op, robot)) = k.parse_arbiter(key.as_str()) else {
                    return;
                };
                let answer = {
                    let mut holds = h.lock().unwrap_or_else(PoisonError::into_inner);
                    if query.parameters().as_str() == RELEASE {
                        holds.release(&op, &robot);
                        String::new()
                    } else {
                        holds.ask(&op, &robot)
                    }
                };
                // A lost reply is the asker's timeout, which it reads as contested.
                let _ = query.reply(key, answer).wait();
            })
            .wait()
            .map_err(zerr("starting the claim arbiter"))?;
        let k = keys.clone();
        let coordinators = session
            .liveliness()
            .declare_subscriber(keys.alive_of("coordinator"))
            .callback(move |s| {
                if s.kind() != SampleKind::Delete {
                    return;
                }
                if let Some(robot) = k.parse_alive_coordinator(s.key_expr().as_str()) {
                    holds
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner)
                        .robot_gone(&robot);
                }
            })
            .wait()
            .map_err(zerr("watching coordinators for the claim arbiter"))?;
        Ok(Arbiter {
            _queryable: queryable,
            _coordinators: coordinators,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_asker_holds_until_it_releases() {
        let mut h = Holds::default();
        assert_eq!(h.ask("op-1", "r1"), "r1");
        assert_eq!(h.ask("op-1", "r2"), "r1");
        assert_eq!(h.ask("op-1", "r1"), "r1", "asking again keeps the hold");
        h.release("op-1", "r2");
        assert_eq!(h.holder("op-1"), Some("r1"), "only the holder releases");
        h.release("op-1", "r1");
        assert_eq!(h.ask("op-1", "r2"), "r2");
    }

    #[test]
    fn a_gone_robot_frees_what_it_held_and_nothing_else() {
        let mut h = Holds::default();
        h.ask("a", "r1");
        h.ask("b", "r2");
        h.ask("c", "r1");
        h.robot_gone("r1");
        assert_eq!(h.holder("a"), None);
        assert_eq!(h.holder("b"), Some("r2"));
        assert_eq!(h.holder("c"), None);
    }
}
