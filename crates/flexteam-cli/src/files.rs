//! Reading models and writing results without ever leaving a half-written or clobbered file.

use anyhow::{Context, Result, bail};
use std::path::Path;

/// Larger files are refused before reading: no task model comes near this, and it keeps
/// a mistaken argument (a disk image, a log) from exhausting memory.
pub const MAX_MODEL_BYTES: u64 = 256 * 1024 * 1024;
/// The same for a scenario file, which lists a team in a few hundred bytes: a 400 MiB one
/// was read whole.
pub const MAX_SCENARIO_BYTES: u64 = 16 * 1024 * 1024;
/// The same for a cell file (TOML), a page of settings.
pub const MAX_CELL_BYTES: u64 = 16 * 1024 * 1024;

/// The same for a run's trace, which grows with the run: an hour of a 10,000-operation
/// palletizing run with 2 humans writes about 1 MB, so this holds weeks of a cell's work.
pub const MAX_TRACE_BYTES: u64 = 1024 * 1024 * 1024;

/// Reads a model as UTF-8 text, with a message that says what to do when it can't.
pub fn read_model(path: &Path) -> Result<String> {
    read_text(path, "a task model", MAX_MODEL_BYTES)
}

/// Reads a scenario file as [`read_model`] reads a model.
pub fn read_scenario(path: &Path) -> Result<String> {
    read_text(path, "a scenario", MAX_SCENARIO_BYTES)
}

/// Reads a run's trace as [`read_model`] reads a model.
pub fn read_trace(path: &Path) -> Result<String> {
    read_text(path, "a trace", MAX_TRACE_BYTES)
}

/// Reads a cell file as [`read_model`] reads a model.
pub fn read_cell(path: &Path) -> Result<String> {
    read_text(path, "a cell", MAX_CELL_BYTES)
}

/// Reads a file of a format that is not always UTF-8 (a published graph, whose free text
/// may be Latin-1) as bytes, with [`read_model`]'s checks of a folder and of its size.
pub fn read_bytes(path: &Path, what: &str, max_bytes: u64) -> Result<Vec<u8>> {
    let meta = std::fs::metadata(path)
        .with_context(|| format!("cannot read {}: check the path", path.display()))?;
    if meta.is_dir() {
        bail!(
            "{} is a folder; give the path of {what} file",
            path.display()
        );
    }
    if meta.len() > max_bytes {
        bail!(
            "{} is {} MiB, larger than the {} MiB {what} file may have; is it the right file?",
            path.display(),
            meta.len() / (1024 * 1024),
            max_bytes / (1024 * 1024)
        );
    }
    std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))
}

fn read_text(path: &Path, what: &str, max_bytes: u64) -> Result<String> {
    let bytes = read_bytes(path, what, max_bytes)?;
    flexteam_studio::workspace::decode_text(bytes).map_err(|offset| {
        anyhow::anyhow!(
            "{} is not UTF-8 text (invalid byte at offset {offset}); save it as UTF-8",
            path.display()
        )
    })
}

/// Writes `contents` to `path` atomically: a temporary file in the same folder, synced,
/// then renamed over the target, so a crash leaves either the old file or the new one.
/// The studio's saves are written by the same function.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    flexteam_studio::workspace::write_atomic(path, contents)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes a new output file, refusing to replace an existing one unless `force`.
pub fn write_new(path: &Path, contents: &[u8], force: bool) -> Result<()> {
    if !force && path.exists() {
        bail!(
            "{} already exists; choose another name, or add --force to replace it",
            path.display()
        );
    }
    write_atomic(path, contents)
}

/// Opens a new file for writing as it goes (a trace written line by line while a run
/// lasts), refusing to replace an existing one unless `force`.
pub fn create_output(path: &Path, force: bool) -> Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    if force {
        options.create(true).truncate(true);
    } else {
        options.create_new(true);
    }
    options.open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            anyhow::anyhow!(
                "{} already exists; choose another name, or add --force to replace it",
                path.display()
            )
        } else {
            anyhow::anyhow!("cannot create {}: {e}", path.display())
        }
    })
}
