//! Loading a model from its files: a posture (and the URDF it names) or an assembly.

use std::path::Path;

use super::definition::Model;
use super::error::LoadError;
use super::input_file::read_input;
use super::{assembly, build, urdf};

impl Model {
    /// Loads and validates the posture at `path` and the URDF it names.
    pub fn load(path: impl AsRef<Path>) -> Result<Model, LoadError> {
        let path = path.as_ref();
        let text = read_input(path, "posture")?;
        if assembly::is_assembly(&text) {
            return assembly::load(path, &text);
        }
        build::build(path, &text, urdf::read_urdf)
    }

    /// Builds a model from in-memory texts (for tests and fuzzing): `urdf_text` stands for the posture's
    /// `model:` file.
    pub fn from_texts(
        posture_path: &Path,
        posture_text: &str,
        urdf_text: &str,
    ) -> Result<Model, LoadError> {
        build::build(posture_path, posture_text, |urdf_path| {
            urdf::parse_urdf(urdf_path, urdf_text)
        })
    }
}
