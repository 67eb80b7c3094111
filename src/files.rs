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
//! It also holds the one rule for what a user's name-or-path argument means
//! ([`lookup`]): paths first, names second.

use std::io::Write;
use std::path::{Path, PathBuf};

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
}

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Exr => "exr",
            Format::Obj => "obj",
            Format::Csv => "csv",
            Format::Md => "md",
        }
    }

    fn of(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        [Format::Png, Format::Exr, Format::Obj, Format::Csv, Format::Md]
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

fn error(path: &Path, message: impl Into<String>) -> OutputError {
    OutputError { path: path.to_owned(), message: message.into() }
}

/// A checked output path: where a file of a known format may be written.
#[derive(Debug, Clone)]
pub struct Output {
    path: PathBuf,
    format: Format,
}

impl Output {
    /// Checks `path` for a file in one of `formats` (by extension), creating its parent
    /// folder when missing. Call it before rendering, so a bad path costs nothing.
    pub fn check(path: &Path, formats: &[Format]) -> Result<Output, OutputError> {
        let names = || formats.iter().map(|f| format!(".{}", f.extension())).collect::<Vec<_>>().join(", ");
        if path.as_os_str().is_empty() {
            return Err(error(
                path,
                format!("the output path is empty; give a file name ending in {}", names()),
            ));
        }
        if path.is_dir() {
            return Err(error(path, format!("is a folder; give a file name ending in {}", names())));
        }
        let format = match Format::of(path) {
            Some(f) if formats.contains(&f) => f,
            _ => {
                let found = path
                    .extension()
                    .map(|e| format!("`.{}`", e.to_string_lossy()))
                    .unwrap_or_else(|| "no extension".into());
                return Err(error(
                    path,
                    format!("cannot write this format ({found}); relieflab writes {} here", names()),
                ));
            }
        };
        let dir = parent(path);
        ensure_dir(dir)?;
        // Writable? Create and remove a probe file, the same way the real write will.
        let probe = temporary(path);
        std::fs::File::create(&probe)
            .map_err(|e| error(dir, format!("cannot write into this folder: {}", describe(&e))))?;
        let _ = std::fs::remove_file(&probe);
        Ok(Output { path: path.to_owned(), format })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn format(&self) -> Format {
        self.format
    }

    /// Writes `bytes` to a temporary file beside the target, flushes it to disk and renames
    /// it over the target. On any failure the temporary file is removed and the target is
    /// untouched.
    pub fn write(&self, bytes: &[u8]) -> Result<(), OutputError> {
        write_bytes(&self.path, bytes)
    }

    /// Encodes RGBA32F pixels (top row first) as OpenEXR and writes them.
    pub fn write_exr(&self, width: u32, height: u32, rgba: &[f32]) -> Result<(), OutputError> {
        use image::ImageEncoder;
        let raw: Vec<u8> = rgba.iter().flat_map(|f| f.to_ne_bytes()).collect();
        let mut bytes = std::io::Cursor::new(Vec::new());
        image::codecs::openexr::OpenExrEncoder::new(&mut bytes)
            .write_image(&raw, width, height, image::ExtendedColorType::Rgba32F)
            .map_err(|e| error(&self.path, format!("cannot encode OpenEXR: {e}")))?;
        self.write(bytes.get_ref())
    }

    /// Encodes `image` as PNG and writes it.
    pub fn write_png(&self, image: &image::RgbaImage) -> Result<(), OutputError> {
        self.write(&png_bytes(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )?)
    }
}

/// Writes `bytes` to `path` as [`Output::write`] does (a temporary file renamed over the
/// target; the target untouched on failure), for files of any kind (an imported
/// technique's shaders and manifest).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temporary(path);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        error(path, format!("cannot write: {}; the previous file, if any, is unchanged", describe(&e)))
    })
}

/// Checks and writes in one call: for outputs that are known good (media, goldens, a
/// folder the caller already checked).
pub fn write_png(path: &Path, image: &image::RgbaImage) -> Result<(), OutputError> {
    Output::check(path, &[Format::Png])?.write_png(image)
}

/// PNG bytes of raw pixels of `color` type.
pub fn png_bytes(
    raw: &[u8],
    width: u32,
    height: u32,
    color: image::ExtendedColorType,
) -> Result<Vec<u8>, OutputError> {
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(raw, width, height, color)
        .map_err(|e| error(Path::new("<png>"), format!("cannot encode PNG: {e}")))?;
    Ok(bytes)
}

/// Checks that `dir` is a folder relieflab can write into, creating it when missing.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    if dir.as_os_str().is_empty() {
        return Ok(());
    }
    if dir.exists() && !dir.is_dir() {
        return Err(error(dir, "is a file, not a folder"));
    }
    std::fs::create_dir_all(dir).map_err(|e| error(dir, format!("cannot create folder: {}", describe(&e))))
}

fn parent(path: &Path) -> &Path {
    path.parent().unwrap_or(Path::new(""))
}

/// `dir/.name.<pid>.tmp`: same folder (so rename is atomic), hidden, per process.
fn temporary(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let dir = parent(path);
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

/// An I/O error in words a user can act on.
pub fn describe(e: &std::io::Error) -> String {
    use std::io::ErrorKind::*;
    match e.kind() {
        PermissionDenied => "permission denied".into(),
        NotFound => "no such file or folder".into(),
        StorageFull => "the disk is full".into(),
        ReadOnlyFilesystem => "the file system is read-only".into(),
        _ => e.to_string(),
    }
}

/// What an argument such as `--material X` names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Named<'a> {
    /// `X` (relative to the base folder) exists on disk.
    Path(PathBuf),
    /// `X` does not exist as a path and looks like a name: a built-in to look up.
    Name(&'a str),
}

/// Paths first, names second: `arg` is a path when it exists relative to `base` (the
/// working folder for the command line, a technique's folder for its manifest), otherwise
/// a name. Empty text, and text that can only be a path (`a/b`, `.`) that does not
/// exist, are errors that say so.
pub fn lookup<'a>(arg: &'a str, base: &Path) -> Result<Named<'a>, String> {
    if arg.trim().is_empty() {
        return Err("the name is empty".into());
    }
    let path = base.join(arg);
    if std::fs::symlink_metadata(&path).is_ok() {
        return Ok(Named::Path(path));
    }
    if arg.contains(['/', '\\']) || arg == "." || arg == ".." {
        return Err(format!("{}: no such file or folder", path.display()));
    }
    Ok(Named::Name(arg))
}

/// relieflab's cache folder: `$RELIEFLAB_CACHE` (empty: no cache), else
/// `$XDG_CACHE_HOME/relieflab`, else `~/.cache/relieflab`.
pub fn cache_dir() -> Option<PathBuf> {
    match std::env::var_os("RELIEFLAB_CACHE") {
        Some(d) if d.is_empty() => None,
        Some(d) => Some(PathBuf::from(d)),
        None => std::env::var_os("XDG_CACHE_HOME")
            .filter(|d| !d.is_empty())
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .map(|d| d.join("relieflab")),
    }
}

/// Files followed for changes with `notify` (inotify on Linux): the viewer's hot reload.
///
/// Each file's folder is watched, not the file itself, so that editors which save by writing
/// a new file and renaming it over the old one are followed too. An event on a followed file
/// marks the watch dirty until [`Watch::clear`]; `wake` (if any) is called from notify's
/// thread on each such event, to wake an event loop. Where the system refuses a watch (no
/// inotify, its limit reached), [`Watch::dirty`] is always true and the caller compares
/// contents every time it asks — polling, as a fallback.
pub struct Watch {
    watcher: Option<notify::RecommendedWatcher>,
    dirty: std::sync::Arc<std::sync::atomic::AtomicBool>,
    /// Why watching failed, when it did.
    pub error: Option<String>,
}

/// Called on notify's thread when a followed file changes.
pub type Wake = std::sync::Arc<dyn Fn() + Send + Sync>;

impl Watch {
    pub fn new(files: &[PathBuf], wake: Option<Wake>) -> Watch {
        use notify::Watcher;
        use std::sync::atomic::{AtomicBool, Ordering};
        let dirty = std::sync::Arc::new(AtomicBool::new(false));
        // Compared by folder (canonical) and file name: the file itself may be gone (a rename
        // in progress) when its event arrives.
        let key = |p: &Path| -> Option<(PathBuf, std::ffi::OsString)> {
            let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            Some((std::fs::canonicalize(dir).ok()?, p.file_name()?.to_owned()))
        };
        let followed: Vec<_> = files.iter().filter_map(|f| key(f)).collect();
        let mut folders: Vec<PathBuf> = followed.iter().map(|(d, _)| d.clone()).collect();
        folders.sort();
        folders.dedup();
        let flag = dirty.clone();
        let handler = move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            if event.kind.is_access() {
                return;
            }
            if event.paths.iter().filter_map(|p| key(p)).any(|k| followed.contains(&k)) {
                flag.store(true, Ordering::SeqCst);
                if let Some(wake) = &wake {
                    wake();
                }
            }
        };
        let watcher = notify::recommended_watcher(handler).and_then(|mut w| {
            for dir in &folders {
                w.watch(dir, notify::RecursiveMode::NonRecursive)?;
            }
            Ok(w)
        });
        match watcher {
            Ok(w) => Watch { watcher: Some(w), dirty, error: None },
            Err(e) => Watch {
                watcher: None,
                dirty,
                error: Some(format!("cannot watch files ({e}); polling instead")),
            },
        }
    }

    /// Whether a followed file may have changed since [`Watch::clear`].
    pub fn dirty(&self) -> bool {
        self.watcher.is_none() || self.dirty.load(std::sync::atomic::Ordering::SeqCst)
    }

    /// Whether notify is doing the watching (false: polling).
    pub fn is_watching(&self) -> bool {
        self.watcher.is_some()
    }

    pub fn clear(&self) {
        self.dirty.store(false, std::sync::atomic::Ordering::SeqCst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("relieflab-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_bad_extension_or_a_folder_is_refused_before_anything_is_written() {
        let dir = scratch("ext");
        let keep = dir.join("keep.exr");
        std::fs::write(&keep, b"precious").unwrap();
        let e = Output::check(&keep, &[Format::Png]).unwrap_err().to_string();
        assert!(e.contains("keep.exr") && e.contains("`.exr`") && e.contains(".png"), "{e}");
        assert_eq!(std::fs::read(&keep).unwrap(), b"precious");
        let e = Output::check(&dir, &[Format::Png]).unwrap_err().to_string();
        assert!(e.contains("is a folder"), "{e}");
        let e = Output::check(Path::new(""), &[Format::Png]).unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn a_write_replaces_the_file_whole_and_leaves_no_temporary() {
        let dir = scratch("write");
        let path = dir.join("sub/out.png");
        let out = Output::check(&path, &[Format::Png]).unwrap();
        out.write(b"one").unwrap();
        out.write(b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> =
            std::fs::read_dir(dir.join("sub")).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let dir = scratch("failed");
        let path = dir.join("keep.png");
        std::fs::write(&path, b"old").unwrap();
        let out = Output::check(&path, &[Format::Png]).unwrap();
        // Block the temporary file's place with a folder: the write must fail cleanly.
        std::fs::create_dir(temporary(&path)).unwrap();
        let e = out.write(b"new").unwrap_err().to_string();
        assert!(e.contains("keep.png") && e.contains("unchanged"), "{e}");
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
    }

    #[test]
    fn paths_first_then_names() {
        let dir = scratch("lookup");
        std::fs::create_dir(dir.join("bricks")).unwrap();
        assert_eq!(lookup("bricks", &dir), Ok(Named::Path(dir.join("bricks"))));
        assert_eq!(lookup("tiles", &dir), Ok(Named::Name("tiles")));
        assert!(lookup("", &dir).unwrap_err().contains("empty"));
        assert!(lookup("no/such", &dir).unwrap_err().contains("no such file or folder"));
        assert!(matches!(lookup(".", &dir), Ok(Named::Path(_))));
    }

    #[test]
    fn a_parent_that_is_a_file_is_named() {
        let dir = scratch("parent");
        std::fs::write(dir.join("file"), b"x").unwrap();
        let e = Output::check(&dir.join("file/out.png"), &[Format::Png]).unwrap_err().to_string();
        assert!(e.contains("is a file, not a folder"), "{e}");
    }
}
