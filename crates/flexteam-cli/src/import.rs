//! `flexteam import`: a published precedence graph (SALBP `.IN2`, `.alb`, PSPLIB `.sm`) as a task model.
//!
//! The model is checked before it is written, so an import never produces a file that
//! `flexteam check` refuses (except for the duration hints, which the model crate does not
//! know yet: `--no-durations` leaves them out).

use crate::{INVALID, files, render, stderr, stdout};
use anyhow::{Result, bail};
use flexteam_import::{Format, ImportOptions, hints};
use flexteam_model::Registry;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// salbp: Scholl's `.IN2`; alb: Otto et al.'s `.alb`; psplib: PSPLIB single-mode `.sm`.
    #[arg(value_enum)]
    format: FormatArg,
    /// The data file, as published (CRLF, free text after the end mark and a DOS EOF byte are fine).
    file: PathBuf,
    /// Write the model here instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace OUTPUT if it exists.
    #[arg(long, requires = "output")]
    force: bool,
    /// Leave out the robot-duration-s / human-duration-s hints: the simulator then times
    /// every operation by its distances, as for a model written by hand.
    #[arg(long)]
    no_durations: bool,
    /// Seconds per time unit of the file: SALBP and PSPLIB task times are abstract units.
    #[arg(long, value_name = "F", default_value_t = 1.0, value_parser = seconds, conflicts_with = "no_durations")]
    time_unit_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FormatArg {
    Salbp,
    Alb,
    Psplib,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Format {
        match f {
            FormatArg::Salbp => Format::Salbp,
            FormatArg::Alb => Format::Alb,
            FormatArg::Psplib => Format::Psplib,
        }
    }
}

fn seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}` is not a positive number of seconds, such as 1 or 0.5"
        )),
    }
}

/// The model text to write, or the status to exit with after the error was printed.
fn model_text(args: &ImportArgs, registry: &Registry) -> Result<Result<String, u8>> {
    let data = read_data(&args.file)?;
    let name = args.file.display().to_string();
    let stem = |p: &Path| p.file_stem().map(|s| s.to_string_lossy().into_owned());
    let options = ImportOptions {
        name: stem(&args.file).unwrap_or_else(|| "imported".into()),
        source: args
            .file
            .file_name()
            .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned()),
        time_unit_s: args.time_unit_s,
        durations: !args.no_durations,
    };
    let (task, durations) = match flexteam_import::import(args.format.into(), &data, &options) {
        Ok(imported) => imported,
        Err(e) => {
            stderr(&format!("error: {name}: {e}\nno model written\n"));
            return Ok(Err(INVALID));
        }
    };
    let plain = flexteam_model::write::to_xml(&task);
    let report = flexteam_model::check_source(&plain, registry);
    if !report.is_valid() {
        // The importer builds models that pass `check`; reaching this is a bug to report.
        stderr(&render::human(&name, &plain, &report.diagnostics, false));
        bail!(
            "the model imported from {name} does not pass `flexteam check`: please report this bug"
        );
    }
    if args.no_durations {
        return Ok(Ok(plain));
    }
    // Regression: `--time-unit-s 1e308` wrote `robot-duration-s="inf"`, a model that
    // `check` then refused, under "wrote".
    if let Some(longest) = durations.iter().flatten().copied().reduce(f64::max)
        && (longest.is_nan() || longest > flexteam_model::model::MAX_DURATION_S)
    {
        bail!(
            "{name}: at --time-unit-s {:e} its longest task takes {longest:e} s, longer than the 1e6 s (about 11 days) an operation may take; give a smaller --time-unit-s (no model written)",
            args.time_unit_s
        );
    }
    Ok(Ok(flexteam_model::write::to_xml(&hints::with_durations(
        task, &durations,
    ))))
}

pub fn run(args: ImportArgs, registry: &Registry) -> Result<u8> {
    if let Some(out) = &args.output {
        files::distinct_outputs(&[&args.file], &[("-o", out)])?;
    }
    let text = match model_text(&args, registry)? {
        Ok(t) => t,
        Err(status) => return Ok(status),
    };
    match &args.output {
        Some(out) => {
            files::write_new(out, text.as_bytes(), args.force)?;
            stderr(&format!(
                "wrote {} ({} operations, {} edges{})\n",
                out.display(),
                text.matches("<operation ").count(),
                text.matches("<edge ").count(),
                if args.no_durations {
                    ", no duration hints"
                } else {
                    ""
                }
            ));
        }
        None => stdout(&text)?,
    }
    Ok(0)
}

/// A data file to import, as bytes: the formats are not always UTF-8.
pub(crate) fn read_data(path: &Path) -> Result<Vec<u8>> {
    files::read_bytes(path, "a data", files::MAX_MODEL_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser, Debug)]
    struct Cli {
        #[command(flatten)]
        args: ImportArgs,
    }

    fn args(list: &[&str]) -> ImportArgs {
        let mut all = vec!["import"];
        all.extend_from_slice(list);
        Cli::try_parse_from(all).expect("arguments").args
    }

    const IN2: &[u8] = b"3\r\n4\r\n5\r\n6\r\n1,2\r\n1,3\r\n1,2\r\n-1,-1\r\n\r\nfree text\x1a";

    #[test]
    fn writes_a_new_file_and_replaces_it_only_with_force() {
        let dir = tempfile::tempdir().expect("tempdir");
        let input = dir.path().join("TINY.IN2");
        std::fs::write(&input, IN2).expect("write");
        let out = dir.path().join("tiny.xml");
        let (i, o) = (input.to_string_lossy(), out.to_string_lossy());
        let registry = Registry::default();

        assert_eq!(
            run(args(&["salbp", &i, "-o", &o, "--no-durations"]), &registry).ok(),
            Some(0)
        );
        let written = std::fs::read_to_string(&out).expect("written");
        assert!(written.contains("<task name=\"TINY\""));
        assert_eq!(written.matches("<operation ").count(), 3);
        assert_eq!(
            written.matches("<edge ").count(),
            2,
            "the repeated 1,2 is dropped"
        );
        assert!(!written.contains("duration-s"));
        assert!(flexteam_model::check_source(&written, &registry).is_valid());

        // Not replaced without --force, and left as it was.
        let again = run(
            args(&["salbp", &i, "-o", &o, "--time-unit-s", "2"]),
            &registry,
        );
        assert!(again.is_err_and(|e| e.to_string().contains("--force")));
        assert_eq!(std::fs::read_to_string(&out).expect("kept"), written);

        let forced = run(
            args(&["salbp", &i, "-o", &o, "--force", "--time-unit-s", "2"]),
            &registry,
        );
        assert_eq!(forced.ok(), Some(0));
        let replaced = std::fs::read_to_string(&out).expect("replaced");
        assert!(replaced.contains("robot-duration-s=\"8.0\" human-duration-s=\"8.0\""));
        assert!(replaced.contains("1 time unit = 2 s"));
    }

    #[test]
    fn a_malformed_file_is_refused_and_nothing_is_written() {
        let dir = tempfile::tempdir().expect("tempdir");
        let input = dir.path().join("BAD.IN2");
        std::fs::write(&input, b"3\r\n4\r\n5\r\n6\r\n1,2\r\n2,1\r\n-1,-1\r\n").expect("write");
        let out = dir.path().join("bad.xml");
        let status = run(
            args(&[
                "salbp",
                &input.to_string_lossy(),
                "-o",
                &out.to_string_lossy(),
            ]),
            &Registry::default(),
        );
        assert_eq!(status.ok(), Some(INVALID));
        assert!(!out.exists());
        // A missing file is an IO error (exit 2 in main), not an invalid file.
        let missing = run(args(&["alb", "/nonexistent/x.alb"]), &Registry::default());
        assert!(missing.is_err());
    }

    #[test]
    fn time_unit_must_be_positive() {
        for bad in ["0", "-1", "nan", "inf", "x"] {
            let r = Cli::try_parse_from(["import", "salbp", "f", "--time-unit-s", bad]);
            assert!(r.is_err(), "{bad} accepted");
        }
        let r = Cli::try_parse_from([
            "import",
            "salbp",
            "f",
            "--no-durations",
            "--time-unit-s",
            "2",
        ]);
        assert!(r.is_err(), "--time-unit-s with --no-durations accepted");
        assert!(Cli::try_parse_from(["import", "salbp", "f", "--force"]).is_err());
    }
}
