//! The guard every writer goes through: an output may not be a file the command read.
//!
//! A command records each file it read (the posture, its URDF, a measured excitation, an exposure record,
//! a dataset…) in [`ReadFiles`]; before writing, each output path is checked against them by file identity
//! (device and inode, after following symbolic links), so `./p.yaml`, `a/../p.yaml`, a symbolic link and
//! a hard link to the posture are all refused.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use crate::model::Model;

/// An output that would replace one of the command's inputs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} is {what} of this command ({})\n  hint: write to a new file: inputs are never overwritten", output.display(), input.display())]
pub struct OverwritesInput {
    /// The output path given.
    pub output: PathBuf,
    /// The input it would replace.
    pub input: PathBuf,
    /// What the input is (`the posture`, `the model (URDF)`, `an input`).
    pub what: String,
}

/// The files a command read, by identity.
#[derive(Debug, Clone, Default)]
pub struct ReadFiles {
    files: Vec<(u64, u64, PathBuf, String)>,
}

impl ReadFiles {
    /// No files.
    pub fn new() -> ReadFiles {
        ReadFiles::default()
    }

    /// The posture file and the URDF a model was loaded from.
    pub fn of_model(model: &Model) -> ReadFiles {
        let mut r = ReadFiles::new();
        r.add_as(&model.posture_file, "the posture");
        r.add_as(&model.urdf_file, "the model (URDF)");
        r
    }

    /// Records `path` (nothing when it does not exist).
    pub fn add(&mut self, path: &Path) {
        self.add_as(path, "an input");
    }

    /// Records `path` as `what` (`the posture`, `the measured excitation`…).
    pub fn add_as(&mut self, path: &Path, what: &str) {
        if let Ok(m) = std::fs::metadata(path) {
            self.files
                .push((m.dev(), m.ino(), path.to_path_buf(), what.to_string()));
        }
    }

    /// Records every file of `other`.
    pub fn extend(&mut self, other: &ReadFiles) {
        self.files.extend(other.files.iter().cloned());
    }

    /// Refuses `output` when it is one of the files read. An output that does not exist yet, or a
    /// character device or FIFO (`/dev/stdout`), replaces nothing.
    pub fn check(&self, output: &Path) -> Result<(), OverwritesInput> {
        let Ok(m) = std::fs::metadata(output) else {
            return Ok(());
        };
        if !m.is_file() {
            return Ok(());
        }
        match self
            .files
            .iter()
            .find(|(dev, ino, _, _)| *dev == m.dev() && *ino == m.ino())
        {
            Some((_, _, input, what)) => Err(OverwritesInput {
                output: output.to_path_buf(),
                input: input.clone(),
                what: what.clone(),
            }),
            None => Ok(()),
        }
    }
}

/// Two outputs of one command that name one file: one would replace the other.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} and {} are the same file: one output of this command would replace the other\n  hint: give each output its own file", first.display(), second.display())]
pub struct SameOutput {
    /// The first output given.
    pub first: PathBuf,
    /// The one that names the same file.
    pub second: PathBuf,
}

/// What a path names: an existing file by identity, a file to be made by its absolute place. None for a
/// character device, a FIFO or a socket (any number of outputs may stream into `/dev/null`).
#[derive(PartialEq)]
enum Identity {
    Inode(u64, u64),
    Place(PathBuf),
}

fn identity(path: &Path) -> Option<Identity> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() || m.is_dir() => Some(Identity::Inode(m.dev(), m.ino())),
        Ok(_) => None,
        Err(_) => {
            let parent = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let dir = std::fs::canonicalize(parent)
                .or_else(|_| std::path::absolute(parent))
                .unwrap_or_else(|_| parent.to_path_buf());
            Some(Identity::Place(dir.join(path.file_name()?)))
        }
    }
}

/// Refuses two of `outputs` that name the same file (`-o x.csv --shapes ./x.csv`, a link, a file and the
/// recording a bare name is placed as).
pub fn distinct_outputs(outputs: &[&Path]) -> Result<(), SameOutput> {
    let ids: Vec<Option<Identity>> = outputs.iter().map(|p| identity(p)).collect();
    for (i, a) in ids.iter().enumerate() {
        if let Some(j) = a
            .as_ref()
            .and_then(|a| ids[..i].iter().position(|b| b.as_ref() == Some(a)))
        {
            return Err(SameOutput {
                first: outputs[j].to_path_buf(),
                second: outputs[i].to_path_buf(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_of_an_input_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("p.yaml");
        std::fs::write(&input, "x").unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::os::unix::fs::symlink(&input, dir.path().join("link.yaml")).unwrap();
        std::fs::hard_link(&input, dir.path().join("hard.yaml")).unwrap();
        let mut read = ReadFiles::new();
        read.add_as(&input, "the posture");
        for spelling in ["p.yaml", "sub/../p.yaml", "./link.yaml", "hard.yaml"] {
            let e = read.check(&dir.path().join(spelling)).unwrap_err();
            assert!(
                e.to_string().contains("is the posture of this command"),
                "{e}"
            );
        }
        assert!(read.check(&dir.path().join("new.csv")).is_ok());
        assert!(read.check(Path::new("/dev/null")).is_ok());
    }

    #[test]
    fn two_outputs_naming_one_file_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        let same = dir.path().join("sub/../a.csv");
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        // Neither exists yet: compared by place.
        assert!(distinct_outputs(&[&a, &same]).is_err());
        std::fs::write(&a, "x").unwrap();
        std::os::unix::fs::symlink(&a, dir.path().join("link.csv")).unwrap();
        let e = distinct_outputs(&[&a, &dir.path().join("link.csv")]).unwrap_err();
        assert!(e.to_string().contains("are the same file"), "{e}");
        assert!(distinct_outputs(&[&a, &dir.path().join("b.csv")]).is_ok());
        assert!(distinct_outputs(&[Path::new("/dev/null"), Path::new("/dev/null")]).is_ok());
    }
}
