//! Reading models and writing results without ever leaving a half-written or clobbered file.

use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::Path;

/// Larger files are refused before reading: no task model comes near this, and it keeps
/// a mistaken argument (a disk image, a log) from exhausting memory.
pub const MAX_MODEL_BYTES: u64 = 256 * 1024 * 1024;

/// Reads a model as UTF-8 text, with a message that says what to do when it can't.
pub fn read_model(path: &Path) -> Result<String> {
    let meta = std::fs::metadata(path)
        .with_context(|| format!("cannot read {}: check the path", path.display()))?;
    if meta.is_dir() {
        bail!(
            "{} is a folder; give the path of a task model file",
            path.display()
        );
    }
    if meta.len() > MAX_MODEL_BYTES {
        bail!(
            "{} is {} MiB, larger than the {} MiB a task model may have; is it the right file?",
            path.display(),
            meta.len() / (1024 * 1024),
            MAX_MODEL_BYTES / (1024 * 1024)
        );
    }
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        anyhow::anyhow!(
            "{} is not UTF-8 text (invalid byte at offset {}); save it as UTF-8",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })?;
    // A UTF-8 byte order mark is legal but would shift every column by one.
    Ok(text
        .strip_prefix('\u{feff}')
        .map(str::to_string)
        .unwrap_or(text))
}

/// Writes `contents` to `path` atomically: a temporary file in the same folder, synced,
/// then renamed over the target, so a crash leaves either the old file or the new one.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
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
            Err(e) => {
                return Err(e).with_context(|| format!("cannot write into {}", dir.display()));
            }
        }
    };
    let result = (|| -> Result<()> {
        file.write_all(contents)?;
        file.sync_all()?;
        if let Ok(meta) = std::fs::metadata(path) {
            // Keep the permissions the user gave the file being replaced.
            std::fs::set_permissions(&tmp, meta.permissions())?;
        }
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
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
