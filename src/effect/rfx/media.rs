//! Media a workspace names: found near it on this machine, or replaced by stand-ins; models
//! mapped onto the built-ins.

use std::path::{Path, PathBuf};

/// Where a media file a workspace names is on this machine: the path as written (Windows
/// separators turned), relative to the workspace; else a file of the same name, in any
/// letter case (Windows paths are case-blind), in the workspace's folder or the folder above
/// it, each with its subfolders two deep — where repositories keep the media
/// that RenderMonkey found at `..\..\Media\Textures\` or `C:\Program Files\…`. The
/// path as written when nothing is found (the caller says it is missing).
///
/// A workspace is a file from anywhere: what it names is read only from inside its folder's
/// tree or the folder above it (RenderMonkey's `..\Media` convention). A path that lands
/// elsewhere — absolute, climbing out with `..`, or through a link — is `Err` with where it
/// led, and nothing of it is read.
pub(super) fn find_media(workspace_dir: &Path, file: &str) -> Result<PathBuf, PathBuf> {
    let found = search_media(workspace_dir, file);
    if !found.exists() {
        return Ok(found);
    }
    let dir = if workspace_dir.as_os_str().is_empty() { Path::new(".") } else { workspace_dir };
    let own = std::fs::canonicalize(dir).ok();
    // The folder above, when the workspace's own folder has one that is not `/`.
    let above = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .and_then(|p| std::fs::canonicalize(p).ok())
        .filter(|p| p.parent().is_some());
    let real = std::fs::canonicalize(&found).map_err(|_| found.clone())?;
    let allowed = [own, above];
    if allowed.iter().flatten().any(|root| real.starts_with(root)) {
        Ok(found)
    } else {
        Err(real)
    }
}

/// [`find_media`]'s search, before the path is confined.
fn search_media(workspace_dir: &Path, file: &str) -> PathBuf {
    let workspace_dir = if workspace_dir.as_os_str().is_empty() { Path::new(".") } else { workspace_dir };
    let written = workspace_dir.join(file.replace('\\', "/"));
    if file.is_empty() || written.is_file() {
        return written;
    }
    let Some(name) = file.rsplit(['\\', '/']).next().filter(|n| !n.is_empty()) else {
        return written;
    };
    let listing = |d: &Path| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(d)
            .map(|r| r.flatten().take(4096).map(|e| e.path()).collect())
            .unwrap_or_default();
        v.sort();
        v
    };
    let named = |p: &PathBuf| {
        p.is_file() && p.file_name().is_some_and(|n| n.to_string_lossy().eq_ignore_ascii_case(name))
    };
    // Breadth first, two deep, each folder listed once: the workspace's folder, then the one
    // above it (at most 512 folders a tree, 1024 in all).
    let mut searched = 0;
    let mut search = |top: &Path, skip: Option<&Path>| -> Option<PathBuf> {
        let mut queue = vec![(top.to_owned(), 0)];
        let mut k = 0;
        while k < queue.len() && searched < 1024 {
            let (folder, depth) = queue[k].clone();
            k += 1;
            searched += 1;
            let entries = listing(&folder);
            if let Some(found) = entries.iter().find(|p| named(p)) {
                return Some(found.clone());
            }
            if depth < 2 {
                for p in entries {
                    if queue.len() < 512 && p.is_dir() && Some(p.as_path()) != skip {
                        queue.push((p, depth + 1));
                    }
                }
            }
        }
        None
    };
    if let Some(found) = search(workspace_dir, None) {
        return found;
    }
    if let Some(parent) = workspace_dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        if let Some(found) = search(parent, Some(workspace_dir)) {
            return found;
        }
    }
    written
}

/// Our built-in model for a RenderMonkey model file.
pub(super) fn model_for(file: &str, workspace_dir: &Path, warnings: &mut Vec<String>) -> String {
    // The file itself when it is beside the workspace (even RenderMonkey's own Teapot.3ds:
    // then it is the very mesh), checked now so that a broken one is a warning, not a
    // failure later.
    let beside = match find_media(workspace_dir, file) {
        Ok(path) => path,
        Err(outside) => {
            warnings.push(format!(
                "model `{file}` leads to {}, outside the workspace's folders: not read",
                outside.display()
            ));
            PathBuf::new()
        }
    };
    let loadable =
        ["obj", "3ds"].iter().any(|x| beside.extension().is_some_and(|e| e.eq_ignore_ascii_case(x)));
    let mut broken = None;
    if loadable && beside.is_file() {
        match crate::assets::resolve_model(&beside.to_string_lossy()) {
            Ok(_) => return beside.to_string_lossy().into_owned(),
            Err(e) => broken = Some(e.to_string()),
        }
    }
    let base = file.rsplit(['\\', '/']).next().unwrap_or(file);
    let stem = base.rsplit_once('.').map_or(base, |(s, _)| s).to_ascii_lowercase();
    let builtin = match stem.as_str() {
        s if s.contains("sphere") => "sphere",
        s if s.contains("teapot") => "teapot",
        s if s.contains("torus") => "torus",
        s if s.contains("cube") => "cube",
        s if s.contains("screenalignedquad") || s.contains("quad") => "plane",
        s if s.contains("disc") || s.contains("plane") || s.contains("terrain") => "plane",
        _ => {
            warnings.push(match broken {
                Some(e) => format!("model `{file}`: {e}: drawn on the sphere"),
                None => format!("model `{file}` is not a RenderMonkey built-in relieflab has, nor an .obj or .3ds beside the workspace: drawn on the sphere"),
            });
            return "sphere".to_owned();
        }
    };
    if let Some(e) = broken {
        warnings.push(format!("model `{file}`: {e}: drawn on the built-in {builtin}"));
    }
    builtin.to_owned()
}

/// `img` as PNG bytes (empty if encoding failed, which an in-memory RGBA8 image does not).
pub(super) fn png(img: &image::RgbaImage) -> Vec<u8> {
    crate::files::png_bytes(img.as_raw(), img.width(), img.height(), image::ExtendedColorType::Rgba8)
        .unwrap_or_default()
}

/// A stand-in texture: a grey checker (2D; cube and 3D samplers get one too, noted).
pub(super) fn checker() -> Vec<u8> {
    let img = image::RgbaImage::from_fn(64, 64, |x, y| {
        if (x / 8 + y / 8) % 2 == 0 {
            image::Rgba([200, 200, 200, 255])
        } else {
            image::Rgba([90, 90, 100, 255])
        }
    });
    png(&img)
}

/// The shader with the import's comment after its `#version` (drivers want `#version` on
/// the first line; blank lines before it are dropped), compiled as leniently as
/// RenderMonkey's drivers did:
/// - a shader without `#version`, or with `#version 110`, is GLSL 1.20, which accepts what
///   those drivers did and a strict 1.10 compiler refuses (implicit int-to-float
///   conversions, `5 * PI`); 1.20 keeps all of 1.10;
/// - a shader that calls `texture2DLod` and its kin without enabling
///   `GL_ARB_shader_texture_lod` has it enabled;
/// - an `es` shader is GLSL ES 1.00 (`#version 100`) whatever its first line said: the
///   harness runs it on desktop GL ([`crate::gl::legacy`]).
pub(super) fn with_header(header: &str, code: &str, es: bool) -> String {
    let trimmed = code.trim_start();
    let declared = trimmed.starts_with("#version");
    let (version, rest) =
        if declared { trimmed.split_once('\n').unwrap_or((trimmed, "")) } else { ("", code) };
    let version = version.trim();
    let lod = !es && needs_texture_lod(rest);
    let lod_line = if lod { "#extension GL_ARB_shader_texture_lod : enable\n" } else { "" };
    let lod_note =
        if lod { "// (texture2DLod without its extension: GL_ARB_shader_texture_lod enabled)\n" } else { "" };
    match (es, declared) {
        (true, _) => format!(
            "#version 100\n{header}// (an OpenGL ES shader: compiled as GLSL ES 1.00{})\n{rest}",
            if declared { format!(", not as its `{version}` said") } else { String::new() }
        ),
        (false, true) if version.split_whitespace().nth(1) == Some("110") => format!(
            "#version 120\n{lod_line}{header}// (the workspace says `{version}`: compiled as GLSL 1.20, which keeps \
             all of 1.10 and accepts what RenderMonkey's drivers did)\n{lod_note}{rest}"
        ),
        (false, true) => format!("{version}\n{lod_line}{header}{lod_note}{rest}"),
        (false, false) => format!(
            "#version 120\n{lod_line}{header}// (no #version in the workspace: compiled as GLSL 1.20, as RenderMonkey's drivers did)\n{lod_note}{code}"
        ),
    }
}

/// Whether `code` calls an explicit-LOD lookup (`texture2DLod`, `texture2DGradARB`, …)
/// without enabling `GL_ARB_shader_texture_lod`, which a fragment shader needs for them.
fn needs_texture_lod(code: &str) -> bool {
    let text = crate::gl::glsl::strip_comments(code);
    let calls =
        ["texture2DLod", "texture2DProjLod", "textureCubeLod", "texture2DGradARB", "textureCubeGradARB"]
            .iter()
            .any(|f| crate::gl::glsl::find_token(&text, f).is_some());
    calls && !text.contains("GL_ARB_shader_texture_lod")
}

/// Whether `code` is written in GLSL ES: it uses precision statements or qualifiers, which
/// desktop GLSL before 1.30 does not have (from 1.30 on they are legal and mean nothing).
pub(super) fn es_syntax(code: &str) -> bool {
    let text = crate::gl::glsl::strip_comments(code);
    let desktop_130 = text.trim_start().strip_prefix("#version").is_some_and(|v| {
        let mut words = v.split_whitespace();
        let number: u32 = words.next().and_then(|n| n.parse().ok()).unwrap_or(0);
        number >= 130 && words.next() != Some("es")
    });
    !desktop_130
        && ["precision", "lowp", "mediump", "highp"]
            .iter()
            .any(|w| crate::gl::glsl::find_token(&text, w).is_some())
}

/// A stand-in cube map: a 6:1 strip of faces (+X −X +Y −Y +Z −Z), each its own colour
/// with a grid, so that reflections and refractions visibly turn with the view.
pub(super) fn cube_strip() -> Vec<u8> {
    const COLOURS: [[u8; 3]; 6] =
        [[200, 80, 70], [70, 160, 200], [230, 220, 200], [90, 80, 60], [120, 190, 90], [170, 110, 200]];
    let n = 64u32;
    let img = image::RgbaImage::from_fn(6 * n, n, |x, y| {
        let c = COLOURS[(x / n) as usize];
        let line = (x % n) % 16 == 0 || y % 16 == 0;
        let k = if line { 0.6 } else { 1.0 };
        image::Rgba([(c[0] as f32 * k) as u8, (c[1] as f32 * k) as u8, (c[2] as f32 * k) as u8, 255])
    });
    png(&img)
}
