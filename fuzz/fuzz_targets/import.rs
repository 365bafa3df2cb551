//! Fuzz target: the SALBP, ALB and PSPLIB importers never panic, and what they accept is a valid model.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| flexteam_import::fuzz_all(data));
