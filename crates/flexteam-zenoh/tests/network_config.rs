//! The Zenoh configurations the agents open their sessions with: the bundled default cell stays on loopback, and the shipped secure cell's Zenoh file is one Zenoh accepts, with TLS and access control in force.

use flexteam_zenoh::{CellFile, bus};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/cells")
}

/// A shipped cell file, read as the binary reads one: paths inside it from its folder.
fn shipped(name: &str) -> CellFile {
    let path = examples().join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    CellFile::parse(&text, name, &examples()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A configuration entry as JSON (Zenoh answers with its JSON text).
fn get(config: &zenoh::Config, key: &str) -> serde_json::Value {
    let text = config
        .get_json(key)
        .unwrap_or_else(|e| panic!("{key}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{key}: {text}: {e}"))
}

/// The endpoints of a list entry, whether Zenoh stores it as one list or per mode.
fn endpoints(config: &zenoh::Config, key: &str) -> Vec<String> {
    let v = get(config, key);
    let list = match &v {
        serde_json::Value::Array(_) => v.clone(),
        serde_json::Value::Object(per_mode) => per_mode.get("peer").cloned().unwrap_or_default(),
        other => panic!("{key}: {other}"),
    };
    list.as_array()
        .unwrap_or_else(|| panic!("{key}: {v}"))
        .iter()
        .map(|e| {
            e.as_str()
                .unwrap_or_else(|| panic!("{key}: {e}"))
                .to_string()
        })
        .collect()
}

#[test]
fn the_default_cell_listens_on_loopback_only_and_does_not_scout() {
    let cell = CellFile::default_cell().expect("the bundled cell");
    for hub in [true, false] {
        let config = bus::config(&cell.network, hub).expect("a configuration");
        let listen = endpoints(&config, "listen/endpoints");
        assert!(!listen.is_empty(), "hub {hub}: listens nowhere");
        for e in &listen {
            assert!(e.starts_with("tcp/127.0.0.1:"), "hub {hub} listens on {e}");
        }
        assert_eq!(
            get(&config, "scouting/multicast/enabled"),
            false,
            "hub {hub}"
        );
    }
}

#[test]
fn the_shipped_secure_zenoh_file_is_accepted_with_tls_and_access_control() {
    let file = examples().join("secure-zenoh.json5");
    let config =
        zenoh::Config::from_file(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert_eq!(
        get(&config, "transport/link/protocols"),
        serde_json::json!(["tls"])
    );
    assert_eq!(get(&config, "transport/link/tls/enable_mtls"), true);
    assert_eq!(get(&config, "access_control/enabled"), true);
    assert_eq!(get(&config, "access_control/default_permission"), "deny");
    let rules = get(&config, "access_control/rules");
    assert_eq!(
        rules[0]["key_exprs"],
        serde_json::json!(["flexteam/secure/**"]),
        "{rules}"
    );
}

#[test]
fn the_secure_cell_listens_on_tls_over_its_zenoh_file() {
    let cell = shipped("secure.toml");
    assert_eq!(cell.name, "secure");
    for hub in [true, false] {
        let config = bus::config(&cell.network, hub).expect("a configuration");
        for e in endpoints(&config, "listen/endpoints") {
            assert!(e.starts_with("tls/127.0.0.1:"), "hub {hub} listens on {e}");
        }
        for e in endpoints(&config, "connect/endpoints") {
            assert!(e.starts_with("tls/"), "hub {hub} connects to {e}");
        }
        // The file's security settings survive the cell's own settings.
        assert_eq!(get(&config, "access_control/enabled"), true);
        assert_eq!(get(&config, "scouting/multicast/enabled"), false);
    }
}

#[test]
fn the_documented_virtual_cell_is_the_bundled_default() {
    let mut documented = shipped("virtual.toml");
    let default = CellFile::default_cell().expect("the bundled cell");
    documented.source = default.source.clone();
    assert_eq!(documented, default);
}

/// Regression: a bad Zenoh configuration file was called a "cell file", and its message
/// ended with where in Zenoh's own source the error was raised.
#[test]
fn a_bad_zenoh_configuration_is_named_as_one_without_zenohs_source_location() {
    let dir = std::env::temp_dir().join(format!("flexteam-zenoh-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    std::fs::write(dir.join("z.json5"), "this is not JSON5").expect("write");
    let cell = CellFile::parse("[network]\nzenoh_config = \"z.json5\"\n", "cell.toml", &dir)
        .expect("a cell");
    let err = bus::config(&cell.network, true)
        .map(|_| ())
        .expect_err("refused");
    let _ = std::fs::remove_dir_all(&dir);
    let err = err.to_string();
    assert!(
        err.contains("the cell file's zenoh_config") && err.contains("z.json5"),
        "{err}"
    );
    assert!(!err.contains(".rs:"), "{err}");
}
