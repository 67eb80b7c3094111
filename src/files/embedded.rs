//! Files built into the program, for a host without a disk (the browser build embeds
//! `glsl/` and `media/`): a read-only tree installed once, which the readers here consult
//! before the disk. Natively nothing is installed and every call goes to the disk.
//!
//! The tree is installed under [`crate::assets::root`], so every path the core builds
//! (`root/glsl/relief/relief.frag`, `root/media/materials/bricks/height.png`) means the
//! same file on both hosts.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static TREE: OnceLock<BTreeMap<PathBuf, &'static [u8]>> = OnceLock::new();

/// Installs `files` (paths relative to `root`) as the built-in tree. Only the first call
/// installs; it says whether this one did.
pub fn install(root: &Path, files: impl IntoIterator<Item = (PathBuf, &'static [u8])>) -> bool {
    let tree = files.into_iter().map(|(path, bytes)| (root.join(path), bytes)).collect();
    TREE.set(tree).is_ok()
}

/// The built-in file at `path`, if one is installed there.
pub(super) fn file(path: &Path) -> Option<&'static [u8]> {
    TREE.get()?.get(&normal(path)).copied()
}

/// Whether a built-in file lies under `path`.
fn holds_dir(path: &Path) -> bool {
    let dir = normal(path);
    TREE.get()
        .is_some_and(|t| t.range(dir.clone()..).next().is_some_and(|(p, _)| p != &dir && p.starts_with(&dir)))
}

/// `a/./b` as `a/b` (the core joins `.` where a user gave it).
fn normal(path: &Path) -> PathBuf {
    path.components().filter(|c| !matches!(c, std::path::Component::CurDir)).collect()
}

/// Whether `path` is a folder: a built-in one, or one on the disk.
pub fn is_dir(path: &Path) -> bool {
    holds_dir(path) || path.is_dir()
}

/// Whether `path` is a file: a built-in one, or one on the disk.
pub fn is_file(path: &Path) -> bool {
    file(path).is_some() || path.is_file()
}

/// Whether anything is at `path` (a link counts, even a broken one).
pub fn exists(path: &Path) -> bool {
    file(path).is_some() || holds_dir(path) || std::fs::symlink_metadata(path).is_ok()
}

/// The entries of the folder `dir` (files and folders, full paths, sorted): the built-in
/// tree's where it holds `dir`, else the disk's.
pub fn list_dir(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    if holds_dir(dir) {
        let dir = normal(dir);
        let tree = TREE.get().expect("holds_dir saw the tree");
        // The files under `dir` follow it in the tree's order, each child's together.
        let mut entries: Vec<PathBuf> = tree
            .range(dir.clone()..)
            .map_while(|(p, _)| Some(dir.join(p.strip_prefix(&dir).ok()?.components().next()?)))
            .collect();
        entries.dedup();
        return Ok(entries);
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?.flatten().map(|e| e.path()).collect();
    entries.sort();
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_and_files_of_a_tree() {
        // The tree is process-wide and installed once: this test is the only one to install
        // it, under a root no other test reads.
        let root = Path::new("/nonexistent/relieflab-embedded");
        install(
            root,
            [
                (PathBuf::from("glsl/relief/relief.frag"), b"frag".as_slice()),
                (PathBuf::from("glsl/relief/technique.toml"), b"toml".as_slice()),
                (PathBuf::from("glsl/pom/pom.frag"), b"pom".as_slice()),
            ],
        );
        assert!(is_dir(&root.join("glsl")));
        assert!(is_dir(&root.join("./glsl/relief")));
        assert!(!is_dir(&root.join("glsl/relief/relief.frag")));
        assert!(!is_dir(&root.join("glsl/reli")), "a prefix of a name is not a folder");
        assert!(is_file(&root.join("glsl/pom/pom.frag")));
        assert!(!is_file(&root.join("glsl/pom")));
        assert_eq!(
            list_dir(&root.join("glsl")).unwrap(),
            vec![root.join("glsl/pom"), root.join("glsl/relief")]
        );
        assert_eq!(super::super::read_bounded(&root.join("glsl/relief/relief.frag"), 100).unwrap(), b"frag");
        let big = super::super::read_bounded(&root.join("glsl/relief/relief.frag"), 2).unwrap_err();
        assert!(big.message.contains("at most 2"), "{}", big.message);
        assert!(list_dir(&root.join("media")).is_err());
    }
}
