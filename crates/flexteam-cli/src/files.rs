//! Reading models and writing results without ever leaving a half-written or clobbered file.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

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
            "{} is {:.1} MiB, larger than the {} MiB {what} file may have; is it the right file?",
            path.display(),
            // Rounded up: rounded down, 16.2 MiB read "16 MiB, larger than the 16 MiB".
            (meta.len() as f64 / (1024.0 * 1024.0) * 10.0).ceil() / 10.0,
            max_bytes / (1024 * 1024)
        );
    }
    // A device or a pipe has no length to check (`/dev/zero` was read until memory ran
    // out), and a file can grow while it is read.
    match flexteam_studio::workspace::read_at_most(path, max_bytes)
        .with_context(|| format!("cannot read {}", path.display()))?
    {
        Some(bytes) => Ok(bytes),
        None => bail!(
            "{} goes on past the {} MiB {what} file may have; is it the right file?",
            path.display(),
            max_bytes / (1024 * 1024)
        ),
    }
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
/// The studio's saves are written by the same function. A link is written through (the
/// file it names gets the text, and the link stays); a read-only file, a device, a pipe
/// or a folder is refused, since renaming over it would replace it.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_to(path, &output_target(path)?, contents)
}

/// Writes a new output file, refusing to replace an existing one unless `force`.
pub fn write_new(path: &Path, contents: &[u8], force: bool) -> Result<()> {
    write_to(path, &new_target(path, force)?, contents)
}

/// Refuses an output name that is taken (a file, or a link, even to nothing) unless
/// `force`, and one that no file could be written to; checked before a long run starts.
pub fn check_new(path: &Path, force: bool) -> Result<()> {
    new_target(path, force).map(drop)
}

fn new_target(path: &Path, force: bool) -> Result<Target> {
    let target = output_target(path)?;
    if target.existing.is_some() && !force {
        bail!(
            "{} already exists; choose another name, or add --force to replace it",
            path.display()
        );
    }
    Ok(target)
}

/// Writes to where `path` resolved (`target`), naming `path` in messages.
fn write_to(path: &Path, target: &Target, contents: &[u8]) -> Result<()> {
    if let Some(meta) = &target.existing
        && meta.permissions().readonly()
    {
        bail!(
            "{} is read-only; make it writable first, or write the result elsewhere",
            path.display()
        );
    }
    flexteam_studio::workspace::write_atomic(&target.path, contents)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Where an output named `path` goes: the path itself, or the file a link names.
struct Target {
    path: std::path::PathBuf,
    /// The file there now, if any; always a regular file.
    existing: Option<std::fs::Metadata>,
}

fn output_target(path: &Path) -> Result<Target> {
    let link = std::fs::symlink_metadata(path).ok();
    let resolved = match &link {
        Some(m) if m.file_type().is_symlink() => {
            let to = std::fs::read_link(path).unwrap_or_default();
            std::fs::canonicalize(path).map_err(|_| {
                anyhow::anyhow!(
                    "{} is a link to {}, which does not exist; give the name of the file itself",
                    path.display(),
                    to.display()
                )
            })?
        }
        _ => path.to_path_buf(),
    };
    let existing = std::fs::metadata(&resolved).ok();
    if let Some(meta) = &existing
        && !meta.is_file()
    {
        bail!(
            "{} is {}, not a file; give the name of a file to write",
            path.display(),
            if meta.is_dir() {
                "a folder"
            } else {
                "a device or a pipe"
            }
        );
    }
    // Told before a long run rather than after it: the write at its end failed with "No
    // such file or directory", and the run was lost.
    if existing.is_none() {
        let folder = match resolved.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        match std::fs::metadata(folder) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => bail!(
                "cannot write {}: {} is not a folder; give a file name in a folder",
                path.display(),
                folder.display()
            ),
            Err(_) => bail!(
                "cannot write {}: the folder {} does not exist; create it first (mkdir -p {}), or give a name in another folder",
                path.display(),
                folder.display(),
                folder.display()
            ),
        }
    }
    Ok(Target {
        path: resolved,
        existing,
    })
}

/// The output options of a command that were given, as [`distinct_outputs`] takes them.
pub fn given<'a>(options: &[(&'a str, &'a Option<PathBuf>)]) -> Vec<(&'a str, &'a Path)> {
    options
        .iter()
        .filter_map(|&(flag, p)| Some((flag, p.as_deref()?)))
        .collect()
}

/// A file whatever its name: its device and inode.
type FileId = (u64, u64);

/// Refuses outputs that would replace one of the command's inputs, or each other: with
/// `--force`, `simulate task.xml --trace task.xml` replaced the model by its trace, and
/// `--trace run.out --report run.out` wrote the trace, then failed on the report.
pub fn distinct_outputs(inputs: &[&Path], outputs: &[(&str, &Path)]) -> Result<()> {
    let key = |p: &Path| -> Option<std::path::PathBuf> {
        if let Ok(c) = std::fs::canonicalize(p) {
            return Some(c);
        }
        // Not there yet: its folder's real path and its name.
        let dir = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(std::fs::canonicalize(dir).ok()?.join(p.file_name()?))
    };
    // The same file under another name, a hard link: a rename over it would leave the
    // input whole but break the link, and truncation would lose it.
    let file_id = |p: &Path| {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
    };
    let inputs: Vec<_> = inputs
        .iter()
        .filter_map(|p| Some((key(p)?, file_id(p), *p)))
        .collect();
    let mut seen: Vec<(std::path::PathBuf, Option<FileId>, &str)> = Vec::new();
    for (flag, path) in outputs {
        let Some(k) = key(path) else { continue };
        let id = file_id(path);
        let same = |other: &std::path::PathBuf, other_id: &Option<FileId>| {
            *other == k || (id.is_some() && *other_id == id)
        };
        if let Some((_, _, input)) = inputs.iter().find(|(i, i_id, _)| same(i, i_id)) {
            bail!(
                "{flag} {} would replace {}, which this command reads; choose another name",
                path.display(),
                input.display()
            );
        }
        if let Some((_, _, other)) = seen.iter().find(|(o, o_id, _)| same(o, o_id)) {
            bail!(
                "{other} and {flag} name the same file ({}); give each its own",
                path.display()
            );
        }
        seen.push((k, id, flag));
    }
    Ok(())
}

/// Opens a new file for writing as it goes (a trace written line by line while a run
/// lasts), refusing to replace an existing one unless `force`.
pub fn create_output(path: &Path, force: bool) -> Result<std::fs::File> {
    let target = new_target(path, force)?;
    let path = target.path.as_path();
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
