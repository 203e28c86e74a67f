//! Reading a model input file with a size cap.

use std::path::Path;

use super::error::LoadError;

/// The largest posture or URDF file read (bytes). A real one is a few kB; a larger file is refused before
/// it is parsed, so a malformed or hostile input cannot take minutes and gigabytes to reject.
pub const MAX_INPUT_BYTES: u64 = 4 << 20;

/// Reads a model input file (`what`: `posture`, `URDF`), refusing one larger than [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path, what: &str) -> Result<String, LoadError> {
    super::input::read_bounded(path, &format!("the {what}"), MAX_INPUT_BYTES).map_err(|e| {
        let message = match e {
            super::input::ReadError::TooLarge { size, .. } => format!(
                "the {what} is {:.1} MB; files over {} MB are refused (a {what} is a few kB: is this the right file?)",
                size as f64 / 1e6,
                MAX_INPUT_BYTES >> 20
            ),
            e => e.to_string(),
        };
        LoadError::at(path, None, None, message)
    })
}
