//! Rendering diagnostics for people (ariadne, with the offending source line) and for programs (JSON).

use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
use flexteam_model::{Diagnostic, Severity};
use serde::Serialize;

/// Diagnostics of one file as a person reads them: the summary line `file:line:col`,
/// the code and the sentence, the source line underlined, and the help.
pub fn human(file: &str, src: &str, diagnostics: &[Diagnostic], color: bool) -> String {
    let mut out = Vec::new();
    for d in diagnostics {
        let kind = match d.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let span = clamp(src, d.span.range());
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
        let _ = report.finish().write((file, Source::from(src)), &mut out);
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn clamp(src: &str, r: std::ops::Range<usize>) -> std::ops::Range<usize> {
    let start = r.start.min(src.len());
    let end = r.end.clamp(start, src.len());
    start..end
}

/// One diagnostic as `check --format json` prints it.
#[derive(Debug, Serialize)]
pub struct JsonDiagnostic<'a> {
    pub file: &'a str,
    #[serde(flatten)]
    pub diagnostic: &'a Diagnostic,
}

/// A one-line count, e.g. `examples/x.xml: 2 errors, 1 warning`.
pub fn summary(file: &str, diagnostics: &[Diagnostic]) -> String {
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = diagnostics.len() - errors;
    if diagnostics.is_empty() {
        return format!("{file}: valid");
    }
    let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
    let verdict = if errors == 0 {
        "valid, with "
    } else {
        "invalid: "
    };
    format!(
        "{file}: {verdict}{}, {}",
        plural(errors, "error"),
        plural(warnings, "warning")
    )
}
