//! The one error type of the commands, and which of its kinds are the user's (exit code 2)
//! and which are I/O or internal failures (exit code 1).

use crate::common::IoError;
use crate::record::StoreError;
use crate::report::ReportError;
use crate::scene::{ParamError, SetupError};
use crate::study::{PhysicsCheck, RunError, StudyError};

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A study or suite file (or a kept copy) with a bad key or value: the user's.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A scene parameter the scene cannot accept (`--set key=value`): the user's.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A run refused before it started (bad parameters): the user's.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// A bad command-line value (`--shard`, `--snapshot`, `--metrics`, `--out`): the user's.
    #[error("{0}")]
    Usage(String),
    /// Stored runs of other physics than this binary's, and neither `--rerun-stale` nor
    /// `--keep-stale`: the user's choice to make.
    #[error(transparent)]
    OtherPhysics(#[from] PhysicsCheck),
    /// A run record could not be written: I/O.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A table, figure or report could not be written: I/O.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// Another file could not be read or written: I/O.
    #[error(transparent)]
    Io(#[from] IoError),
}

impl Error {
    /// Whether the user can fix it by changing their input (exit code 2); otherwise it is an
    /// I/O or internal failure (exit code 1).
    pub fn is_user_error(&self) -> bool {
        matches!(
            self,
            Error::Study(_)
                | Error::Param(_)
                | Error::Setup(_)
                | Error::Usage(_)
                | Error::OtherPhysics(_)
        )
    }
}

impl From<RunError> for Error {
    fn from(e: RunError) -> Error {
        match e {
            RunError::Store(s) => Error::Store(s),
            RunError::Study(s) => Error::Study(s),
            RunError::OtherPhysics(c) => Error::OtherPhysics(c),
        }
    }
}
