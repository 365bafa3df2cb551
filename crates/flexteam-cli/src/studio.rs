//! `flexteam studio`: serve the studio (editor, simulation viewer, live monitor) for a workspace folder, and the server part `simulate --realtime --monitor` shares.
//!
//! Without an argument the workspace is a per-user folder holding the bundled examples
//! (`$XDG_DATA_HOME/flexteam/workspace`, else `~/.local/share/flexteam/workspace`, on
//! Windows `%APPDATA%\flexteam\workspace`): each example is copied there only if absent,
//! so the user's edits are never overwritten, and the repository's own `examples/` (test
//! fixtures) are never edited by the studio.

use crate::{files, stderr, stdout};
use anyhow::{Context, Result, bail};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct StudioArgs {
    /// A workspace folder, or a model file (its folder becomes the workspace and the file is opened). Default: a folder of your own holding the bundled examples.
    path: Option<PathBuf>,
    /// Address to listen on; port 0 picks a free one. Any address other than loopback needs --token.
    #[arg(long, default_value = "127.0.0.1:7878", value_name = "ADDR")]
    bind: String,
    /// Every request must carry this token (`Authorization: Bearer`, or `?token=` in the printed URL).
    #[arg(long, value_name = "TOKEN")]
    token: Option<String>,
    /// Open the printed URL in the default browser.
    #[arg(long)]
    open_browser: bool,
    /// The run journal whose runs the Runs page lists and replays (only read, never created); default: $XDG_DATA_HOME/flexteam/runs.sqlite, where `flexteam run` writes.
    #[arg(long, value_name = "FILE")]
    journal: Option<PathBuf>,
}

/// The examples shipped inside the binary, so an installed `flexteam` needs no checkout.
const EXAMPLES: &[(&str, &str)] = &[
    (
        "palletizing.xml",
        include_str!("../../../examples/palletizing.xml"),
    ),
    (
        "palletizing.conditions.xml",
        include_str!("../../../examples/palletizing.conditions.xml"),
    ),
    (
        "stamping.xml",
        include_str!("../../../examples/stamping.xml"),
    ),
    (
        "stamping.conditions.xml",
        include_str!("../../../examples/stamping.conditions.xml"),
    ),
    (
        "assembly.xml",
        include_str!("../../../examples/assembly.xml"),
    ),
    (
        "assembly.conditions.xml",
        include_str!("../../../examples/assembly.conditions.xml"),
    ),
];

/// The model the default workspace opens.
const DEFAULT_FILE: &str = "palletizing.xml";

pub fn run(args: StudioArgs) -> Result<u8> {
    let addr = parse_bind("--bind", &args.bind)?;
    let token = args.token.filter(|t| !t.is_empty());
    check_bind(
        addr,
        token.as_deref(),
        "--bind",
        "read and change your files",
    )?;
    let (dir, file) = match &args.path {
        None => {
            let dir = default_workspace()?;
            seed_examples(&dir)?;
            (dir, Some(DEFAULT_FILE.to_string()))
        }
        Some(p) if p.is_dir() => (p.clone(), None),
        Some(p) if p.is_file() => {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            if !(name.ends_with(".xml") || name.ends_with(".toml")) {
                bail!(
                    "{} is neither a task model (.xml) nor a scenario (.toml)",
                    p.display()
                );
            }
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            (dir, Some(name))
        }
        Some(p) => bail!(
            "{} does not exist: give a folder or a model file",
            p.display()
        ),
    };
    let workspace = flexteam_studio::Workspace::open(&dir)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("cannot serve {}", dir.display()))?;
    let root = workspace.root().to_path_buf();
    // Without a data folder there is no default journal; the studio still edits files.
    let journal = match args.journal {
        Some(p) => {
            // Named on purpose, so checked now: a file that is not a journal gave every
            // look at the past runs a server error instead of one message at the start.
            flexteam_studio::runs::check_journal(&p)
                .with_context(|| format!("--journal {}: not a run journal to show", p.display()))?;
            Some(p)
        }
        None => data_dir().ok().map(|d| d.join("runs.sqlite")),
    };
    let state = match &journal {
        Some(j) => {
            flexteam_studio::AppState::with_journal(Some(workspace), token.clone(), j.clone())
        }
        None => flexteam_studio::AppState::new(Some(workspace), token.clone()),
    };
    runtime()?.block_on(async move {
        let server = Server::bind(addr, state, "--bind").await?;
        let url = page_url(server.addr, token.as_deref(), file.as_deref(), None);
        stdout(&format!("flexteam studio: {url}\n"))?;
        // A journal that is not there yet lists no runs: say so, as a mistyped path looks
        // the same.
        let runs = journal
            .as_ref()
            .map(|j| {
                let missing = if j.exists() {
                    ""
                } else {
                    " (no such file yet: the Runs page stays empty until `flexteam run` writes it)"
                };
                format!(" and the runs of {}{missing}", j.display())
            })
            .unwrap_or_default();
        stderr(&format!(
            "serving the workspace {}{runs}; press Ctrl-C to stop\n",
            root.display()
        ));
        warn_if_placeholder();
        if args.open_browser {
            open_browser(&url);
        }
        server.until_ctrl_c().await
    })?;
    Ok(0)
}

/// `127.0.0.1:7878`, `[::1]:7878` or `localhost:7878`, given as `flag` (named in the error).
pub fn parse_bind(flag: &str, text: &str) -> Result<SocketAddr> {
    if let Ok(a) = text.parse::<SocketAddr>() {
        return Ok(a);
    }
    if let Some(port) = text.strip_prefix("localhost:")
        && let Ok(port) = port.parse::<u16>()
    {
        return Ok(SocketAddr::from(([127, 0, 0, 1], port)));
    }
    bail!(
        "{flag} {text}: give an address and a port, such as 127.0.0.1:7878 (port 0 picks a free one)"
    )
}

/// The shortest token accepted when the studio is served beyond loopback.
const MIN_TOKEN_CHARS: usize = 16;

/// Loopback is the default; serving other machines is allowed only with a token. `flag` is
/// the option that gave `addr`; `exposes` what others could do there without a token.
pub fn check_bind(addr: SocketAddr, token: Option<&str>, flag: &str, exposes: &str) -> Result<()> {
    if addr.ip().is_loopback() {
        return Ok(());
    }
    if let Some(t) = token {
        // Other machines may guess: a one-letter token was accepted.
        if t.chars().count() < MIN_TOKEN_CHARS {
            bail!(
                "a --token that other machines must present needs at least {MIN_TOKEN_CHARS} characters; `openssl rand -hex 16` makes one"
            );
        }
        return Ok(());
    }
    bail!(
        "refusing to serve on {addr} without --token: other machines could {exposes}. \
         Give --token SECRET (every request must then carry it), or give {flag} 127.0.0.1:PORT"
    )
}

/// The page to open: the real port, the file to open, the token and, for a live run, its view.
pub fn page_url(
    addr: SocketAddr,
    token: Option<&str>,
    file: Option<&str>,
    live_run: Option<&str>,
) -> String {
    let mut query = Vec::new();
    if let Some(f) = file {
        query.push(format!("file={}", encode(f)));
    }
    if let Some(t) = token {
        query.push(format!("token={}", encode(t)));
    }
    let mut url = format!("http://{addr}/");
    if !query.is_empty() {
        url.push('?');
        url.push_str(&query.join("&"));
    }
    if let Some(run) = live_run {
        url.push_str(&format!("#/live?run={}", encode(run)));
    }
    url
}

/// Percent-encodes everything but unreserved characters and `/` (file paths stay readable).
fn encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

pub fn runtime() -> Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("cannot start the server's runtime")
}

/// A bound listener with the studio's router running on it.
pub struct Server {
    pub addr: SocketAddr,
    task: tokio::task::JoinHandle<std::io::Result<()>>,
}

impl Server {
    /// Serves on `addr`, which the option `flag` gave (named in the message of a port in use).
    pub async fn bind(
        addr: SocketAddr,
        state: flexteam_studio::AppState,
        flag: &str,
    ) -> Result<Server> {
        let listener = tokio::net::TcpListener::bind(addr).await.with_context(|| {
            format!("cannot listen on {addr} (is another studio or monitor running there? {flag} 127.0.0.1:0 picks a free port)")
        })?;
        let addr = listener.local_addr()?;
        let app = flexteam_studio::app(state);
        let task = tokio::spawn(async move { axum::serve(listener, app).await });
        Ok(Server { addr, task })
    }

    /// Serves until Ctrl-C (or until the server fails).
    pub async fn until_ctrl_c(self) -> Result<()> {
        tokio::select! {
            r = tokio::signal::ctrl_c() => {
                r.context("cannot wait for Ctrl-C")?;
                stderr("stopped\n");
                Ok(())
            }
            r = self.task => match r {
                Ok(Ok(())) => Ok(()),
                Ok(Err(e)) => Err(e).context("the server stopped"),
                Err(e) => Err(e).context("the server failed"),
            },
        }
    }
}

pub fn warn_if_placeholder() {
    if !flexteam_studio::web_app_built() {
        stderr(
            "warning: this binary was built without the web app (no node/npm, or its build failed); \
             the page shows how to build it. The API works.\n",
        );
    }
}

fn open_browser(url: &str) {
    let (program, args): (&str, Vec<&str>) = if cfg!(target_os = "macos") {
        ("open", vec![url])
    } else if cfg!(windows) {
        ("cmd", vec!["/C", "start", "", url])
    } else {
        ("xdg-open", vec![url])
    };
    if let Err(e) = std::process::Command::new(program)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        stderr(&format!(
            "warning: could not open a browser ({program}: {e}); open the URL yourself\n"
        ));
    }
}

/// The per-user data folder, `$XDG_DATA_HOME/flexteam` (else `~/.local/share/flexteam`):
/// the studio's workspace and the run journal live there.
pub(crate) fn data_dir() -> Result<PathBuf> {
    let env = |k: &str| {
        std::env::var_os(k)
            .map(PathBuf::from)
            .filter(|p| p.is_absolute())
    };
    let base = if let Some(x) = env("XDG_DATA_HOME") {
        x
    } else if cfg!(windows) && env("APPDATA").is_some() {
        env("APPDATA").unwrap_or_default()
    } else if let Some(home) = env("HOME") {
        home.join(".local/share")
    } else {
        bail!(
            "cannot find a folder for your data (neither XDG_DATA_HOME nor HOME is set); give one explicitly (flexteam studio DIR, flexteam run --journal FILE)"
        );
    };
    Ok(base.join("flexteam"))
}

/// The per-user workspace folder (created if missing).
fn default_workspace() -> Result<PathBuf> {
    let dir = data_dir()?.join("workspace");
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the workspace {}", dir.display()))?;
    Ok(dir)
}

/// Copies each bundled example that is not there yet; an existing file, edited or not, is left alone.
fn seed_examples(dir: &Path) -> Result<()> {
    for (name, text) in EXAMPLES {
        let path = dir.join(name);
        if std::fs::symlink_metadata(&path).is_err() {
            files::write_atomic(&path, text.as_bytes())?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_of_the_repository_is_bundled() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .expect("examples")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".xml"))
            .collect();
        on_disk.sort();
        let mut bundled: Vec<String> = EXAMPLES.iter().map(|(n, _)| n.to_string()).collect();
        bundled.sort();
        assert_eq!(bundled, on_disk, "add new examples to EXAMPLES");
    }

    #[test]
    fn only_loopback_may_be_served_without_a_token() {
        let ok = |a: &str, t: Option<&str>| {
            check_bind(parse_bind("--bind", a).expect("addr"), t, "--bind", "read").is_ok()
        };
        assert!(ok("127.0.0.1:7878", None));
        assert!(ok("[::1]:0", None));
        assert!(ok("localhost:7878", None));
        assert!(!ok("0.0.0.0:7878", None));
        assert!(!ok("192.168.1.5:80", None));
        assert!(!ok("[::]:7878", None));
        assert!(!ok("0.0.0.0:7878", Some("t")));
        assert!(ok("0.0.0.0:7878", Some("0123456789abcdef")));
        assert!(ok("127.0.0.1:7878", Some("t")));
        assert!(parse_bind("--bind", "7878").is_err());
        assert!(parse_bind("--bind", "example.com:80").is_err());
    }

    #[test]
    fn urls_carry_the_file_the_token_and_the_live_view() {
        let a: SocketAddr = "127.0.0.1:5000".parse().expect("addr");
        assert_eq!(page_url(a, None, None, None), "http://127.0.0.1:5000/");
        assert_eq!(
            page_url(a, Some("a b"), Some("sub/x y.xml"), None),
            "http://127.0.0.1:5000/?file=sub/x%20y.xml&token=a%20b"
        );
        assert_eq!(
            page_url(a, None, None, Some("run-1")),
            "http://127.0.0.1:5000/#/live?run=run-1"
        );
    }
}
