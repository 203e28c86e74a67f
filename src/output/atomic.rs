//! Atomic file writes: nothing the user asked to write is ever left half-written, and nothing else is
//! replaced.
//!
//! Output goes to a temporary file beside the destination (same filesystem, so the final rename is atomic
//! on POSIX) and is renamed over the destination only when the writer closure succeeded and the data were
//! flushed to disk. On error the temporary file is removed and the destination is untouched.
//!
//! - A destination that is a **symbolic link** is followed: the file it points to is replaced (the
//!   temporary file is made beside that file), and the link stays a link.
//! - A destination that is a **character device or a FIFO** (`/dev/stdout`, `/dev/null`, a named pipe) is
//!   written through, without a temporary file or a rename: replacing it would destroy it.
//! - The temporary files in flight are registered, so that a SIGINT or SIGTERM handler
//!   ([`remove_temporaries`], installed by the CLI) removes them before the process exits. A SIGKILL
//!   cannot be handled: it leaves the hidden `.NAME.PID.tmp` beside the destination (the destination
//!   itself is intact).

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written, removed by [`remove_temporaries`] on an interrupt.
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Writes `path` atomically: `write` fills a buffered writer on a temporary sibling file, which then replaces
/// `path` (or the file a symbolic link `path` points to). A character device or FIFO is written through.
/// Returns the closure's error (or an I/O error) and leaves any existing `path` unchanged on failure.
pub fn write_atomic<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let target = resolve_links(path)?;
    if is_stream(&target) {
        return write_through(&target, write);
    }
    let tmp = Temporary::new(&target);
    let result = (|| {
        let file = File::create(tmp.path())?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    result.and_then(|()| tmp.rename_to(&target))
}

/// The file `path` names after following symbolic links (up to 40, as the kernel does); `path` itself
/// when it is not a link or does not exist.
pub fn resolve_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// Refuses a destination that a temporary file cannot be renamed over without destroying it: a
/// character device, a FIFO or a socket (after following links). The writers that must write whole before
/// they replace (a recording, a fitted posture) call it before any work; [`Temporary::rename_to`] refuses
/// such a destination again, whoever calls it.
pub fn ensure_replaceable(path: &Path) -> io::Result<()> {
    let target = resolve_links(path)?;
    if is_stream(&target) {
        return Err(io::Error::other(format!(
            "{} is a character device, a FIFO or a socket: this output is made whole in a temporary file and renamed over its destination, which would replace the device; write it to a regular file",
            path.display()
        )));
    }
    Ok(())
}

/// Whether `path` is a character device, a FIFO or a socket: a stream to write into, not a file to replace.
pub fn is_stream(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    fs::metadata(path).is_ok_and(|m| {
        let t = m.file_type();
        t.is_char_device() || t.is_fifo() || t.is_socket()
    })
}

fn write_through<F>(path: &Path, write: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut out = BufWriter::new(OpenOptions::new().write(true).open(path)?);
    write(&mut out)?;
    out.flush()
}

/// A registered temporary file beside a destination: removed when dropped unless renamed over it.
pub struct Temporary {
    path: PathBuf,
}

impl Temporary {
    /// Registers `dir/.name.<pid>.tmp` beside `destination` (nothing is created yet).
    pub fn new(destination: &Path) -> Temporary {
        let path = temporary_sibling(destination);
        if let Ok(mut v) = IN_FLIGHT.lock() {
            v.push(path.clone());
        }
        Temporary { path }
    }

    /// The temporary file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Renames the temporary file over `destination` (it is removed when the rename fails). A device, a
    /// FIFO or a socket is never replaced ([`ensure_replaceable`]).
    pub fn rename_to(self, destination: &Path) -> io::Result<()> {
        ensure_replaceable(destination)?;
        fs::rename(&self.path, destination)
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        // After a successful rename there is nothing left to remove; otherwise the partial file goes.
        let _ = fs::remove_file(&self.path);
        if let Ok(mut v) = IN_FLIGHT.lock() {
            v.retain(|p| p != &self.path);
        }
    }
}

/// Removes every temporary file still being written (for a SIGINT/SIGTERM handler: the process is about
/// to exit, and a half-written hidden file must not stay behind).
pub fn remove_temporaries() {
    if let Ok(v) = IN_FLIGHT.lock() {
        for p in v.iter() {
            let _ = fs::remove_file(p);
        }
    }
}

/// `dir/.name.<pid>.tmp`: hidden, unique per process, in the same directory as the destination (so
/// the final rename is atomic). Writers that cannot go through [`write_atomic`] (rerun's file sink) use it
/// through [`Temporary`].
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_destination_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        fs::write(&path, "old").unwrap();
        let err = write_atomic(&path, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("boom"))
        });
        assert!(err.is_err());
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(
            fs::read_dir(dir.path()).unwrap().count(),
            1,
            "temporary file removed"
        );
    }

    #[test]
    fn a_symbolic_link_is_followed_and_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_atomic(&link, |w| w.write_all(b"new")).unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[test]
    fn a_device_is_written_through_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        write_atomic(Path::new("/dev/null"), |w| w.write_all(b"x")).unwrap();
        assert!(fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device());
        let e = write_atomic(Path::new("/dev/full"), |w| w.write_all(&[0; 100_000]));
        assert!(e.is_err(), "a full device reports the error");
        assert!(fs::metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device());
    }

    #[test]
    fn a_fifo_is_written_through() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo on this machine: nothing to check
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
        };
        write_atomic(&fifo, |w| w.write_all(b"through")).unwrap();
        assert_eq!(reader.join().unwrap(), "through");
        use std::os::unix::fs::FileTypeExt;
        assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }

    #[test]
    fn a_device_or_fifo_is_never_renamed_over() {
        let dir = tempfile::tempdir().unwrap();
        let tmp = Temporary::new(Path::new("/dev/null"));
        assert!(ensure_replaceable(Path::new("/dev/null")).is_err());
        // The temporary sibling would be in /dev: not created here, only the refusal is checked.
        let e = tmp.rename_to(Path::new("/dev/null")).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        assert!(ensure_replaceable(&dir.path().join("new.rrd")).is_ok());
    }

    #[test]
    fn temporaries_in_flight_are_registered_until_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let tmp = Temporary::new(&dir.path().join("big.csv"));
        let path = tmp.path().to_path_buf();
        fs::write(&path, "partial").unwrap();
        // What the interrupt handler removes (not called here: it would remove the other tests' files).
        assert!(IN_FLIGHT.lock().unwrap().contains(&path));
        drop(tmp);
        assert!(!path.exists());
        assert!(!IN_FLIGHT.lock().unwrap().contains(&path));
    }

    #[test]
    fn successful_write_replaces_destination() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_atomic(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
    }
}
