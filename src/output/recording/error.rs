//! Why a recording could not be written.

use std::path::PathBuf;

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// A file-system operation failed (the cause is the error's `source`, not repeated in its message).
    #[error("cannot write the recording {}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The rerun SDK reported an error.
    #[error("cannot write the recording {}: rerun: {message}", path.display())]
    Rerun {
        /// The destination.
        path: PathBuf,
        /// Rerun's message.
        message: String,
    },
    /// The data do not fit the model (or there are none).
    #[error("cannot record {}: {message}", path.display())]
    Invalid {
        /// The destination.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
