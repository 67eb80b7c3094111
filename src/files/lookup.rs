//! What a user's name-or-path argument means, I/O errors in words, the cache folder.

use std::path::{Path, PathBuf};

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
    if super::embedded::exists(&path) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::scratch;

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
}
