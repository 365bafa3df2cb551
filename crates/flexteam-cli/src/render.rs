//! Rendering diagnostics for people (ariadne, with the offending source line) and for programs (JSON).

use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
use flexteam_model::{Diagnostic, Severity};
use serde::Serialize;

/// Diagnostics of one file as a person reads them: the summary line `file:line:col`,
/// the code and the sentence, the source line underlined, and the help.
pub fn human(file: &str, src: &str, diagnostics: &[Diagnostic], color: bool) -> String {
    let mut out = Vec::new();
    // Indexed once: indexing per report made a 2,000-error model take minutes.
    let source = Source::from(src);
    for d in diagnostics {
        let span = clamp(src, d.span.range());
        let longest = std::iter::once(span.clone())
            .chain(d.related.iter().map(|r| clamp(src, r.span.range())))
            .map(|s| line_len(src, s.start))
            .max()
            .unwrap_or(0);
        if longest > MAX_SHOWN_LINE {
            // A pasted blob would fill the terminal three times over (line and underlines);
            // the place and the message are enough to find it. By hand, because ariadne
            // prints neither help nor notes for a report without labels.
            let kind = match d.severity {
                Severity::Error => "Error",
                Severity::Warning => "Warning",
            };
            out.extend_from_slice(
                format!(
                    "[{}] {kind}: {file}:{}:{}: {}\n    Note: line {} is {longest} characters long, too long to show\n",
                    d.code, d.line, d.column, d.message, d.line
                )
                .as_bytes(),
            );
            if let Some(help) = &d.help {
                out.extend_from_slice(format!("    Help: {help}\n").as_bytes());
            }
            continue;
        }
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let config = Config::default()
            .with_color(color)
            .with_index_type(IndexType::Byte);
        let mut report = Report::build(kind, (file, span.clone()))
            .with_config(config)
            .with_code(d.code)
            .with_message(format!("{}:{}:{}: {}", file, d.line, d.column, d.message))
            .with_label(Label::new((file, span)).with_message(d.code.name()));
        for r in &d.related {
            report = report.with_label(
                Label::new((file, clamp(src, r.span.range()))).with_message(&r.message),
            );
        }
        if let Some(help) = &d.help {
            report = report.with_help(help);
        }
        // Writing into a Vec cannot fail; a failure would only lose this one report.
        let _ = report.finish().write((file, &source), &mut out);
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Lines longer than this (in characters) are not quoted in reports.
const MAX_SHOWN_LINE: usize = 500;

/// The length in characters of the line holding byte `at`.
fn line_len(src: &str, at: usize) -> usize {
    let start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = src[at..].find('\n').map_or(src.len(), |i| at + i);
    src[start..end].chars().count()
}

/// The range inside the source and on character boundaries: ariadne slices the source
/// with it and panics otherwise, and a report must never cost the user the whole output.
fn clamp(src: &str, r: std::ops::Range<usize>) -> std::ops::Range<usize> {
    let mut start = r.start.min(src.len());
    while !src.is_char_boundary(start) {
        start -= 1;
    }
    let mut end = r.end.clamp(start, src.len());
    while !src.is_char_boundary(end) {
        end += 1;
    }
    start..end
}

/// One diagnostic as `check --format json` prints it.
#[derive(Debug, Serialize)]
pub struct JsonDiagnostic<'a> {
    pub file: &'a str,
    #[serde(flatten)]
    pub diagnostic: &'a Diagnostic,
}

/// A file `check --format json` could not read, as a diagnostic of its own (code `E000`),
/// so that a script sees every file it gave: nothing in it could be checked, so its place
/// is the file's start.
#[derive(Debug, Serialize)]
pub struct JsonUnreadable<'a> {
    pub file: &'a str,
    pub severity: &'static str,
    pub code: &'static str,
    pub message: String,
    pub line: u32,
    pub column: u32,
    pub path: &'static str,
}

impl<'a> JsonUnreadable<'a> {
    pub fn new(file: &'a str, why: &anyhow::Error) -> Self {
        JsonUnreadable {
            file,
            severity: "error",
            code: "E000",
            message: format!("{why:#}"),
            line: 1,
            column: 1,
            path: "/",
        }
    }
}

/// A one-line count, e.g. `examples/x.xml: 2 errors, 1 warning`.
pub fn summary(file: &str, diagnostics: &[Diagnostic]) -> String {
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = diagnostics.len() - errors;
    if diagnostics.is_empty() {
        return format!("{file}: valid");
    }
    let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
    if errors == 0 {
        // "valid, with 0 errors, 2 warnings" read as if the errors were the news.
        return format!("{file}: valid, with {}", plural(warnings, "warning"));
    }
    format!(
        "{file}: invalid: {}, {}",
        plural(errors, "error"),
        plural(warnings, "warning")
    )
}
