//! Where recordings go and how they are written: `recordings/` for a bare file name, and atomically
//! (rerun's file sink writes a hidden temporary sibling, which is flushed, closed, synced and only then
//! renamed over the destination).

use std::fs::{self, File};
use std::path::{Path, PathBuf};

use rerun::blueprint::Blueprint;
use rerun::{RecordingStream, RecordingStreamBuilder};

use super::blueprint::{blueprint_messages, ViewProperties};
use super::error::RecordingError;
use crate::output::atomic::{resolve_links, Temporary};

/// The directory recordings go to by default.
pub const DEFAULT_DIR: &str = "recordings";

/// `recordings/<stem>.rrd`: where the CLI writes a recording when no path is given.
pub fn default_path(stem: &str) -> PathBuf {
    Path::new(DEFAULT_DIR).join(format!("{stem}.rrd"))
}

/// Where a recording asked for as `path` is written, relative to the directory `base` (the working
/// directory: `Path::new("")`). A bare file name goes into `recordings/` under `base`, which is created when
/// missing; a path with a directory part is written exactly there, and that directory must exist.
pub fn resolve_path(path: &Path, base: &Path) -> Result<PathBuf, RecordingError> {
    let bare = path.parent().is_none_or(|p| p.as_os_str().is_empty());
    let (dir, out) = if bare {
        let dir = base.join(DEFAULT_DIR);
        fs::create_dir_all(&dir).map_err(|source| RecordingError::Io {
            path: dir.clone(),
            source,
        })?;
        (dir.clone(), dir.join(path))
    } else {
        let out = base.join(path);
        (out.parent().map(Path::to_path_buf).unwrap_or_default(), out)
    };
    if !dir.is_dir() {
        return Err(RecordingError::Io {
            path: out,
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("no directory {}", dir.display()),
            ),
        });
    }
    Ok(out)
}

/// Writes a recording (application id and name `app`) to a temporary sibling of `path` with rerun's file
/// sink, then renames it over `path`.
pub(super) fn write_atomically(
    path: &Path,
    app: (&'static str, &str),
    blueprint: &Blueprint,
    props: &ViewProperties,
    fill: impl FnOnce(&RecordingStream) -> Result<(), rerun::RecordingStreamError>,
) -> Result<(), RecordingError> {
    let target = resolve_links(path).map_err(|source| RecordingError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let tmp = Temporary::new(&target);
    let rerun_err = |e: &dyn std::fmt::Display| RecordingError::Rerun {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let result = (|| {
        let (msgs, activation) =
            blueprint_messages(app.0, blueprint, props).map_err(|e| rerun_err(&e))?;
        let rec = RecordingStreamBuilder::new(app.0)
            .recording_name(app.1)
            .enabled(true) // a file the user asked for is written whatever RERUN=off says
            .save(tmp.path())
            .map_err(|e| rerun_err(&e))?;
        rec.set_log_time_enabled(false);
        rec.send_blueprint(msgs, activation);
        fill(&rec).map_err(|e| rerun_err(&e))?;
        rec.flush_blocking().map_err(|e| rerun_err(&e))?;
        drop(rec); // closes the file sink: its writer thread writes the footer and exits
        File::open(tmp.path())
            .and_then(|f| f.sync_all())
            .map_err(|source| RecordingError::Io {
                path: tmp.path().to_path_buf(),
                source,
            })
    })();
    // The temporary file is removed when `tmp` drops, unless it was renamed over the destination.
    result.and_then(|()| {
        tmp.rename_to(&target).map_err(|source| RecordingError::Io {
            path: path.to_path_buf(),
            source,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::temporary_sibling;

    #[test]
    fn temporary_file_is_a_hidden_sibling() {
        let t = temporary_sibling(Path::new("recordings/run.rrd"));
        assert_eq!(t.parent(), Some(Path::new("recordings")));
        assert!(t
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with(".run.rrd."));
        assert_eq!(
            temporary_sibling(Path::new("run.rrd")).parent(),
            Some(Path::new("."))
        );
    }
}
