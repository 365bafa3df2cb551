//! flexteam-perception: the perception agent's image processing, locating task positions in a camera image and classifying them by colour.
//!
//! It is given only an image, the pose the camera was at and the camera's [`Calibration`],
//! never the world state, so the same code runs on the simulator's images and on a real
//! calibrated camera's. For each queried position it answers [`Seen::Empty`],
//! [`Seen::Object`] (type by colour, stamped or not) or [`Seen::Unknown`] (occluded by a
//! hand, outside the image, or unclear); see [`classify`] for how.

mod calibration;
mod classify;
mod colour;
mod error;
mod palette;

pub use calibration::{Appearance, Calibration, CameraPose};
pub use classify::{
    MATCH_THRESHOLD, Observation, Query, Seen, UnknownReason, can_classify, classify,
    classify_detailed,
};
pub use colour::{LIGHTNESS_WEIGHT, Lab, delta_e, parse_hex_colour, srgb_to_lab};
pub use error::PerceptionError;
pub use image::RgbImage;
pub use palette::{Confusion, ObjectType, Palette};
