//! Bounded inputs: every file a command reads is a regular file of bounded size, checked before it is
//! opened.
//!
//! Opening a FIFO waits for a writer that may never come, and `/dev/zero` (or a link to it in a dataset
//! folder) is a line without end that grows a buffer until the allocator aborts. So a reader first asks
//! the file system what the path is (following links): anything but a regular file is refused, and a
//! file read whole is refused above its cap before a byte is read. A file that grows while it is read
//! is cut at the cap and refused too (it is read through `take`). The errors do not name the path: the
//! readers' own errors (`file:line: …`) do.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest table read whole (a road profile, a spectrum, a dataset's curve, bytes): a real one is
/// kilobytes to a few megabytes.
pub const MAX_TABLE_BYTES: u64 = 64 << 20;
/// The largest small text read whole (a fit spec, a dataset's sidecar, bytes).
pub const MAX_TEXT_BYTES: u64 = 4 << 20;

/// An input that cannot be read to its end.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// A FIFO, a device, a socket or a folder.
    #[error("{what} is not a regular file ({kind}): it could not be read to its end (save it to a file first)")]
    NotRegular {
        /// The path given.
        path: PathBuf,
        /// What it was read as (`the road profile`).
        what: String,
        /// What it is (`a FIFO`, `a character device`…).
        kind: &'static str,
    },
    /// Larger than the cap.
    #[error("{what} is {:.1} MB; files over {} MB are refused (is this the right file?)", *size as f64 / 1e6, cap >> 20)]
    TooLarge {
        /// The path given.
        path: PathBuf,
        /// What it was read as.
        what: String,
        /// Its size (bytes; at least the cap + 1 when it grew while read).
        size: u64,
        /// The cap (bytes).
        cap: u64,
    },
    /// The file cannot be read.
    #[error("cannot read {what}: {source}")]
    Io {
        /// The path given.
        path: PathBuf,
        /// What it was read as.
        what: String,
        /// The error.
        source: std::io::Error,
    },
}

/// What kind of non-regular file `m` is.
fn kind(m: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = m.file_type();
    if t.is_dir() {
        "a folder"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

/// Opens `path` for reading after checking, without opening it, that it is a regular file (opening a
/// FIFO would wait for a writer). Returns the file and its size.
pub fn open_regular(path: &Path, what: &str) -> Result<(File, u64), ReadError> {
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        what: what.to_string(),
        source,
    };
    let m = std::fs::metadata(path).map_err(io)?;
    if !m.is_file() {
        return Err(ReadError::NotRegular {
            path: path.to_path_buf(),
            what: what.to_string(),
            kind: kind(&m),
        });
    }
    let file = File::open(path).map_err(io)?;
    // The path may have been replaced between the two looks: the opened file itself must be regular.
    let m = file.metadata().map_err(io)?;
    if !m.is_file() {
        return Err(ReadError::NotRegular {
            path: path.to_path_buf(),
            what: what.to_string(),
            kind: kind(&m),
        });
    }
    Ok((file, m.len()))
}

/// Reads the regular file `path` whole as text, refusing it above `cap` bytes.
pub fn read_bounded(path: &Path, what: &str, cap: u64) -> Result<String, ReadError> {
    let (file, size) = open_regular(path, what)?;
    let too_large = |size| ReadError::TooLarge {
        path: path.to_path_buf(),
        what: what.to_string(),
        size,
        cap,
    };
    if size > cap {
        return Err(too_large(size));
    }
    let mut text = String::new();
    file.take(cap + 1)
        .read_to_string(&mut text)
        .map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            what: what.to_string(),
            source,
        })?;
    if text.len() as u64 > cap {
        return Err(too_large(text.len() as u64));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_fifos_and_folders_are_refused_before_they_are_opened() {
        let dir = tempfile::tempdir().unwrap();
        for (path, kind) in [
            (Path::new("/dev/zero"), "a character device"),
            (dir.path(), "a folder"),
        ] {
            let e = read_bounded(path, "the road profile", 10).unwrap_err();
            assert!(e.to_string().contains(kind), "{e}");
        }
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            // No writer: opening it would wait for ever.
            let e = open_regular(&fifo, "the spectrum").unwrap_err();
            assert!(e.to_string().contains("a FIFO"), "{e}");
        }
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        assert!(read_bounded(&link, "a dataset", 10).is_err());
        let big = dir.path().join("big.csv");
        std::fs::write(&big, "x".repeat(11)).unwrap();
        let e = read_bounded(&big, "a dataset", 10).unwrap_err();
        assert!(matches!(e, ReadError::TooLarge { size: 11, .. }), "{e}");
        std::fs::write(&big, "ok").unwrap();
        assert_eq!(read_bounded(&big, "a dataset", 10).unwrap(), "ok");
    }
}
