//! The cell file (TOML): the cell's name, its robots, where its agents meet on the network, and whether the cell is virtual.

use crate::ZenohError;
use flexteam_protocol::keys;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The bundled default cell: one robot, one simulated person, everything on loopback.
pub const DEFAULT_CELL: &str = include_str!("default-cell.toml");

/// A cell as the agents need it.
#[derive(Debug, Clone, PartialEq)]
pub struct CellFile {
    /// Where it was read from (`<bundled default cell>` for [`DEFAULT_CELL`]).
    pub source: String,
    pub name: String,
    pub robots: Vec<String>,
    pub strategy: String,
    /// `memory`'s oldest grasp image a dispatch may rest on, seconds (0: one taken for it).
    pub verify_max_age_s: f64,
    pub network: Network,
    pub virtual_cell: Option<VirtualCell>,
    pub journal: Option<PathBuf>,
    /// Whether perception tells the coordinators that a hand over a position means someone
    /// works there (`[perception] hands_at_work`): true unless people here reach across
    /// other places.
    pub hands_at_work: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    /// Endpoints the run's hub (`flexteam run`) listens on.
    pub listen: Vec<String>,
    /// Endpoints every agent connects to.
    pub connect: Vec<String>,
    /// Endpoints each agent listens on for its peers (loopback, any free port, by default).
    pub peer_listen: Vec<String>,
    /// A Zenoh configuration (JSON5) that every agent's session starts from: TLS, access
    /// control. The endpoints and the agents' own settings are set over it
    /// ([`crate::bus::config`]); docs/cell-security.md.
    pub zenoh_config: Option<PathBuf>,
}

impl Network {
    /// Everything on loopback around a hub at `port`: benchmarks and tests.
    pub fn loopback(port: u16) -> Network {
        let hub = format!("tcp/127.0.0.1:{port}");
        Network {
            listen: vec![hub.clone()],
            connect: vec![hub],
            peer_listen: vec!["tcp/127.0.0.1:0".into()],
            zenoh_config: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct VirtualCell {
    pub humans: u32,
    pub scenario: Option<PathBuf>,
    pub seed: u64,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// Whether `flexteam run` starts the virtual cell, hardware and perception agents itself.
    pub spawn_agents: bool,
    /// Whether it starts the hardware agents among them (`hardware = "external"`: another
    /// program, such as `examples/agents/hardware_agent.py`, is each robot's hardware agent).
    pub spawn_hardware: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<String>,
    robots: Option<Vec<String>>,
    strategy: Option<String>,
    verify_max_age_s: Option<f64>,
    network: Option<RawNetwork>,
    #[serde(rename = "virtual")]
    virtual_cell: Option<RawVirtual>,
    journal: Option<RawJournal>,
    perception: Option<RawPerception>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPerception {
    hands_at_work: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNetwork {
    listen: Option<Vec<String>>,
    connect: Option<Vec<String>>,
    peer_listen: Option<Vec<String>>,
    zenoh_config: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVirtual {
    humans: Option<u32>,
    scenario: Option<PathBuf>,
    seed: Option<u64>,
    speed: Option<f64>,
    agents: Option<String>,
    hardware: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJournal {
    path: Option<PathBuf>,
}

impl CellFile {
    /// The bundled default cell.
    pub fn default_cell() -> Result<CellFile, ZenohError> {
        CellFile::parse(DEFAULT_CELL, "<bundled default cell>", Path::new("."))
    }

    /// Parses a cell file's text. `source` names it in messages; relative paths inside it
    /// are taken from `dir`, the file's folder. Reading the file is the binary's work.
    pub fn parse(text: &str, source: &str, dir: &Path) -> Result<CellFile, ZenohError> {
        let bad = |message: String| ZenohError::Cell {
            file: source.to_string(),
            message,
        };
        let raw: Raw = toml::from_str(text).map_err(|e| bad(e.to_string().trim().to_string()))?;
        let name = raw.name.unwrap_or_else(|| "default".to_string());
        keys::check_name("cell name", &name).map_err(|e| bad(e.to_string()))?;
        let robots = raw.robots.unwrap_or_else(|| vec!["r1".to_string()]);
        if robots.is_empty() {
            return Err(bad("`robots` is empty: name at least one robot".into()));
        }
        // Each robot is a coordinator thread and, in a virtual cell, a process of its own:
        // 5000 robots started 5000 hardware agents. The simulator's team limit is the bound.
        let most = flexteam_sim::MAX_TEAM_ROBOTS;
        if robots.len() > most {
            return Err(bad(format!(
                "`robots` names {} robots: a cell may have at most {most}",
                robots.len()
            )));
        }
        for (i, r) in robots.iter().enumerate() {
            keys::check_name("robot", r).map_err(|e| bad(e.to_string()))?;
            if robots[..i].contains(r) {
                return Err(bad(format!("robot `{r}` is listed twice in `robots`")));
            }
        }
        let strategy = raw.strategy.unwrap_or_else(|| "memory".to_string());
        let verify_max_age_s = raw.verify_max_age_s.unwrap_or(0.0);
        let most = flexteam_sim::MAX_VERIFY_AGE_S;
        if !(verify_max_age_s.is_finite() && (0.0..=most).contains(&verify_max_age_s)) {
            return Err(bad(format!(
                "`verify_max_age_s` must be from 0 to {most} s (0, the default, verifies each dispatch with an image taken for it), not {verify_max_age_s}"
            )));
        }
        let rel = |p: PathBuf| if p.is_absolute() { p } else { dir.join(p) };
        let net = raw.network.unwrap_or(RawNetwork {
            listen: None,
            connect: None,
            peer_listen: None,
            zenoh_config: None,
        });
        let hub = vec!["tcp/127.0.0.1:7447".to_string()];
        let network = Network {
            listen: net.listen.unwrap_or_else(|| hub.clone()),
            connect: net.connect.unwrap_or(hub),
            peer_listen: net
                .peer_listen
                .unwrap_or_else(|| vec!["tcp/127.0.0.1:0".to_string()]),
            zenoh_config: net.zenoh_config.map(rel),
        };
        // An empty list is not "the default": with nowhere to listen or connect, the agents
        // never met, and the run waited for its hardware agent for ever.
        for (field, list, example) in [
            ("listen", &network.listen, "where the hub listens"),
            ("connect", &network.connect, "where every agent connects"),
        ] {
            if list.is_empty() {
                return Err(bad(format!(
                    "[network] {field} = []: give at least one endpoint ({example}), such as \"tcp/127.0.0.1:7447\", or leave `{field}` out for that default"
                )));
            }
        }
        for e in network
            .listen
            .iter()
            .chain(&network.connect)
            .chain(&network.peer_listen)
        {
            if !e.contains('/') {
                return Err(bad(format!(
                    "endpoint `{e}` has no protocol: write it as `tcp/HOST:PORT` (or `tls/HOST:PORT`)"
                )));
            }
        }
        let virtual_cell = match raw.virtual_cell {
            None => None,
            Some(v) => {
                let speed = v.speed.unwrap_or(1.0);
                // Not just above 0: at 1e-300 the cell never got to its first second.
                if !(speed.is_finite() && (0.01..=1000.0).contains(&speed)) {
                    return Err(bad(format!(
                        "[virtual] speed = {speed}: give a number from 0.01 (a hundred times slower than real time) to 1000"
                    )));
                }
                let humans = v.humans.unwrap_or(1);
                let most = flexteam_sim::MAX_TEAM_HUMANS;
                if usize::try_from(humans).map_or(true, |h| h > most) {
                    return Err(bad(format!(
                        "[virtual] humans = {humans}: give at most {most} (or a scenario file)"
                    )));
                }
                let spawn_agents = spawn_or_external("agents", v.agents.as_deref()).map_err(bad)?;
                let spawn_hardware =
                    spawn_or_external("hardware", v.hardware.as_deref()).map_err(bad)?;
                Some(VirtualCell {
                    humans,
                    scenario: v.scenario.map(rel),
                    seed: v.seed.unwrap_or(1),
                    speed,
                    spawn_agents,
                    spawn_hardware,
                })
            }
        };
        Ok(CellFile {
            source: source.to_string(),
            name,
            robots,
            strategy,
            verify_max_age_s,
            network,
            virtual_cell,
            journal: raw.journal.and_then(|j| j.path).map(rel),
            hands_at_work: raw.perception.and_then(|p| p.hands_at_work).unwrap_or(true),
        })
    }
}

/// Reads a `[virtual]` field that says who starts some agents: `true` for "spawn" (the
/// default: `flexteam run` does), `false` for "external" (the user does).
fn spawn_or_external(field: &str, value: Option<&str>) -> Result<bool, String> {
    match value.unwrap_or("spawn") {
        "spawn" => Ok(true),
        "external" => Ok(false),
        other => Err(format!(
            "[virtual] {field} = \"{other}\": write \"spawn\" (flexteam run starts them) or \"external\" (you do)"
        )),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_default_cell_parses() {
        let c = CellFile::default_cell().unwrap();
        assert_eq!((c.name.as_str(), c.robots.len()), ("default", 1));
        let v = c.virtual_cell.unwrap();
        assert!(v.spawn_agents && v.spawn_hardware && v.humans == 1);
        // Loopback only, by default (issue 6: the default must not listen elsewhere).
        for e in c.network.listen.iter().chain(&c.network.peer_listen) {
            assert!(e.starts_with("tcp/127.0.0.1:"), "{e}");
        }
    }

    #[test]
    fn hardware_external_leaves_only_the_hardware_agents_to_the_user() {
        let parse = |text: &str| {
            let c = CellFile::parse(text, "cell.toml", Path::new(".")).unwrap();
            let v = c.virtual_cell.unwrap();
            (v.spawn_agents, v.spawn_hardware)
        };
        assert_eq!(parse("[virtual]\nhardware = \"external\""), (true, false));
        assert_eq!(parse("[virtual]\nhardware = \"spawn\""), (true, true));
        assert_eq!(parse("[virtual]\nhumans = 2"), (true, true));
    }

    #[test]
    fn hands_count_as_work_unless_the_cell_says_people_reach_across() {
        let parse = |text: &str| {
            CellFile::parse(text, "cell.toml", Path::new("."))
                .unwrap()
                .hands_at_work
        };
        assert!(parse(""));
        assert!(parse("[perception]\nhands_at_work = true"));
        assert!(!parse("[perception]\nhands_at_work = false"));
    }

    /// Regression: execution.md's configurable verification age could not be set.
    #[test]
    fn the_verification_age_is_the_cells_and_0_by_default() {
        let age = |text: &str| {
            CellFile::parse(text, "c.toml", Path::new("."))
                .unwrap()
                .verify_max_age_s
        };
        assert_eq!(age(""), 0.0, "execution.md's default");
        assert_eq!(age("verify_max_age_s = 0.5"), 0.5);
    }

    /// Regression: a cell of 5000 robots was taken, and its run started 5000 hardware agents.
    #[test]
    fn a_cell_of_more_robots_than_a_team_may_have_is_refused() {
        let list = |n: usize| {
            let names: Vec<String> = (0..n).map(|i| format!("\"r{i}\"")).collect();
            format!("robots = [{}]", names.join(", "))
        };
        let most = flexteam_sim::MAX_TEAM_ROBOTS;
        assert!(CellFile::parse(&list(most), "c.toml", Path::new(".")).is_ok());
        let err = CellFile::parse(&list(5000), "c.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!(
                "`robots` names 5000 robots: a cell may have at most {most}"
            )),
            "{err}"
        );
    }

    #[test]
    fn bad_cell_files_say_what_to_fix() {
        for (text, says) in [
            ("robots = []", "at least one robot"),
            ("robots = [\"r1\", \"r1\"]", "twice"),
            ("robots = [\"r/1\"]", "key expression"),
            ("name = \"a b\"", "key expression"),
            ("[network]\nlisten = [\"127.0.0.1:7447\"]", "tcp/HOST:PORT"),
            // Regression: empty lists were taken, and the agents never met.
            (
                "[network]\nlisten = []",
                "[network] listen = []: give at least one endpoint",
            ),
            (
                "[network]\nconnect = []",
                "[network] connect = []: give at least one endpoint",
            ),
            ("[virtual]\nspeed = 0", "from 0.01"),
            ("[virtual]\nspeed = 1e-300", "from 0.01"),
            ("[virtual]\nhumans = 4000000000", "at most 10000"),
            ("verify_max_age_s = -1", "from 0 to 10 s"),
            ("verify_max_age_s = nan", "from 0 to 10 s"),
            ("[virtual]\nagents = \"maybe\"", "spawn"),
            (
                "[virtual]\nhardware = \"python\"",
                "[virtual] hardware = \"python\": write \"spawn\"",
            ),
            ("colour = 1", "unknown field"),
            ("[perception]\nhands_at_work = \"no\"", "line 2"),
            ("[perception]\nhands = true", "unknown field"),
            ("name = ", "line 1"),
        ] {
            let err = CellFile::parse(text, "cell.toml", Path::new(".")).unwrap_err();
            let msg = err.to_string();
            assert!(msg.starts_with("cell file cell.toml: "), "{msg}");
            assert!(msg.contains(says), "{text:?}: {msg}");
        }
    }
}
