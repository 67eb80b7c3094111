//! The one reader of files from outside: a regular file of bounded size, read whole. A
//! device (`/dev/zero`), a FIFO or a folder named where a file is expected is refused at
//! once, never read until memory runs out or forever.

use std::io::Read;
use std::path::Path;

/// The most bytes a text input may have: a shader, a manifest, a script.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// The most bytes a binary input may have: an image, a mesh, a DDS texture.
pub const MAX_BINARY_BYTES: u64 = 1 << 30;

/// Why a file was not read, in words; `kind` is the I/O error's, for callers that tell a
/// missing file from a broken one.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}")]
pub struct ReadError {
    pub kind: std::io::ErrorKind,
    pub message: String,
}

/// The bytes of `path`, a regular file of at most `limit` bytes.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let io = |e: std::io::Error| ReadError {
        kind: e.kind(),
        message: format!("cannot read: {}", super::describe(&e)),
    };
    let refuse = |message: String| ReadError { kind: std::io::ErrorKind::InvalidInput, message };
    if let Some(bytes) = super::embedded::file(path) {
        if bytes.len() as u64 > limit {
            return Err(refuse(format!("is {} bytes; at most {limit} are read", bytes.len())));
        }
        return Ok(bytes.to_vec());
    }
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.is_dir() {
        return Err(refuse("is a folder, not a file".into()));
    }
    if !meta.is_file() {
        return Err(refuse("is not a regular file (a device or a pipe): not read".into()));
    }
    if meta.len() > limit {
        return Err(refuse(format!("is {} bytes; at most {limit} are read", meta.len())));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path).map_err(io)?.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(refuse(format!("grew past {limit} bytes while being read")));
    }
    Ok(bytes)
}

/// [`read_bounded`] at [`MAX_TEXT_BYTES`], as UTF-8 text.
pub fn read_text(path: &Path) -> Result<String, ReadError> {
    let bytes = read_bounded(path, MAX_TEXT_BYTES)?;
    String::from_utf8(bytes)
        .map_err(|_| ReadError { kind: std::io::ErrorKind::InvalidData, message: "is not UTF-8 text".into() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_devices_and_large_files_are_refused_and_files_are_read() {
        let dir = crate::files::scratch("read-bounded");
        let file = dir.join("a.txt");
        std::fs::write(&file, "héllo").unwrap();
        assert_eq!(read_text(&file).unwrap(), "héllo");
        assert!(read_bounded(&file, 3).unwrap_err().message.contains("at most 3"));
        assert!(read_bounded(&dir, 10).unwrap_err().message.contains("folder"));
        #[cfg(unix)]
        assert!(read_bounded(Path::new("/dev/zero"), 10).unwrap_err().message.contains("not a regular file"));
        let missing = read_bounded(&dir.join("none"), 10).unwrap_err();
        assert_eq!(missing.kind, std::io::ErrorKind::NotFound);
        std::fs::write(&file, [0xff, 0xfe]).unwrap();
        assert!(read_text(&file).unwrap_err().message.contains("UTF-8"));
    }
}
