//! Builds the studio's web app (`web/`, Vite) when its sources changed, and tells `src/assets.rs` which folder to embed.
//!
//! - `npm ci` runs only when `web/node_modules` is missing or `web/package-lock.json` is
//!   newer than npm's own record of the last install (`node_modules/.package-lock.json`).
//! - `npm run build` runs only when `web/dist/index.html` is missing or older than a
//!   source (`web/src`, `web/public`, `web/index.html`, the package and config files).
//! - Cargo reruns this script only when one of those sources changes (never on `dist` or
//!   `node_modules`, which this script writes itself), so `cargo test` does not rebuild the
//!   web app needlessly.
//! - Without node and npm, or when the build fails, a one-page placeholder is embedded that
//!   says what happened and the command to build it, and cargo prints a warning; with
//!   `FLEXTEAM_REQUIRE_WEB=1` (CI, releases) that is an error instead.
//!   `FLEXTEAM_SKIP_WEB_BUILD=1` embeds what `web/dist` holds (or the placeholder) without
//!   running npm. While the placeholder is embedded, this script runs at every build, so
//!   that installing node or building `web/` by hand is picked up.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=FLEXTEAM_SKIP_WEB_BUILD");
    println!("cargo:rerun-if-env-changed=FLEXTEAM_REQUIRE_WEB");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let web = manifest.join("../../web");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    let require = std::env::var_os("FLEXTEAM_REQUIRE_WEB").is_some_and(|v| v != "0");
    let skip = std::env::var_os("FLEXTEAM_SKIP_WEB_BUILD").is_some_and(|v| v != "0");

    let inputs = watch(&web);
    let dist = web.join("dist");
    let outcome = if !web.join("package.json").is_file() {
        Err(format!(
            "there is no web app to build yet ({} has no package.json)",
            web.display()
        ))
    } else if skip {
        if dist.join("index.html").is_file() {
            Ok(())
        } else {
            Err("FLEXTEAM_SKIP_WEB_BUILD is set and web/dist has not been built".to_string())
        }
    } else {
        build(&web, &inputs)
    };
    let folder = match outcome {
        Ok(()) => {
            println!("cargo:rustc-env=FLEXTEAM_WEB_BUILT=1");
            dist
        }
        Err(why) => {
            if require {
                panic!(
                    "the studio's web app is required (FLEXTEAM_REQUIRE_WEB) but {why}; build it with `cd web && npm ci && npm run build`"
                );
            }
            println!("cargo:warning=flexteam studio: {why}");
            println!(
                "cargo:warning=flexteam studio: embedding a placeholder page; build the web app with `cd web && npm ci && npm run build`, then build again"
            );
            println!("cargo:rustc-env=FLEXTEAM_WEB_BUILT=0");
            // Until the app is built, look again at every build: a missing file counts as
            // changed, so the web app built by hand (or node installed) is picked up.
            println!(
                "cargo:rerun-if-changed={}",
                web.join("dist/index.html").display()
            );
            placeholder(&out, &why)
        }
    };
    let folder = folder.canonicalize().unwrap_or(folder);
    println!("cargo:rustc-env=FLEXTEAM_WEB_DIST={}", folder.display());
}

/// The sources the build depends on, each announced to cargo. Only files and folders the
/// build reads: outputs (`dist`, `*.tsbuildinfo`) and `node_modules` would make cargo
/// rerun this script after every build.
fn watch(web: &Path) -> Vec<PathBuf> {
    let mut inputs = Vec::new();
    if !web.is_dir() {
        // Nothing to watch yet: the folder appearing is noticed through the build script's
        // own folder only, so say how to pick it up.
        return inputs;
    }
    for dir in ["src", "public"] {
        let p = web.join(dir);
        if p.is_dir() {
            inputs.push(p);
        }
    }
    if let Ok(entries) = std::fs::read_dir(web) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let is_config = name.starts_with("tsconfig") && name.ends_with(".json")
                || name.starts_with("vite.config.")
                || matches!(
                    name.as_str(),
                    "package.json" | "package-lock.json" | "index.html"
                );
            if is_config && entry.path().is_file() {
                inputs.push(entry.path());
            }
        }
    }
    if inputs.is_empty() {
        // A web folder without sources yet: watch the folder itself, so that the first
        // package.json written into it reruns this script.
        inputs.push(web.to_path_buf());
    }
    inputs.sort();
    for p in &inputs {
        println!("cargo:rerun-if-changed={}", p.display());
    }
    inputs
}

fn build(web: &Path, inputs: &[PathBuf]) -> Result<(), String> {
    let index = web.join("dist/index.html");
    let newest = inputs.iter().filter_map(|p| newest_mtime(p)).max();
    let built = mtime(&index);
    let stale = match (built, newest) {
        (Some(b), Some(n)) => n > b,
        (None, _) => true,
        (Some(_), None) => false,
    };
    if !stale {
        return Ok(());
    }
    let npm = npm_program();
    let version = Command::new(npm).arg("--version").output();
    if !version.is_ok_and(|o| o.status.success()) {
        return Err(
            "node and npm are needed to build the web app (web/) and were not found on PATH; install Node.js 20.19 or newer"
                .to_string(),
        );
    }
    let lock = web.join("package-lock.json");
    let installed = web.join("node_modules/.package-lock.json");
    let needs_install = match (mtime(&lock), mtime(&installed)) {
        (_, None) => true,
        (Some(l), Some(i)) => l > i,
        (None, Some(_)) => false,
    };
    if needs_install {
        run(web, npm, &["ci", "--no-audit", "--no-fund"])?;
    }
    run(web, npm, &["run", "build"])?;
    if !index.is_file() {
        return Err("`npm run build` succeeded but wrote no web/dist/index.html".to_string());
    }
    Ok(())
}

fn npm_program() -> &'static str {
    if cfg!(windows) { "npm.cmd" } else { "npm" }
}

fn run(web: &Path, npm: &str, args: &[&str]) -> Result<(), String> {
    let shown = format!("npm {}", args.join(" "));
    let output = Command::new(npm)
        .args(args)
        .current_dir(web)
        .output()
        .map_err(|e| format!("`{shown}` could not be started in web/: {e}"))?;
    if output.status.success() {
        return Ok(());
    }
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    for l in &lines[lines.len().saturating_sub(15)..] {
        println!("cargo:warning=  {l}");
    }
    Err(format!("`{shown}` failed in web/ ({})", output.status))
}

fn mtime(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// The newest modification time of a file, or of anything below a folder.
fn newest_mtime(p: &Path) -> Option<SystemTime> {
    let meta = std::fs::metadata(p).ok()?;
    if !meta.is_dir() {
        return meta.modified().ok();
    }
    let mut newest = meta.modified().ok();
    let mut stack = vec![p.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let Ok(m) = entry.metadata() else { continue };
            if m.is_dir() {
                stack.push(path);
            }
            if let Ok(t) = m.modified() {
                newest = newest.max(Some(t));
            }
        }
    }
    newest
}

/// A page in place of the app, saying why and what to run.
fn placeholder(out: &Path, why: &str) -> PathBuf {
    let dir = out.join("web-placeholder");
    let _ = std::fs::create_dir_all(&dir);
    let why = why
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    let page = format!(
        r#"<!doctype html>
<html lang="en">
<head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>flexteam studio: web app not built</title>
<style>body{{font-family:system-ui,sans-serif;max-width:42rem;margin:3rem auto;padding:0 1rem;line-height:1.5}}code,pre{{background:#f3f3f3;padding:.1rem .3rem}}</style></head>
<body data-testid="web-app-not-built">
<h1>The studio's web app is not built</h1>
<p>This <code>flexteam</code> binary was built without the web app: {why}.</p>
<p>The server and its API work (<a href="/api/openapi.json">/api/openapi.json</a>). To get the editor, install Node.js 20.19 or newer and npm, then run from the repository:</p>
<pre>cd web &amp;&amp; npm ci &amp;&amp; npm run build &amp;&amp; cd .. &amp;&amp; cargo run --release --bin flexteam -- studio</pre>
<p>(<code>cargo build</code> runs these steps itself when <code>npm</code> is on <code>PATH</code>.)</p>
</body>
</html>
"#
    );
    let _ = std::fs::write(dir.join("index.html"), page);
    dir
}
