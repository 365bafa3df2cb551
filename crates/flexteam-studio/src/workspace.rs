//! The workspace folder: the only place the studio reads or writes, and how it keeps every request inside it and every save recoverable.
//!
//! A request names a file by a relative, `/`-separated path. [`Workspace::resolve`] refuses
//! anything that could leave the folder before touching the disk (`..`, `.`, empty
//! segments, absolute paths, backslashes, drive letters, NUL), then canonicalises the
//! deepest existing ancestor and checks it still lies under the canonical root, so a
//! symlink pointing out of the workspace is refused too. Writes go to the canonical target
//! (a symlink inside the workspace keeps being a symlink) through a temporary file in the
//! same folder that is synced and renamed, and the previous version is kept as one `.bak`.
//!
//! What it cannot promise: a process that swaps a folder for a symlink between the check
//! and the write (a local attacker racing the user's own server) is outside the threat
//! model of a tool bound to loopback; docs/studio.md says so.

use crate::ApiError;
use crate::api::{FileEntry, FileKind};
use std::io::{Read, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Larger files are neither read nor listed as editable: the limit of a request body.
pub const MAX_FILE_BYTES: u64 = crate::MAX_BODY_BYTES as u64;
/// The listing stops descending here and after this many entries, so a workspace pointed
/// at a home folder by mistake answers quickly.
const MAX_DEPTH: usize = 6;
const MAX_ENTRIES: usize = 20_000;
/// Folders never listed: build output and dependencies hold no models of the user's.
const SKIPPED_DIRS: &[&str] = &["node_modules", "target", "dist"];

/// A workspace folder, by its canonical path.
#[derive(Debug, Clone)]
pub struct Workspace {
    root: PathBuf,
    /// Saves and creations one at a time: two saves racing would both back up the same
    /// old text, and the first one's text would be in neither the file nor the backup.
    writing: Arc<Mutex<()>>,
}

/// A checked path inside the workspace.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Resolved {
    /// As the request named it, normalised (`/`-separated, no leading slash).
    pub rel: String,
    /// Where reads and writes go: the canonical file when it exists (a symlink inside the
    /// workspace resolved), else the canonical parent joined with the file name.
    pub path: PathBuf,
    pub kind: FileKind,
    pub exists: bool,
}

impl Workspace {
    /// The folder must exist; it is canonicalised once, here.
    pub fn open(root: &Path) -> Result<Workspace, ApiError> {
        let root = root.canonicalize().map_err(|e| {
            ApiError::not_found(format!(
                "the workspace folder {} cannot be opened: {e}",
                root.display()
            ))
        })?;
        if !root.is_dir() {
            return Err(ApiError::bad_request(format!(
                "the workspace {} is not a folder",
                root.display()
            )));
        }
        Ok(Workspace {
            root,
            writing: Arc::new(Mutex::new(())),
        })
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The folder's own name, what the browser is shown instead of a host path.
    pub fn name(&self) -> String {
        self.root
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "workspace".into())
    }

    /// Checks a requested path; see the module comment for what is refused.
    pub fn resolve(&self, requested: &str) -> Result<Resolved, ApiError> {
        let rel = check_relative(requested)?;
        let kind = kind_of(&rel).ok_or_else(|| {
            ApiError::bad_request(format!(
                "`{rel}`: the studio opens task models (`.xml`) and scenarios (`.toml`) only"
            ))
        })?;
        let joined = self.root.join(&rel);
        match std::fs::symlink_metadata(&joined) {
            Ok(_) => {
                let canonical = joined
                    .canonicalize()
                    .map_err(|_| outside(&rel, "it is a link that leads nowhere"))?;
                self.check_inside(&rel, &canonical)?;
                if !canonical.is_file() {
                    return Err(ApiError::bad_request(format!("`{rel}` is not a file")));
                }
                Ok(Resolved {
                    rel,
                    path: canonical,
                    kind,
                    exists: true,
                })
            }
            Err(_) => {
                // A new file: its nearest existing ancestor must be inside; folders below
                // it are created on write, and none of them exists yet to be a symlink.
                let mut ancestor = joined.parent().map(Path::to_path_buf);
                while let Some(a) = &ancestor {
                    if std::fs::symlink_metadata(a).is_ok() {
                        break;
                    }
                    ancestor = a.parent().map(Path::to_path_buf);
                }
                let ancestor = ancestor.unwrap_or_else(|| self.root.clone());
                let canonical = ancestor
                    .canonicalize()
                    .map_err(|_| outside(&rel, "its folder is a link that leads nowhere"))?;
                self.check_inside(&rel, &canonical)?;
                let rest = joined.strip_prefix(&ancestor).unwrap_or(Path::new(""));
                Ok(Resolved {
                    rel,
                    path: canonical.join(rest),
                    kind,
                    exists: false,
                })
            }
        }
    }

    fn check_inside(&self, rel: &str, canonical: &Path) -> Result<(), ApiError> {
        if canonical.starts_with(&self.root) {
            Ok(())
        } else {
            Err(outside(rel, "it leads out of the workspace through a link"))
        }
    }

    /// Models and scenarios under the root, by path; hidden entries, symlinked folders and
    /// build folders are skipped, symlinked files only listed when they resolve inside.
    pub fn list(&self) -> Result<Vec<FileEntry>, ApiError> {
        let mut out = Vec::new();
        let mut stack: Vec<(PathBuf, String, usize)> = vec![(self.root.clone(), String::new(), 0)];
        let mut seen = 0usize;
        while let Some((dir, prefix, depth)) = stack.pop() {
            let entries = std::fs::read_dir(&dir)
                .map_err(|e| ApiError::io(if prefix.is_empty() { "." } else { &prefix }, &e))?;
            for entry in entries.flatten() {
                seen += 1;
                if seen > MAX_ENTRIES {
                    break;
                }
                let name = entry.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') {
                    continue;
                }
                let rel = format!("{prefix}{name}");
                let Ok(ft) = entry.file_type() else { continue };
                if ft.is_dir() {
                    if depth + 1 < MAX_DEPTH && !SKIPPED_DIRS.contains(&name.as_str()) {
                        stack.push((entry.path(), format!("{rel}/"), depth + 1));
                    }
                    continue;
                }
                let Some(kind) = kind_of(&rel) else { continue };
                let Ok(resolved) = self.resolve(&rel) else {
                    continue;
                };
                let Ok(meta) = std::fs::metadata(&resolved.path) else {
                    continue;
                };
                let kind = match kind {
                    FileKind::Scenario if is_cell_file(&resolved.path, meta.len()) => {
                        FileKind::Cell
                    }
                    k => k,
                };
                out.push(FileEntry {
                    path: rel,
                    kind,
                    size: meta.len(),
                    modified_ms: meta
                        .modified()
                        .ok()
                        .and_then(|m| m.duration_since(std::time::UNIX_EPOCH).ok())
                        .map_or(0, |d| d.as_millis() as u64),
                });
            }
        }
        out.sort_by(|a, b| a.path.cmp(&b.path));
        Ok(out)
    }

    /// A file's text: UTF-8, at most [`MAX_FILE_BYTES`], a byte order mark dropped.
    pub fn read(&self, file: &Resolved) -> Result<String, ApiError> {
        if !file.exists {
            return Err(ApiError::not_found(format!(
                "`{}` does not exist",
                file.rel
            )));
        }
        read_text(&file.path, &file.rel)
    }

    /// Creates a file that must not exist yet.
    pub fn create(&self, file: &Resolved, text: &str) -> Result<(), ApiError> {
        if file.exists {
            return Err(ApiError::conflict(format!(
                "`{}` already exists; open it, or choose another name",
                file.rel
            )));
        }
        let _one_at_a_time = self.writing.lock().unwrap_or_else(|p| p.into_inner());
        self.make_parent(file)?;
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&file.path)
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::AlreadyExists => ApiError::conflict(format!(
                    "`{}` already exists; open it, or choose another name",
                    file.rel
                )),
                _ => ApiError::io(&file.rel, &e),
            })?;
        f.write_all(text.as_bytes())
            .and_then(|_| f.sync_all())
            .map_err(|e| ApiError::io(&file.rel, &e))?;
        sync_dir(file.path.parent());
        Ok(())
    }

    /// Replaces (or creates) a file; the previous version, if the text changes, becomes
    /// `<name>.bak`. Returns the backup's workspace path when there is one.
    ///
    /// Order matters for "never lose the previous version": the backup is written (and
    /// synced) before the file is replaced, each step by write-and-rename, so a crash at
    /// any point leaves the old file, or the backup and the old file, or the backup and
    /// the new file. Saving the same text again leaves the backup alone, so it keeps
    /// holding the version before the current one.
    ///
    /// With `base`, the [`version`] of the text the editor started from, a file whose text
    /// is no longer that version is left alone (`changed_on_disk`): looked at under the
    /// same lock as the write, so of two tabs saving at once, the second is told.
    pub fn save(
        &self,
        file: &Resolved,
        text: &str,
        base: Option<&str>,
    ) -> Result<Option<String>, ApiError> {
        let _one_at_a_time = self.writing.lock().unwrap_or_else(|p| p.into_inner());
        let backup_path = with_suffix(&file.path, ".bak");
        // Named where it is: saving through a link backs up beside the file it links to
        // (`sub/assembly.xml.bak`), which the answer called `inlink.xml.bak`.
        let backup_rel = backup_path
            .strip_prefix(&self.root)
            .ok()
            .and_then(|r| r.to_str())
            .map(|r| r.replace('\\', "/"))
            .unwrap_or_else(|| format!("{}.bak", file.rel));
        // Looked at again under the lock: another save may have created it since `resolve`.
        if !file.path.is_file() {
            self.make_parent(file)?;
            write_atomic(&file.path, text.as_bytes()).map_err(|e| ApiError::io(&file.rel, &e))?;
            return Ok(None);
        }
        let old = std::fs::read(&file.path).map_err(|e| ApiError::io(&file.rel, &e))?;
        // Against the bytes the backup is made of, read once. A file that is no longer UTF-8
        // is not the text the editor opened either. (A file deleted since was written above:
        // it is not in the way.)
        if let Some(base) = base
            && decode_text(old.clone()).map_or(true, |on_disk| version(&on_disk) != base)
        {
            return Err(ApiError::new(
                crate::api::ErrorCode::ChangedOnDisk,
                format!(
                    "`{}` was changed on disk since you opened it (by another tab or program); nothing was saved. Reload it to see that version, or save again and choose to overwrite it",
                    file.rel
                ),
            ));
        }
        // Reading dropped a byte order mark; the file keeps it.
        const BOM: &[u8] = b"\xef\xbb\xbf";
        let mut new = if old.starts_with(BOM) {
            BOM.to_vec()
        } else {
            Vec::new()
        };
        new.extend_from_slice(text.as_bytes());
        if new == old {
            return Ok(backup_path.is_file().then_some(backup_rel));
        }
        // Renaming over a read-only file would replace it; the command line refuses too.
        if std::fs::metadata(&file.path).is_ok_and(|m| m.permissions().readonly()) {
            return Err(ApiError::conflict(format!(
                "`{}` is read-only; make it writable to save it",
                file.rel
            )));
        }
        if std::fs::symlink_metadata(&backup_path).is_ok_and(|m| !m.is_file()) {
            return Err(ApiError::conflict(format!(
                "`{backup_rel}` exists and is not a plain file; move it away to save `{}`",
                file.rel
            )));
        }
        write_atomic(&backup_path, &old).map_err(|e| ApiError::io(&backup_rel, &e))?;
        write_atomic(&file.path, &new).map_err(|e| ApiError::io(&file.rel, &e))?;
        Ok(Some(backup_rel))
    }

    fn make_parent(&self, file: &Resolved) -> Result<(), ApiError> {
        if let Some(parent) = file.path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| ApiError::io(&file.rel, &e))?;
            // Re-checked after creation: the folders made are new, but a racing link is not.
            let canonical = parent
                .canonicalize()
                .map_err(|e| ApiError::io(&file.rel, &e))?;
            self.check_inside(&file.rel, &canonical)?;
        }
        Ok(())
    }
}

fn outside(rel: &str, why: &str) -> ApiError {
    ApiError::outside_workspace(format!(
        "`{rel}` is outside the workspace ({why}); the studio only reads and writes files in its workspace folder"
    ))
}

/// The syntactic checks, before any file-system access; returns the normalised path.
pub fn check_relative(requested: &str) -> Result<String, ApiError> {
    let p = requested.trim_start_matches("./");
    if p.is_empty() {
        return Err(ApiError::bad_request("no file path given"));
    }
    if p.contains('\0') {
        return Err(ApiError::bad_request(
            "a file path cannot contain a NUL character",
        ));
    }
    if p.starts_with('/') || p.starts_with('\\') || p.contains('\\') || has_drive(p) {
        return Err(outside(
            requested,
            "paths are relative to the workspace, `/`-separated",
        ));
    }
    for segment in p.split('/') {
        match segment {
            ".." => return Err(outside(requested, "`..` leaves the folder")),
            "" | "." => {
                return Err(ApiError::bad_request(format!(
                    "`{requested}` has an empty or `.` segment; write the path plainly, e.g. `models/task.xml`"
                )));
            }
            // The file list leaves hidden names out: `.hidden/x.xml` was created, then
            // never shown.
            s if s.starts_with('.') => {
                return Err(ApiError::bad_request(format!(
                    "`{requested}`: names that start with `.` are hidden, and the studio does not show them; choose a name without the dot"
                )));
            }
            _ => {}
        }
    }
    // Belt and braces: whatever the segment rules missed, Path must agree.
    if Path::new(p)
        .components()
        .any(|c| !matches!(c, Component::Normal(_)))
    {
        return Err(outside(requested, "not a plain relative path"));
    }
    Ok(p.to_string())
}

fn has_drive(p: &str) -> bool {
    let b = p.as_bytes();
    b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':'
}

pub fn kind_of(rel: &str) -> Option<FileKind> {
    if rel.ends_with(".xml") {
        Some(FileKind::Model)
    } else if rel.ends_with(".toml") {
        Some(FileKind::Scenario)
    } else {
        None
    }
}

/// Cell files are small; a large `.toml` is not read for the listing and stays a scenario
/// (opening it says what it is).
const CELL_SNIFF_BYTES: u64 = 64 * 1024;

/// Whether the `.toml` at `path` is a cell file rather than a scenario, by its keys.
fn is_cell_file(path: &Path, len: u64) -> bool {
    len <= CELL_SNIFF_BYTES
        && std::fs::read_to_string(path)
            .is_ok_and(|text| !flexteam_sim::scenario::cell_file_keys(&text).is_empty())
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

/// Temporary file in the same folder, synced, permissions of the file replaced, renamed
/// over the target, folder synced: a crash leaves the old file or the new one. (The CLI's
/// output files are written by this function too.)
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let mut n = 0u32;
    let (tmp, mut file) = loop {
        let tmp = dir.join(format!(".{name}.flexteam-{}-{n}.tmp", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 100 => n += 1,
            Err(e) => return Err(e),
        }
    };
    let result = (|| {
        file.write_all(contents)?;
        file.sync_all()?;
        if let Ok(meta) = std::fs::metadata(path) {
            std::fs::set_permissions(&tmp, meta.permissions())?;
        }
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result?;
    sync_dir(Some(dir));
    Ok(())
}

/// Makes a rename durable; best effort, since not every platform can open a folder.
fn sync_dir(dir: Option<&Path>) {
    if let Some(d) = dir
        && let Ok(f) = std::fs::File::open(d)
    {
        let _ = f.sync_all();
    }
}

/// A tag of a file's text, as [`read_text`] gives it: equal texts, equal tags. It tells a
/// save whether the file is still the one the editor opened; it guards against a mistake,
/// not an adversary, so a 64-bit FNV-1a of the bytes suffices (and is the same in every
/// build, unlike the standard library's hasher).
pub fn version(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in text.as_bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}-{}", text.len())
}

/// Reads a text file the studio opens, named `shown` in messages: at most
/// [`MAX_FILE_BYTES`], UTF-8, without its byte order mark. A workspace file and the task
/// file a live run was started with are read alike.
pub fn read_text(path: &Path, shown: &str) -> Result<String, ApiError> {
    let meta = std::fs::metadata(path).map_err(|e| ApiError::io(shown, &e))?;
    if meta.is_dir() {
        return Err(ApiError::bad_request(format!(
            "`{shown}` is a folder; choose a file"
        )));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(ApiError::too_large(format!(
            "`{shown}` is {} MiB; the studio opens files up to {} MiB",
            meta.len() / (1024 * 1024),
            MAX_FILE_BYTES / (1024 * 1024)
        )));
    }
    let Some(bytes) = read_at_most(path, MAX_FILE_BYTES).map_err(|e| ApiError::io(shown, &e))?
    else {
        return Err(ApiError::too_large(format!(
            "`{shown}` goes on past the {} MiB the studio opens",
            MAX_FILE_BYTES / (1024 * 1024)
        )));
    };
    decode_text(bytes).map_err(|offset| {
        ApiError::bad_request(format!(
            "`{shown}` is not UTF-8 text (invalid byte at offset {offset}); save it as UTF-8"
        ))
    })
}

/// A file's bytes, or `None` when it goes on past `max` bytes: read at most one byte past
/// the limit, whatever the file is (a device or a pipe has no length to check first, and
/// a file can grow while it is read). The CLI reads its inputs with this too.
///
/// A named pipe is read without waiting for a writer to appear: opened the usual way, it
/// waited for one forever (`mkfifo p; flexteam check p`). Its writer gets
/// [`PIPE_WRITER_WAIT`] to open it; a pipe of a process substitution (`<(...)`) has its
/// writer before the program starts.
pub fn read_at_most(path: &Path, max: u64) -> std::io::Result<Option<Vec<u8>>> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if std::fs::metadata(path)?.file_type().is_fifo() {
            return read_pipe_at_most(path, max, PIPE_WRITER_WAIT);
        }
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max.saturating_add(1))
        .read_to_end(&mut bytes)?;
    Ok((bytes.len() as u64 <= max).then_some(bytes))
}

/// How long a named pipe may go without a writer before it is given up on.
pub const PIPE_WRITER_WAIT: std::time::Duration = std::time::Duration::from_secs(5);

/// [`read_at_most`] of a named pipe. Opened non-blocking, a read returns nothing while no
/// writer has the pipe open and "would block" while one has it open with nothing new in
/// it. Once a writer was there, the end of the text is that writer closing the pipe,
/// however long it takes, as for any input the user's own program writes.
#[cfg(unix)]
fn read_pipe_at_most(
    path: &Path,
    max: u64,
    writer_wait: std::time::Duration,
) -> std::io::Result<Option<Vec<u8>>> {
    use std::io::ErrorKind;
    use std::os::unix::fs::OpenOptionsExt;
    let mut pipe = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let started = std::time::Instant::now();
    let pause = std::time::Duration::from_millis(10);
    let mut bytes = Vec::new();
    let mut chunk = [0u8; 64 * 1024];
    let mut writer_seen = false;
    loop {
        match pipe.read(&mut chunk) {
            Ok(0) if writer_seen || !bytes.is_empty() => break,
            // No writer has the pipe open (yet).
            Ok(0) if started.elapsed() >= writer_wait => {
                return Err(std::io::Error::new(
                    ErrorKind::TimedOut,
                    format!(
                        "it is a named pipe that no program wrote to within {} s; \
                         start the program that writes to it first",
                        writer_wait.as_secs_f64()
                    ),
                ));
            }
            Ok(0) => std::thread::sleep(pause),
            Ok(n) => {
                bytes.extend_from_slice(&chunk[..n]);
                if bytes.len() as u64 > max {
                    return Ok(None);
                }
            }
            // A writer has it open and is still writing.
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                writer_seen = true;
                std::thread::sleep(pause);
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(Some(bytes))
}

/// A file's bytes as text, or the offset of the first byte that is not UTF-8. A UTF-8 byte
/// order mark is legal but would shift every column by one, so it is dropped. The CLI
/// decodes its inputs with this too.
pub fn decode_text(bytes: Vec<u8>) -> Result<String, usize> {
    let text = String::from_utf8(bytes).map_err(|e| e.utf8_error().valid_up_to())?;
    Ok(text
        .strip_prefix('\u{feff}')
        .map(str::to_string)
        .unwrap_or(text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    fn fifo(dir: &Path) -> PathBuf {
        let path = dir.join("pipe.xml");
        let made = std::process::Command::new("mkfifo").arg(&path).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        path
    }

    #[cfg(unix)]
    #[test]
    fn a_named_pipe_nobody_writes_to_is_given_up_on_instead_of_waited_for_forever() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = fifo(dir.path());
        let wait = std::time::Duration::from_millis(200);
        let e = read_pipe_at_most(&path, 100, wait).expect_err("no writer");
        assert_eq!(e.kind(), std::io::ErrorKind::TimedOut);
        assert!(e.to_string().contains("named pipe"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_named_pipe_gives_all_its_writer_wrote_and_no_more_than_the_limit() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = fifo(dir.path());
        let write = |path: PathBuf, parts: Vec<&'static [u8]>| {
            std::thread::spawn(move || {
                // Opening for writing waits for the reader, which comes 50 ms later.
                std::thread::sleep(std::time::Duration::from_millis(50));
                let mut w = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .expect("opened");
                for part in parts {
                    // A pause mid-text: the reader must wait for the rest, not stop.
                    std::thread::sleep(std::time::Duration::from_millis(30));
                    let _ = w.write_all(part);
                }
            })
        };
        let writer = write(path.clone(), vec![b"<task", b"/>"]);
        let got = read_at_most(&path, 100).expect("read");
        writer.join().expect("writer");
        assert_eq!(got.as_deref(), Some(&b"<task/>"[..]));
        let writer = write(path.clone(), vec![b"<task", b"/>"]);
        assert_eq!(read_at_most(&path, 6).expect("read"), None);
        writer.join().expect("writer");
    }

    #[test]
    fn plain_relative_paths_pass_and_everything_else_is_refused() {
        assert_eq!(check_relative("a.xml").ok().as_deref(), Some("a.xml"));
        assert_eq!(
            check_relative("./sub/a.xml").ok().as_deref(),
            Some("sub/a.xml")
        );
        for bad in [
            "../a.xml",
            "sub/../../a.xml",
            "/etc/passwd",
            "\\x.xml",
            "C:/x.xml",
            "a\\..\\b.xml",
        ] {
            let e = check_relative(bad).expect_err(bad);
            assert_eq!(e.code, crate::api::ErrorCode::OutsideWorkspace, "{bad}");
        }
        for bad in [
            "",
            "a//b.xml",
            "a/./b.xml",
            "a\0.xml",
            ".hidden/x.xml",
            "sub/.x.xml",
        ] {
            let e = check_relative(bad).expect_err(bad);
            assert_eq!(e.code, crate::api::ErrorCode::BadRequest, "{bad:?}");
        }
    }
}
