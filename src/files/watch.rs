//! The viewer's hot reload: files followed for changes (natively with `notify`; elsewhere
//! by polling, which [`Watch::dirty`] then always asks for).

#[cfg(feature = "native")]
use std::path::Path;
use std::path::PathBuf;

/// Files followed for changes with `notify` (inotify on Linux): the viewer's hot reload.
///
/// Each file's folder is watched, not the file itself, so that editors which save by writing
/// a new file and renaming it over the old one are followed too. An event on a followed file
/// marks the watch dirty until [`Watch::clear`]; `wake` (if any) is called from notify's
/// thread on each such event, to wake an event loop. Where the system refuses a watch (no
/// inotify, its limit reached), [`Watch::dirty`] is always true and the caller compares
/// contents every time it asks — polling, as a fallback.
pub struct Watch {
    watcher: Option<Watcher>,
    dirty: std::sync::Arc<std::sync::atomic::AtomicBool>,
    /// Why watching failed, when it did.
    pub error: Option<String>,
}

#[cfg(feature = "native")]
type Watcher = notify::RecommendedWatcher;
#[cfg(not(feature = "native"))]
type Watcher = ();

/// Called on notify's thread when a followed file changes.
pub type Wake = std::sync::Arc<dyn Fn() + Send + Sync>;

impl Watch {
    pub fn new(files: &[PathBuf], wake: Option<Wake>) -> Watch {
        let dirty = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        match start(files, wake, dirty.clone()) {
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

/// Follows `files` with notify, setting `dirty` (and calling `wake`) on each change.
#[cfg(feature = "native")]
fn start(
    files: &[PathBuf],
    wake: Option<Wake>,
    dirty: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> Result<Watcher, String> {
    use notify::Watcher;
    use std::sync::atomic::Ordering;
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
    let handler = move |event: notify::Result<notify::Event>| {
        let Ok(event) = event else { return };
        if event.kind.is_access() {
            return;
        }
        if event.paths.iter().filter_map(|p| key(p)).any(|k| followed.contains(&k)) {
            dirty.store(true, Ordering::SeqCst);
            if let Some(wake) = &wake {
                wake();
            }
        }
    };
    let mut watcher = notify::recommended_watcher(handler).map_err(|e| e.to_string())?;
    for dir in &folders {
        watcher.watch(dir, notify::RecursiveMode::NonRecursive).map_err(|e| e.to_string())?;
    }
    Ok(watcher)
}

/// Without the native build there is nothing to watch with: the caller polls.
#[cfg(not(feature = "native"))]
fn start(
    _files: &[PathBuf],
    _wake: Option<Wake>,
    _dirty: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> Result<Watcher, String> {
    Err("file watching needs the native build".into())
}
