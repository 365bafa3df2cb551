//! The one error type of flexteam-render.

use std::fmt;

/// Why an image could not be rendered or encoded.
#[derive(Debug, Clone, PartialEq)]
pub enum RenderError {
    /// The camera model is unusable (zero or huge image, non-positive or non-finite scale).
    InvalidCamera(String),
    /// A render option is out of its documented range or not finite.
    InvalidOptions(String),
    /// The camera pose is not a finite point.
    InvalidPose { x: f64, y: f64 },
    /// PNG encoding failed.
    Png(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidCamera(why) => write!(f, "invalid camera model: {why}"),
            Self::InvalidOptions(why) => write!(f, "invalid render options: {why}"),
            Self::InvalidPose { x, y } => {
                write!(
                    f,
                    "invalid camera pose ({x}, {y}): coordinates must be finite"
                )
            }
            Self::Png(why) => write!(f, "PNG encoding failed: {why}"),
        }
    }
}

impl std::error::Error for RenderError {}
