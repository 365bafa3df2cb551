//! The one error type of flexteam-perception.

use std::fmt;

/// Why a palette or a calibration could not be built. Classification itself never fails:
/// whatever it cannot judge is reported as `Seen::Unknown`.
#[derive(Debug, Clone, PartialEq)]
pub enum PerceptionError {
    /// Not a `#rrggbb` colour.
    InvalidColour(String),
    /// An object type's size is not a positive number of metres up to 1 m.
    InvalidSize { type_id: String, size: f64 },
    /// Two object types share an id.
    DuplicateType(String),
    /// The calibration is unusable (image size, scale or homography).
    InvalidCalibration(String),
}

impl fmt::Display for PerceptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidColour(text) => write!(f, "invalid colour {text:?}: expected #rrggbb"),
            Self::InvalidSize { type_id, size } => write!(
                f,
                "object type {type_id:?} has size {size}: expected a positive number of metres up to 1"
            ),
            Self::DuplicateType(id) => write!(f, "object type {id:?} is defined twice"),
            Self::InvalidCalibration(why) => write!(f, "invalid camera calibration: {why}"),
        }
    }
}

impl std::error::Error for PerceptionError {}
