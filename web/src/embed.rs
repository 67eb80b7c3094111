//! `glsl/` and `media/` built into the `.wasm` and installed as the core's built-in files
//! (`relieflab::files::embedded`) under the root the core looks in: every path the core
//! builds names the same file as in a checkout.

use std::path::{Path, PathBuf};

use include_dir::{include_dir, Dir};

static GLSL: Dir<'static> = include_dir!("$CARGO_MANIFEST_DIR/../glsl");
static MEDIA: Dir<'static> = include_dir!("$CARGO_MANIFEST_DIR/../media");

/// Installs the built-in tree (once).
pub fn install() {
    let mut files = Vec::new();
    collect(&GLSL, Path::new("glsl"), &mut files);
    collect(&MEDIA, Path::new("media"), &mut files);
    relieflab::files::embedded::install(&relieflab::assets::root(), files);
}

/// Every file under `dir` (whose paths are relative to the included folder) under `top`.
fn collect(dir: &'static Dir<'static>, top: &Path, out: &mut Vec<(PathBuf, &'static [u8])>) {
    for file in dir.files() {
        out.push((top.join(file.path()), file.contents()));
    }
    for sub in dir.dirs() {
        collect(sub, top, out);
    }
}
