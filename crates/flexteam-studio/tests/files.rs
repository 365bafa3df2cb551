//! The workspace endpoints through `oneshot`: listing, reading, creating, saving with a backup, and every way of trying to leave the workspace.

mod common;

use axum::http::StatusCode;
use common::{Fixture, assert_error, example};
use serde_json::json;

/// The workspace's files as (path, kind).
fn listed(ws: &serde_json::Value) -> Vec<(&str, &str)> {
    ws["files"]
        .as_array()
        .expect("files")
        .iter()
        .map(|f| {
            (
                f["path"].as_str().unwrap_or(""),
                f["kind"].as_str().unwrap_or(""),
            )
        })
        .collect()
}

#[tokio::test]
async fn the_workspace_lists_models_and_scenarios_templates_and_strategies() {
    let f = Fixture::new();
    let (status, ws) = f.get("/api/workspace").await;
    assert_eq!(status, StatusCode::OK, "{ws}");
    assert_eq!(ws["name"], "ws");
    assert_eq!(ws["has_files"], true);
    assert_eq!(
        listed(&ws),
        [
            ("palletizing.xml", "model"),
            ("sub/stamping.xml", "model"),
            ("team.toml", "scenario")
        ]
    );
    assert!(ws["files"][0]["size"].as_u64().is_some_and(|s| s > 100));
    assert!(
        ws["files"][0]["modified_ms"]
            .as_u64()
            .is_some_and(|m| m > 0)
    );
    let templates: Vec<&str> = ws["templates"]
        .as_array()
        .expect("templates")
        .iter()
        .filter_map(|t| t["name"].as_str())
        .collect();
    assert_eq!(templates, ["pick-and-place", "stamp"]);
    assert_eq!(
        ws["templates"][0]["params"][0],
        json!({"name": "object", "kind": "object", "help": "the object to move"})
    );
    assert_eq!(
        ws["strategies"],
        json!(["paper", "memory", "oracle", "verified-oracle"])
    );
    for name in ["paper", "memory", "oracle", "verified-oracle"] {
        assert!(
            ws["strategy_about"][name]
                .as_str()
                .is_some_and(|a| a.len() > 20),
            "{name}: {}",
            ws["strategy_about"]
        );
    }
}

#[tokio::test]
async fn a_model_is_read_as_a_checked_document() {
    let f = Fixture::new();
    let (status, doc) = f.get("/api/files/palletizing.xml").await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["path"], "palletizing.xml");
    assert_eq!(doc["valid"], true);
    assert_eq!(doc["text"], example("palletizing.xml"));
    assert_eq!(doc["model"]["name"], "palletizing");
    assert_eq!(doc["model"]["objects"][0]["type"], "bottle");
    let goal = doc["model"]["goal"].as_array().expect("goal");
    assert!(
        goal.iter()
            .any(|g| g["stack"].as_array().is_some_and(|s| s.len() == 2)),
        "lids on bottles: {goal:?}"
    );
    let first_op = doc["model"]["operations"][0]["id"].as_str().expect("an op");
    let pre = &doc["conditions"][first_op]["pre"];
    assert!(pre[0].as_str().is_some_and(|c| c.contains(" at ")), "{pre}");

    let (status, sub) = f.get("/api/files/sub/stamping.xml").await;
    assert_eq!(status, StatusCode::OK, "{sub}");
    assert_eq!(sub["path"], "sub/stamping.xml");
}

#[tokio::test]
async fn a_scenario_is_read_and_checked_as_the_simulator_reads_it() {
    let f = Fixture::new();
    let (status, doc) = f.get("/api/files/team.toml").await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(
        (doc["valid"].clone(), doc["model"].clone()),
        (json!(true), json!(null))
    );
    std::fs::write(f.root().join("bad.toml"), "seed = 1\nbogus = 2\n").expect("write");
    let (_, bad) = f.get("/api/files/bad.toml").await;
    assert_eq!(bad["valid"], false);
    assert_eq!(bad["diagnostics"][0]["code"], "scenario");
    assert_eq!(bad["diagnostics"][0]["line"], 2, "{bad}");
}

/// Regression: `cells/virtual.toml` was listed as a scenario, offered in the simulation
/// form, and picking it gave a bare TOML error about the key `name`.
#[tokio::test]
async fn a_cell_file_is_listed_as_a_cell_not_as_a_scenario() {
    let f = Fixture::new();
    std::fs::create_dir(f.root().join("cells")).expect("mkdir");
    std::fs::write(
        f.root().join("cells/virtual.toml"),
        include_str!("../../../examples/cells/virtual.toml"),
    )
    .expect("write");
    let (_, ws) = f.get("/api/workspace").await;
    let listed = listed(&ws);
    let tomls: Vec<_> = listed
        .iter()
        .filter(|(p, _)| p.ends_with(".toml"))
        .collect();
    assert_eq!(
        tomls,
        [&("cells/virtual.toml", "cell"), &("team.toml", "scenario")]
    );
    let (status, doc) = f.get("/api/files/cells/virtual.toml").await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["valid"], false);
    let message = doc["diagnostics"][0]["message"].as_str().unwrap_or("");
    assert!(
        message.contains("this is a cell file for `flexteam run --cell`"),
        "{doc}"
    );
    assert_eq!(doc["diagnostics"][0]["line"], 10, "{doc}");
}

#[tokio::test]
async fn missing_files_and_other_kinds_of_file_are_refused() {
    let f = Fixture::new();
    assert_error(
        &f.get("/api/files/nope.xml").await,
        StatusCode::NOT_FOUND,
        "not_found",
    );
    assert_error(
        &f.get("/api/files/notes.txt").await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.get("/api/files/sub").await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    std::fs::write(f.root().join("latin1.xml"), b"<task name=\"\xe9\"/>").expect("write");
    let e = f.get("/api/files/latin1.xml").await;
    assert_error(&e, StatusCode::BAD_REQUEST, "bad_request");
    assert!(
        e.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("UTF-8"))
    );
}

#[tokio::test]
async fn path_traversal_is_refused_however_it_is_spelt() {
    let f = Fixture::new();
    // A file just outside the workspace, so that a hole would show.
    std::fs::write(f.dir.path().join("secret.xml"), example("stamping.xml")).expect("write");
    for uri in [
        "/api/files/../secret.xml",
        "/api/files/%2e%2e/secret.xml",
        "/api/files/%2E%2E%2Fsecret.xml",
        "/api/files/sub/../../secret.xml",
        "/api/files/sub%2F..%2F..%2Fsecret.xml",
        "/api/files//etc/passwd.xml",
        "/api/files/%2Fetc%2Fpasswd.xml",
        "/api/files/..%5Csecret.xml",
        "/api/files/C:%5Csecret.xml",
    ] {
        let got = f.get(uri).await;
        assert_error(&got, StatusCode::FORBIDDEN, "outside_workspace");
        let put = f.put(uri, json!({"text": example("stamping.xml")})).await;
        assert_error(&put, StatusCode::FORBIDDEN, "outside_workspace");
    }
    for path in ["../new.xml", "/tmp/new.xml", "sub/../../new.xml"] {
        let got = f.post("/api/files", json!({"path": path})).await;
        assert_error(&got, StatusCode::FORBIDDEN, "outside_workspace");
    }
    assert!(!f.dir.path().join("new.xml").exists());
    assert_eq!(
        std::fs::read_to_string(f.dir.path().join("secret.xml")).expect("read"),
        example("stamping.xml"),
        "the file outside was not touched"
    );
}

#[cfg(unix)]
#[tokio::test]
async fn symlinks_out_of_the_workspace_are_refused_and_links_inside_work() {
    let f = Fixture::new();
    let outside = f.dir.path().join("outside");
    std::fs::create_dir_all(&outside).expect("mkdir");
    std::fs::write(outside.join("secret.xml"), example("stamping.xml")).expect("write");
    std::os::unix::fs::symlink(outside.join("secret.xml"), f.root().join("link.xml"))
        .expect("link");
    std::os::unix::fs::symlink(&outside, f.root().join("out")).expect("link");
    std::os::unix::fs::symlink(
        f.root().join("palletizing.xml"),
        f.root().join("inside.xml"),
    )
    .expect("link");

    assert_error(
        &f.get("/api/files/link.xml").await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );
    assert_error(
        &f.get("/api/files/out/secret.xml").await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );
    let text = json!({"text": example("palletizing.xml")});
    assert_error(
        &f.put("/api/files/link.xml", text.clone()).await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );
    assert_error(
        &f.put("/api/files/out/new.xml", text.clone()).await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );
    assert_error(
        &f.post("/api/files", json!({"path": "out/new.xml"})).await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );
    assert!(!outside.join("new.xml").exists());
    assert_eq!(
        std::fs::read_to_string(outside.join("secret.xml")).expect("read"),
        example("stamping.xml")
    );

    // The listing shows neither the link out nor the linked folder's files.
    let (_, ws) = f.get("/api/workspace").await;
    let paths: Vec<&str> = ws["files"]
        .as_array()
        .expect("files")
        .iter()
        .filter_map(|f| f["path"].as_str())
        .collect();
    assert!(
        !paths.contains(&"link.xml") && !paths.iter().any(|p| p.starts_with("out/")),
        "{paths:?}"
    );
    assert!(paths.contains(&"inside.xml"), "{paths:?}");

    // A link inside the workspace is followed, and saving through it keeps the link.
    let (status, doc) = f.get("/api/files/inside.xml").await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    let edited = example("palletizing.xml").replace("palletizing", "palletizing-2");
    let (status, saved) = f
        .put("/api/files/inside.xml", json!({"text": edited}))
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    assert!(
        std::fs::symlink_metadata(f.root().join("inside.xml"))
            .expect("meta")
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(f.root().join("palletizing.xml")).expect("read"),
        edited
    );
    // Regression: the answer named the backup after the link (`inside.xml.bak`), but it
    // is written beside the file the link names.
    assert_eq!(saved["backup"], "palletizing.xml.bak", "{saved}");
    assert!(f.root().join("palletizing.xml.bak").is_file());

    // Regression: a read-only file was replaced by the save's rename.
    use std::os::unix::fs::PermissionsExt;
    let ro = f.root().join("palletizing.xml");
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    let got = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": example("palletizing.xml")}),
        )
        .await;
    assert_error(&got, StatusCode::CONFLICT, "conflict");
    assert_eq!(std::fs::read_to_string(&ro).expect("read"), edited);
}

#[tokio::test]
async fn new_models_are_created_once_from_a_starter() {
    let f = Fixture::new();
    let (status, doc) = f
        .post(
            "/api/files",
            json!({"path": "mine/first.xml", "from": "empty"}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["path"], "mine/first.xml");
    assert_eq!(doc["model"]["name"], "first");
    assert_eq!(
        doc["model"]["robots"][0],
        json!({"id": "robot-1", "x": 0.0, "y": 0.0, "reach": 0.85})
    );
    assert!(
        doc["diagnostics"]
            .as_array()
            .is_some_and(|d| d.iter().all(|d| d["severity"] != "error")),
        "{doc}"
    );
    let on_disk = std::fs::read_to_string(f.root().join("mine/first.xml")).expect("created");
    assert_eq!(doc["text"], on_disk);
    // The whole document of the skeleton: the shape every view of the web app reads.
    insta::assert_json_snapshot!("empty_model_document", doc);

    assert_error(
        &f.post("/api/files", json!({"path": "mine/first.xml"}))
            .await,
        StatusCode::CONFLICT,
        "conflict",
    );
    let (status, pal) = f
        .post(
            "/api/files",
            json!({"path": "p2.xml", "from": "palletizing"}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{pal}");
    assert_eq!(
        (pal["valid"].clone(), pal["text"].clone()),
        (json!(true), json!(example("palletizing.xml")))
    );
    let (status, default) = f.post("/api/files", json!({"path": "d.xml"})).await;
    assert_eq!(status, StatusCode::OK, "{default}");
    assert_eq!(default["model"]["name"], "d");
    assert_error(
        &f.post("/api/files", json!({"path": "s.toml"})).await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.post("/api/files", json!({"path": "x.xml", "from": "bogus"}))
            .await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.post("/api/files", json!({"nope": 1})).await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    // Regression: a name the file system refuses was a server error (500).
    let long = format!("{}.xml", "n".repeat(300));
    let got = f.post("/api/files", json!({ "path": long })).await;
    assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    assert!(
        got.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("choose a shorter one")),
        "{}",
        got.1
    );
}

#[tokio::test]
async fn saving_keeps_the_previous_version_as_one_backup() {
    let f = Fixture::new();
    let v1 = example("palletizing.xml");
    let v2 = v1.replace("<task name=\"palletizing\"", "<task name=\"v2\"");
    let v3 = v1.replace("<task name=\"palletizing\"", "<task name=\"v3\"");
    assert_ne!(v1, v2);

    let (status, saved) = f
        .put("/api/files/palletizing.xml", json!({"text": v2}))
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    assert_eq!(saved["path"], "palletizing.xml");
    assert_eq!(saved["backup"], "palletizing.xml.bak");
    assert_eq!(saved["document"]["model"]["name"], "v2");
    let read = |name: &str| std::fs::read_to_string(f.root().join(name)).expect("read");
    assert_eq!(read("palletizing.xml"), v2);
    assert_eq!(read("palletizing.xml.bak"), v1);

    f.put("/api/files/palletizing.xml", json!({"text": v3}))
        .await;
    assert_eq!(
        (read("palletizing.xml"), read("palletizing.xml.bak")),
        (v3.clone(), v2.clone())
    );
    // Saving the same text again must not overwrite the backup with the current version.
    let (_, again) = f
        .put("/api/files/palletizing.xml", json!({"text": v3}))
        .await;
    assert_eq!(again["backup"], "palletizing.xml.bak");
    assert_eq!(read("palletizing.xml.bak"), v2);

    // No temporary file is left behind, and the backup is not listed as a model.
    let names: Vec<String> = std::fs::read_dir(f.root())
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.iter().any(|n| n.ends_with(".tmp")), "{names:?}");
    let (_, ws) = f.get("/api/workspace").await;
    assert!(
        !ws["files"]
            .as_array()
            .expect("files")
            .iter()
            .any(|f| f["path"] == "palletizing.xml.bak")
    );

    // A new file has no backup.
    let (_, fresh) = f.put("/api/files/fresh.xml", json!({"text": v1})).await;
    assert_eq!(fresh["backup"], json!(null));
    assert_eq!(read("fresh.xml"), v1);
}

#[tokio::test]
async fn an_invalid_model_is_saved_only_when_asked_to() {
    let f = Fixture::new();
    let before = example("palletizing.xml");
    let broken = before.replacen("template=\"pick-and-place\"", "template=\"nope\"", 1);
    let refused = f
        .put("/api/files/palletizing.xml", json!({"text": broken}))
        .await;
    assert_error(&refused, StatusCode::UNPROCESSABLE_ENTITY, "invalid_model");
    assert_eq!(
        std::fs::read_to_string(f.root().join("palletizing.xml")).expect("read"),
        before
    );
    assert!(!f.root().join("palletizing.xml.bak").exists());

    let (status, saved) = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": broken, "allow_invalid": true}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    assert_eq!(saved["document"]["valid"], false);
    assert_eq!(
        std::fs::read_to_string(f.root().join("palletizing.xml")).expect("read"),
        broken
    );
    assert_eq!(
        std::fs::read_to_string(f.root().join("palletizing.xml.bak")).expect("read"),
        before
    );
}

#[tokio::test]
async fn a_byte_order_mark_is_hidden_from_the_editor_and_kept_on_save() {
    let f = Fixture::new();
    let text = example("stamping.xml");
    let mut bytes = b"\xef\xbb\xbf".to_vec();
    bytes.extend_from_slice(text.as_bytes());
    std::fs::write(f.root().join("bom.xml"), &bytes).expect("write");
    let (_, doc) = f.get("/api/files/bom.xml").await;
    assert_eq!(doc["text"], text);
    let edited = text.replacen("<task name=\"", "<task name=\"x", 1);
    f.put("/api/files/bom.xml", json!({"text": edited})).await;
    let on_disk = std::fs::read(f.root().join("bom.xml")).expect("read");
    assert!(on_disk.starts_with(b"\xef\xbb\xbf"));
    assert_eq!(&on_disk[3..], edited.as_bytes());
}

#[tokio::test]
async fn files_over_the_size_limit_are_refused() {
    let f = Fixture::new();
    let big = "x".repeat(flexteam_studio::MAX_BODY_BYTES + 10);
    std::fs::write(f.root().join("big.xml"), &big).expect("write");
    assert_error(
        &f.get("/api/files/big.xml").await,
        StatusCode::PAYLOAD_TOO_LARGE,
        "too_large",
    );
    let body = json!({ "text": big });
    assert_error(
        &f.put("/api/files/other.xml", body).await,
        StatusCode::PAYLOAD_TOO_LARGE,
        "too_large",
    );
    assert!(!f.root().join("other.xml").exists());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_saves_leave_one_version_and_the_one_before_it() {
    let f = Fixture::new();
    let base = example("palletizing.xml");
    let texts: Vec<String> = (0..8)
        .map(|i| {
            base.replace(
                "<task name=\"palletizing\"",
                &format!("<task name=\"v{i}\""),
            )
        })
        .collect();
    let mut tasks = Vec::new();
    for t in &texts {
        let app = f.app.clone();
        let body = json!({ "text": t });
        tasks.push(tokio::spawn(async move {
            common::send(
                &app,
                common::request("PUT", "/api/files/palletizing.xml", Some(body)),
            )
            .await
        }));
    }
    for t in tasks {
        assert_eq!(t.await.expect("joined").0, StatusCode::OK);
    }
    let file = std::fs::read_to_string(f.root().join("palletizing.xml")).expect("read");
    let bak = std::fs::read_to_string(f.root().join("palletizing.xml.bak")).expect("read");
    assert!(texts.contains(&file), "the file is one whole version");
    assert!(
        texts.contains(&bak) || bak == base,
        "the backup is one whole version"
    );
    assert_ne!(file, bak, "the backup is the version before the last save");
}

/// Regression: a save replaced whatever was on disk, so a second tab's save, or an edit
/// made in another program, was lost without a word (the studio said "Saved").
#[tokio::test]
async fn a_save_from_a_version_no_longer_on_disk_is_refused_and_the_file_kept() {
    let f = Fixture::new();
    let read = || std::fs::read_to_string(f.root().join("palletizing.xml")).expect("read");
    let (status, opened) = f.get("/api/files/palletizing.xml").await;
    assert_eq!(status, StatusCode::OK, "{opened}");
    let base = opened["version"].as_str().expect("a version").to_string();
    let mine = read().replace("<task name=\"palletizing\"", "<task name=\"mine\"");

    // Another program adds a comment after the file was opened.
    let theirs = read().replacen("<operations>", "<operations>\n<!-- theirs -->", 1);
    std::fs::write(f.root().join("palletizing.xml"), &theirs).expect("write");
    let refused = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": mine, "base_version": base}),
        )
        .await;
    assert_error(&refused, StatusCode::CONFLICT, "changed_on_disk");
    let message = refused.1["error"]["message"].as_str().unwrap_or("");
    assert!(
        message.contains("`palletizing.xml` was changed on disk since you opened it"),
        "{message}"
    );
    assert_eq!(read(), theirs, "the other program's edit is kept");
    assert!(!f.root().join("palletizing.xml.bak").exists());

    // What the editor asks when it is looked at again: the version alone, unchecked.
    let (status, now) = f.get("/api/versions/palletizing.xml").await;
    assert_eq!(status, StatusCode::OK, "{now}");
    assert_eq!(now["path"], "palletizing.xml");
    assert_ne!(now["version"].as_str(), Some(base.as_str()));
    assert_error(
        &f.get("/api/versions/missing.xml").await,
        StatusCode::NOT_FOUND,
        "not_found",
    );
    assert_error(
        &f.get("/api/versions/../outside.xml").await,
        StatusCode::FORBIDDEN,
        "outside_workspace",
    );

    // Opened again, the same edit saves; the answer's version is the next base.
    let (_, reopened) = f.get("/api/files/palletizing.xml").await;
    assert_eq!(reopened["version"], now["version"]);
    let (status, saved) = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": mine, "base_version": reopened["version"]}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    assert_eq!(read(), mine);
    let next = saved["document"]["version"].clone();
    assert_ne!(next, reopened["version"]);
    let again = mine.replace("name=\"mine\"", "name=\"mine-2\"");
    let (status, saved) = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": again, "base_version": next}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");

    // Two tabs from one version: the first save lands, the second is told.
    let tab_b = again.replace("name=\"mine-2\"", "name=\"tab-b\"");
    let refused = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": tab_b, "base_version": next}),
        )
        .await;
    assert_error(&refused, StatusCode::CONFLICT, "changed_on_disk");
    assert_eq!(read(), again);

    // Without a base the text replaces the file, as before (scripts, the overwrite choice).
    let (status, _) = f
        .put("/api/files/palletizing.xml", json!({"text": tab_b}))
        .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(read(), tab_b);

    // A file deleted since it was opened is written again: nothing on disk is lost.
    std::fs::remove_file(f.root().join("palletizing.xml")).expect("remove");
    let (status, _) = f
        .put(
            "/api/files/palletizing.xml",
            json!({"text": mine, "base_version": next}),
        )
        .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(read(), mine);
}

#[tokio::test]
async fn the_version_is_of_the_text_so_a_byte_order_mark_or_a_rewrite_of_the_same_text_is_no_change()
 {
    let f = Fixture::new();
    let text = example("stamping.xml");
    std::fs::write(f.root().join("bom.xml"), format!("\u{feff}{text}")).expect("write");
    let (_, opened) = f.get("/api/files/bom.xml").await;
    let base = opened["version"].clone();
    assert!(base.is_string(), "{opened}");
    // Written again with the same bytes, by an editor that saves on focus loss.
    std::fs::write(f.root().join("bom.xml"), format!("\u{feff}{text}")).expect("write");
    let edited = text.replacen("<operations>", "<operations>\n<!-- mine -->", 1);
    let (status, saved) = f
        .put(
            "/api/files/bom.xml",
            json!({"text": edited, "base_version": base}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    let (_, reopened) = f.get("/api/files/bom.xml").await;
    assert_eq!(reopened["version"], saved["document"]["version"]);
}
