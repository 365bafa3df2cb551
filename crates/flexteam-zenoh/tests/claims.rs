//! The claim protocol over real Zenoh sessions on loopback: robots racing for one operation never both go ahead, and a crashed robot's claim goes with it.
#![allow(clippy::unwrap_used)]

use flexteam_protocol::keys::Keys;
use flexteam_zenoh::bus::Bus;
use flexteam_zenoh::cell_file::Network;
use flexteam_zenoh::coordinator::{claim, release};
use std::sync::{Arc, Barrier, mpsc};
use std::time::{Duration, Instant};

fn network(port: u16) -> Network {
    Network::loopback(port)
}

fn open(net: &Network, keys: &Keys, hub: bool) -> Bus {
    let (tx, _rx) = mpsc::channel();
    // The receiver is dropped: these sessions only publish and query.
    Bus::open(net, hub, keys.clone(), tx).unwrap()
}

/// Waits until every session sees every other one's `alive` token.
fn meshed(buses: &[Bus], keys: &Keys) {
    let until = Instant::now() + Duration::from_secs(20);
    loop {
        let all = buses.iter().all(|b| {
            b.alive(&keys.alive_of("coordinator"), Duration::from_millis(200))
                .unwrap()
                .len()
                == buses.len()
        });
        if all {
            return;
        }
        assert!(
            Instant::now() < until,
            "the sessions never all saw each other"
        );
    }
}

#[test]
fn robots_racing_for_one_operation_never_both_go_ahead() {
    let net = network(17831);
    let keys = Keys::new("claims1").unwrap();
    let _hub = open(&net, &keys, true);
    let robots = ["r1", "r2", "r3"];
    let buses: Vec<Bus> = robots.iter().map(|_| open(&net, &keys, false)).collect();
    let _alive: Vec<_> = buses
        .iter()
        .zip(robots)
        .map(|(b, r)| b.token(&keys.alive("coordinator", r)).unwrap())
        .collect();
    meshed(&buses, &keys);
    let buses = Arc::new(buses);
    // Simultaneous claims (a barrier), then claims 100 ms apart: never two winners;
    // apart, exactly one, the first. The decision from tokens alone that this replaced
    // let two robots go ahead when the machine was loaded (round 22 of a CI run).
    for round in 0..30 {
        let stagger = if round < 20 { 0 } else { 100 };
        let op = format!("op-{round}");
        let barrier = Arc::new(Barrier::new(robots.len()));
        let handles: Vec<_> = robots
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let (buses, keys, op, barrier) =
                    (buses.clone(), keys.clone(), op.clone(), barrier.clone());
                let r = r.to_string();
                std::thread::spawn(move || {
                    barrier.wait();
                    std::thread::sleep(Duration::from_millis(stagger * i as u64));
                    let got = claim(&buses[i], &keys, &op, &r).unwrap();
                    // Hold a won claim a moment, as a robot holds it while it works.
                    let won = got.is_ok();
                    std::thread::sleep(Duration::from_millis(300));
                    if let Ok(held) = got {
                        release(&buses[i], &keys, held).unwrap();
                    }
                    won
                })
            })
            .collect();
        let won: Vec<bool> = handles.into_iter().map(|h| h.join().unwrap()).collect();
        let winners = won.iter().filter(|&&w| w).count();
        assert!(
            winners <= 1,
            "round {round}: {winners} robots went ahead with {op}"
        );
        if stagger > 0 {
            assert_eq!(
                won,
                [true, false, false],
                "round {round}: the first claim wins"
            );
        }
    }
}

#[test]
fn a_crashed_robots_claim_goes_with_its_session() {
    let net = network(17832);
    let keys = Keys::new("claims2").unwrap();
    let _hub = open(&net, &keys, true);
    let a = open(&net, &keys, false);
    let b = open(&net, &keys, false);
    let _ta = a.token(&keys.alive("coordinator", "r1")).unwrap();
    let _tb = b.token(&keys.alive("coordinator", "r2")).unwrap();
    meshed(&[a, b].into_iter().collect::<Vec<_>>(), &keys);
    // The meshed check consumed the sessions; open two fresh ones for the claim itself.
    let a = open(&net, &keys, false);
    let b = open(&net, &keys, false);
    let alive_a = a.token(&keys.alive("coordinator", "r1")).unwrap();
    let held = claim(&a, &keys, "lid", "r1").unwrap();
    assert!(held.is_ok());
    let until = Instant::now() + Duration::from_secs(10);
    loop {
        match claim(&b, &keys, "lid", "r2").unwrap() {
            Err(other) => {
                assert_eq!(other, "r1");
                break;
            }
            Ok(_) => assert!(Instant::now() < until, "r2 never saw r1's claim"),
        }
    }
    // r1 crashes (its session ends, releasing nothing): r2 may take the operation.
    std::mem::forget(held);
    drop(alive_a);
    a.close();
    let until = Instant::now() + Duration::from_secs(10);
    loop {
        if claim(&b, &keys, "lid", "r2").unwrap().is_ok() {
            break;
        }
        assert!(Instant::now() < until, "r1's claim outlived its session");
        std::thread::sleep(Duration::from_millis(100));
    }
}
