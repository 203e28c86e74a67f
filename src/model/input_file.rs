//! Reading a model input file with a size cap.

use std::path::Path;

use super::error::LoadError;

/// The largest posture or URDF file read (bytes). A real one is a few kB; a larger file is refused before
/// it is parsed, so a malformed or hostile input cannot take minutes and gigabytes to reject.
pub const MAX_INPUT_BYTES: u64 = 4 << 20;

/// Reads a model input file (`what`: `posture`, `URDF`), refusing one larger than [`MAX_INPUT_BYTES`].
pub fn read_input(path: &Path, what: &str) -> Result<String, LoadError> {
    let cannot =
        |e: std::io::Error| LoadError::at(path, None, None, format!("cannot read the {what}: {e}"));
    let size = std::fs::metadata(path).map_err(cannot)?.len();
    if size > MAX_INPUT_BYTES {
        return Err(LoadError::at(
            path,
            None,
            None,
            format!(
                "the {what} is {:.1} MB; files over {} MB are refused (a {what} is a few kB: is this the right file?)",
                size as f64 / 1e6,
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    std::fs::read_to_string(path).map_err(cannot)
}
