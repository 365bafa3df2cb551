//! Diagnostics: what `check` reports, each tied to a place in the source and a stable code.

use crate::span::{LineIndex, Span};
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

macro_rules! codes {
    ($( $variant:ident = $code:literal, $name:literal; )*) => {
        /// The stable diagnostic codes. `docs/task-format.md` has a section per code;
        /// a code's meaning never changes once released.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Code { $( $variant, )* }

        impl Code {
            pub const ALL: &'static [Code] = &[ $( Code::$variant, )* ];

            /// The code as printed, e.g. `E201`.
            pub fn as_str(self) -> &'static str {
                match self { $( Code::$variant => $code, )* }
            }

            /// A short slug naming the rule, e.g. `cycle`.
            pub fn name(self) -> &'static str {
                match self { $( Code::$variant => $name, )* }
            }
        }
    };
}

codes! {
    XmlSyntax = "E001", "xml-syntax";
    UnknownElement = "E002", "unknown-element";
    UnknownAttribute = "E003", "unknown-attribute";
    MissingAttribute = "E004", "missing-attribute";
    MissingElement = "E005", "missing-element";
    BadNumber = "E006", "bad-number";
    BadValue = "E007", "bad-value";
    UnsupportedFormat = "E008", "unsupported-format";
    DuplicateElement = "E009", "duplicate-element";
    UnexpectedText = "E010", "unexpected-text";
    DuplicateId = "E101", "duplicate-id";
    UnknownTemplate = "E102", "unknown-template";
    UnknownObject = "E103", "unknown-object";
    UnknownObjectType = "E104", "unknown-object-type";
    UnknownPosition = "E105", "unknown-position";
    UnknownOperation = "E106", "unknown-operation";
    MissingParameter = "E107", "missing-parameter";
    Cycle = "E201", "cycle";
    ObjectFlow = "E202", "object-flow";
    AmbiguousPosition = "E203", "ambiguous-position";
    CoveredPick = "E204", "covered-pick";
    StampTarget = "E205", "stamp-target";
    DuplicateEdge = "W206", "duplicate-edge";
    OutOfReach = "W301", "out-of-reach";
    PositionsTooClose = "W302", "positions-too-close";
    ConditionsDiffer = "E401", "conditions-differ";
}

impl Code {
    pub fn severity(self) -> Severity {
        if self.as_str().starts_with('W') {
            Severity::Warning
        } else {
            Severity::Error
        }
    }
}

impl Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A secondary place a diagnostic points at, e.g. the other operation of an ambiguous pair.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Related {
    #[serde(skip)]
    pub span: Span,
    pub message: String,
    pub line: usize,
    pub column: usize,
}

/// One problem found in a task model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: Code,
    pub message: String,
    /// 1-based; 0 until [`locate`] has run (models built in code have no source).
    pub line: usize,
    pub column: usize,
    /// Where in the model, as an XPath, e.g. `/task/operations/operation[@id='lid-1']/@from`.
    pub path: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub help: Option<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub related: Vec<Related>,
    #[serde(skip)]
    pub span: Span,
}

impl Diagnostic {
    pub fn new(
        code: Code,
        span: Span,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Diagnostic {
            severity: code.severity(),
            code,
            message: message.into(),
            line: 0,
            column: 0,
            path: path.into(),
            help: None,
            related: Vec::new(),
            span,
        }
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    pub fn with_related(mut self, span: Span, message: impl Into<String>) -> Self {
        self.related.push(Related {
            span,
            message: message.into(),
            line: 0,
            column: 0,
        });
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Fills in lines and columns from the source and sorts the diagnostics by place,
/// so that every consumer shows them in reading order.
pub fn locate(diagnostics: &mut [Diagnostic], src: &str) {
    let index = LineIndex::new(src);
    for d in diagnostics.iter_mut() {
        (d.line, d.column) = index.line_col(src, d.span.start);
        for r in &mut d.related {
            (r.line, r.column) = index.line_col(src, r.span.start);
        }
    }
    diagnostics.sort_by(|a, b| {
        (a.span.start, a.code, &a.message).cmp(&(b.span.start, b.code, &b.message))
    });
}

/// Whether any diagnostic is an error (warnings don't make a model invalid).
pub fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(Diagnostic::is_error)
}
