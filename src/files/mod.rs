//! The one writer of every file relieflab produces (pictures, sheets, baked maps, media,
//! golden images, and later EXR and CSV): nothing that was there is lost.
//!
//! - [`Output::check`] validates a path **before** any work is done: a known extension for
//!   what is being written, not an existing folder, a parent folder that exists or can be
//!   made, and a folder we may write into.
//! - [`Output::write`] writes the bytes to a temporary file in the same folder and renames
//!   it over the target only when every byte is on disk, so a full disk or a crash leaves
//!   the previous file as it was (and no half-written file that looks whole).
//!
//! It also holds the one reader of files from outside ([`read_bounded`]: regular files of
//! bounded size, never a device or a pipe), the one rule for what a user's name-or-path argument means
//! ([`lookup`]): paths first, names second; the cache folder ([`cache_dir`]); and the
//! viewer's file watch ([`Watch`]). A host without a disk installs its files as a built-in
//! tree ([`embedded`]), which the readers and [`is_dir`], [`is_file`], [`list_dir`] consult
//! first.

use std::path::{Path, PathBuf};

pub mod embedded;
mod input;
mod lookup;
mod nearest;
mod output;
mod shown;
mod watch;

pub use embedded::{is_dir, is_file, list_dir};
pub use input::{read_bounded, read_text, ReadError, MAX_BINARY_BYTES, MAX_TEXT_BYTES};
pub use lookup::{cache_dir, describe, lookup, Named};
pub use nearest::{did_you_mean, nearest};
pub use output::{ensure_dir, png_bytes, write_all, write_bytes, write_png, Existing, Output};
pub use shown::shown;
pub use watch::{Wake, Watch};

/// A file format relieflab writes, known by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    /// OpenEXR, 32-bit float RGBA (the `hit` output).
    Exr,
    Obj,
    /// Comma-separated values (the bench's rows).
    Csv,
    /// Markdown text (the bench's Table 1).
    Md,
    /// An animated GIF (`render --orbit`, `--sweep`: a slide that moves).
    Gif,
    /// A self-contained HTML page (`relieflab report`).
    Html,
    /// JUnit XML (`relieflab check --junit`).
    Xml,
    /// JSON (`relieflab check --json`).
    Json,
}

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Exr => "exr",
            Format::Obj => "obj",
            Format::Csv => "csv",
            Format::Md => "md",
            Format::Gif => "gif",
            Format::Html => "html",
            Format::Xml => "xml",
            Format::Json => "json",
        }
    }

    pub(crate) fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        [
            Format::Png,
            Format::Exr,
            Format::Obj,
            Format::Csv,
            Format::Md,
            Format::Gif,
            Format::Html,
            Format::Xml,
            Format::Json,
        ]
        .into_iter()
        .find(|f| f.extension() == ext)
    }
}

/// What can go wrong with an output path. Every message names the path.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct OutputError {
    pub path: PathBuf,
    pub message: String,
}

pub(crate) fn error(path: &Path, message: impl Into<String>) -> OutputError {
    OutputError { path: path.to_owned(), message: message.into() }
}

/// A fresh, empty folder for one unit test.
#[cfg(test)]
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relieflab-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
