//! The writer: a checked path, a temporary file renamed over the target.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{describe, error, Format, OutputError};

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
    /// Writes `frames` as an animated GIF that loops, each shown `delay_ms`.
    pub fn write_gif(&self, frames: &[image::RgbaImage], delay_ms: u32) -> Result<(), OutputError> {
        let mut bytes = Vec::new();
        {
            let mut encoder = image::codecs::gif::GifEncoder::new_with_speed(&mut bytes, 10);
            encoder
                .set_repeat(image::codecs::gif::Repeat::Infinite)
                .map_err(|e| error(&self.path, format!("cannot encode GIF: {e}")))?;
            let delay = image::Delay::from_numer_denom_ms(delay_ms, 1);
            let frames = frames.iter().map(|f| image::Frame::from_parts(f.clone(), 0, 0, delay));
            encoder
                .encode_frames(frames)
                .map_err(|e| error(&self.path, format!("cannot encode GIF: {e}")))?;
        }
        self.write(&bytes)
    }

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

/// Whether [`write_all`] may replace files that are already there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// A file already at a target stops the whole batch before anything is written.
    Keep,
    /// Files already there are replaced (the folder is the program's own output).
    Replace,
}

/// Writes several files as one: every target is checked first (a folder, or with
/// [`Existing::Keep`] a file already there, stops the batch before anything is written),
/// each is written to a temporary file, and only when all are written are they renamed
/// into place. On any failure nothing of the batch is left: temporary files are removed,
/// and so are the files it had already put where none was.
pub fn write_all(files: &[(PathBuf, Vec<u8>)], existing: Existing) -> Result<(), OutputError> {
    let mut made: Vec<PathBuf> = Vec::new();
    let result = write_batch(files, existing, &mut made);
    if result.is_err() {
        // The folders the batch made, deepest first, where they are empty again.
        for dir in made.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
    result
}

fn write_batch(
    files: &[(PathBuf, Vec<u8>)],
    existing: Existing,
    made: &mut Vec<PathBuf>,
) -> Result<(), OutputError> {
    for (k, (path, _)) in files.iter().enumerate() {
        if path.is_dir() {
            return Err(error(path, "is a folder: nothing was written"));
        }
        if existing == Existing::Keep && (path.exists() || path.is_symlink()) {
            return Err(error(
                path,
                "exists already and this run did not write it: nothing was written (remove it, \
                 choose another name, or give --force to replace it)",
            ));
        }
        if files[..k].iter().any(|(p, _)| p == path) {
            return Err(error(path, "would be written twice by one batch: nothing was written"));
        }
        let mut missing: Vec<PathBuf> = parent(path)
            .ancestors()
            .filter(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_owned)
            .collect();
        missing.reverse();
        ensure_dir(parent(path))?;
        made.extend(missing);
    }
    let mut temporaries: Vec<PathBuf> = Vec::new();
    let clean = |temporaries: &[PathBuf]| {
        for t in temporaries {
            let _ = std::fs::remove_file(t);
        }
    };
    for (path, bytes) in files {
        let tmp = temporary(path);
        let written = (|| {
            let mut file = std::fs::File::create(&tmp)?;
            file.write_all(bytes)?;
            file.sync_all()
        })();
        temporaries.push(tmp);
        if let Err(e) = written {
            clean(&temporaries);
            return Err(error(path, format!("cannot write: {}; nothing was written", describe(&e))));
        }
    }
    let mut placed: Vec<&Path> = Vec::new();
    for ((path, _), tmp) in files.iter().zip(&temporaries) {
        let new = !path.exists();
        if let Err(e) = std::fs::rename(tmp, path) {
            clean(&temporaries);
            for p in &placed {
                let _ = std::fs::remove_file(p);
            }
            return Err(error(path, format!("cannot write: {}; nothing was written", describe(&e))));
        }
        if new {
            placed.push(path);
        }
    }
    Ok(())
}

/// `dir/.name.<pid>.tmp`: same folder (so rename is atomic), hidden, per process.
fn temporary(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let dir = parent(path);
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::scratch;

    #[test]
    fn a_batch_is_written_whole_or_not_at_all() {
        let dir = scratch("write-all");
        let (a, b) = (dir.join("a.txt"), dir.join("sub/b.txt"));
        write_all(&[(a.clone(), b"1".to_vec()), (b.clone(), b"2".to_vec())], Existing::Keep).unwrap();
        assert_eq!(std::fs::read(&b).unwrap(), b"2");
        // `a` exists: with Keep nothing of the batch is written, not even the new file.
        let c = dir.join("c.txt");
        let e = write_all(&[(c.clone(), b"3".to_vec()), (a.clone(), b"4".to_vec())], Existing::Keep);
        assert!(e.unwrap_err().to_string().contains("exists already"));
        assert!(!c.exists());
        assert_eq!(std::fs::read(&a).unwrap(), b"1");
        // A folder as a target stops it too; Replace replaces.
        std::fs::create_dir_all(dir.join("d.txt")).unwrap();
        assert!(write_all(&[(c.clone(), vec![]), (dir.join("d.txt"), vec![])], Existing::Replace).is_err());
        assert!(!c.exists());
        write_all(&[(a.clone(), b"5".to_vec())], Existing::Replace).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"5");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
        assert!(left.iter().all(|n| !n.to_string_lossy().ends_with(".tmp")), "{left:?}");
    }
    use crate::files::Format;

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
    fn a_parent_that_is_a_file_is_named() {
        let dir = scratch("parent");
        std::fs::write(dir.join("file"), b"x").unwrap();
        let e = Output::check(&dir.join("file/out.png"), &[Format::Png]).unwrap_err().to_string();
        assert!(e.contains("is a file, not a folder"), "{e}");
    }
}
