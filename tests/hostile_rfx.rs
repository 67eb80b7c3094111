//! Workspaces made to hurt, written by the tests themselves: nothing outside a workspace's
//! folders reaches the import, a file that only looks like an image is not copied, names
//! cannot write keys into the manifest, and deep nesting, entity floods, pipes and devices
//! end in a clear error at once.

mod common;

use relieflab::effect::rfx;

/// A one-pass workspace whose texture variable names `file` and whose effect is `name`.
fn workspace(name: &str, file: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<RENDER_MONKEY>
 <RmEffectWorkspace NAME="ws" XML_VERSION="RenderMonkey 1.82">
  <RmOpenGLEffect NAME="{name}">
   <Rm2DTextureVariable NAME="Tex" FILE_NAME="{file}"/>
   <RmGLPass NAME="P" PASS_INDEX="0">
    <RmGLShader NAME="v" PIXEL_SHADER="FALSE"><RmShaderCode><![CDATA[#version 110
void main() {{ gl_Position = ftransform(); gl_TexCoord[0] = gl_MultiTexCoord0; }}]]></RmShaderCode></RmGLShader>
    <RmGLShader NAME="f" PIXEL_SHADER="TRUE"><RmShaderCode><![CDATA[#version 110
uniform sampler2D Tex;
void main() {{ gl_FragColor = texture2D(Tex, gl_TexCoord[0].xy); }}]]></RmShaderCode></RmGLShader>
    <RmTextureObject NAME="Tex"><RmTextureReference NAME="Tex"/></RmTextureObject>
   </RmGLPass>
  </RmOpenGLEffect>
 </RmEffectWorkspace>
</RENDER_MONKEY>
"#
    )
}

/// A PNG whose bytes are easy to recognise.
fn secret_png(path: &std::path::Path) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(3, 5, image::Rgba([1, 2, 3, 4]));
    img.save(path).unwrap();
    std::fs::read(path).unwrap()
}

#[test]
fn nothing_outside_the_workspace_folders_is_read() {
    let dir = common::scratch("hostile-outside");
    // The workspace lives two folders down; the secret sits beside the tree, outside both
    // the workspace's folder and the folder above it.
    let ws_dir = dir.join("projects/ws");
    std::fs::create_dir_all(&ws_dir).unwrap();
    std::fs::create_dir_all(dir.join("secret")).unwrap();
    let secret = secret_png(&dir.join("secret/key.png"));
    for (k, file) in [
        "../../secret/key.png".to_owned(),
        "..\\..\\secret\\key.png".to_owned(),
        dir.join("secret/key.png").display().to_string(),
    ]
    .iter()
    .enumerate()
    {
        let path = ws_dir.join(format!("w{k}.rfx"));
        std::fs::write(&path, workspace("E", file)).unwrap();
        let ws = rfx::read(&path).unwrap();
        let e = &ws.effects[0];
        assert!(e.files.iter().all(|(_, bytes)| *bytes != secret), "{file}: the secret was copied");
        assert!(
            e.warnings.iter().any(|w| w.contains("outside the workspace's folders")),
            "{file}: {:?}",
            e.warnings
        );
    }
    // A link inside the tree that points out of it is refused the same way.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(dir.join("secret/key.png"), ws_dir.join("link.png")).unwrap();
        let path = ws_dir.join("link.rfx");
        std::fs::write(&path, workspace("E", "link.png")).unwrap();
        let e = &rfx::read(&path).unwrap().effects[0];
        assert!(e.files.iter().all(|(_, bytes)| *bytes != secret), "the link's target was copied");
    }
    // The folder above the workspace's is RenderMonkey's media convention: read from.
    std::fs::copy(dir.join("secret/key.png"), dir.join("projects/shared.png")).unwrap();
    let path = ws_dir.join("above.rfx");
    std::fs::write(&path, workspace("E", "..\\shared.png")).unwrap();
    let e = &rfx::read(&path).unwrap().effects[0];
    assert!(e.files.iter().any(|(n, _)| n == "tex.png"), "{:?}", e.warnings);
}

#[test]
fn a_file_that_only_looks_like_an_image_is_not_copied() {
    let dir = common::scratch("hostile-text");
    let text = b"password=hunter2\n".repeat(10);
    std::fs::write(dir.join("notes.tga"), &text).unwrap();
    let path = dir.join("w.rfx");
    std::fs::write(&path, workspace("E", "notes.tga")).unwrap();
    let e = &rfx::read(&path).unwrap().effects[0];
    assert!(e.files.iter().all(|(_, bytes)| !bytes.windows(8).any(|w| w == b"hunter2\n")));
    assert!(
        e.files.iter().any(|(n, _)| n == "tex.standin.png"),
        "{:?}",
        e.files.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
}

#[test]
fn names_cannot_write_keys_into_the_manifest() {
    let dir = common::scratch("hostile-names");
    let path = dir.join("w.rfx");
    let name = "E&#10;file = &quot;/elsewhere/secret.png&quot;&#10;[x]";
    std::fs::write(&path, workspace(name, "")).unwrap();
    let ws = rfx::read(&path).unwrap();
    let out = dir.join("out");
    let folders = rfx::write(&ws, &out).unwrap();
    let toml = std::fs::read_to_string(folders[0].join("technique.toml")).unwrap();
    let manifest = relieflab::effect::manifest::Manifest::from_toml(&toml).unwrap();
    assert!(manifest.name.contains("/elsewhere/secret.png"), "the name is kept as text: {}", manifest.name);
    assert!(manifest.textures.values().all(|t| t.source.file.as_deref() != Some("/elsewhere/secret.png")));
    relieflab::effect::manifest::load(&folders[0]).unwrap();
}

#[test]
fn floods_depth_pipes_and_devices_end_in_a_clear_error() {
    let dir = common::scratch("hostile-size");
    let deep = dir.join("deep.rfx");
    std::fs::write(
        &deep,
        format!("<RENDER_MONKEY>{}{}</RENDER_MONKEY>", "<a>".repeat(15_000), "</a>".repeat(15_000)),
    )
    .unwrap();
    let e = rfx::read(&deep).unwrap_err().to_string();
    assert!(e.contains("too deeply nested"), "{e}");
    let flood = dir.join("flood.rfx");
    let big = "x".repeat(1 << 20);
    let uses = "&big;".repeat(2000);
    std::fs::write(
        &flood,
        format!("<!DOCTYPE R [<!ENTITY big \"{big}\">]><RENDER_MONKEY>{uses}</RENDER_MONKEY>"),
    )
    .unwrap();
    let e = rfx::read(&flood).unwrap_err().to_string();
    assert!(e.contains("entities expand"), "{e}");
    for device in ["/dev/zero", "/dev/urandom"] {
        if std::path::Path::new(device).exists() {
            let e = rfx::read(std::path::Path::new(device)).unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
    }
    #[cfg(unix)]
    {
        let fifo = dir.join("pipe.rfx");
        if std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
            let e = rfx::read(&fifo).unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
    }
}

#[test]
fn passes_and_workspaces_whose_names_sanitise_alike_all_survive() {
    let dir = common::scratch("hostile-same");
    // Two passes, `P/0` and `P_0`: each keeps its own shader code.
    let one = workspace("E", "");
    let two =
        one.replacen("<RmGLPass NAME=\"P\" PASS_INDEX=\"0\">", "<RmGLPass NAME=\"P/0\" PASS_INDEX=\"0\">", 1);
    let second_pass = two[two.find("<RmGLPass").unwrap()..two.find("</RmGLPass>").unwrap() + 11]
        .replace("NAME=\"P/0\" PASS_INDEX=\"0\"", "NAME=\"P_0\" PASS_INDEX=\"1\"")
        .replace("gl_FragColor = texture2D", "gl_FragColor = 0.5 * texture2D");
    let both = two.replace("</RmGLPass>", &format!("</RmGLPass>{second_pass}"));
    let path = dir.join("passes.rfx");
    std::fs::write(&path, &both).unwrap();
    let e = &rfx::read(&path).unwrap().effects[0];
    let frags: Vec<&(String, Vec<u8>)> = e.files.iter().filter(|(n, _)| n.ends_with(".frag")).collect();
    assert_eq!(frags.len(), 2, "{:?}", e.files.iter().map(|f| &f.0).collect::<Vec<_>>());
    assert_ne!(frags[0].0, frags[1].0);
    assert!(frags.iter().any(|(_, b)| String::from_utf8_lossy(b).contains("0.5 * texture2D")));
    // Three workspaces of one name in two folders: three technique folders.
    for (sub, file) in [("a", "same.rfx"), ("b", "same.rfx"), ("b", "Same.rfx")] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        std::fs::write(dir.join(sub).join(file), workspace(&format!("{sub}{file}"), "")).unwrap();
    }
    let out = dir.join("out");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .arg("import")
        .args(["a/same.rfx", "b/same.rfx", "b/Same.rfx"].map(|p| dir.join(p)))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let mut folders: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    folders.sort();
    assert_eq!(folders.len(), 3, "{folders:?}");
}

#[test]
fn import_exits_non_zero_when_an_input_fails_or_nothing_is_imported() {
    let dir = common::scratch("hostile-exit");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_relieflab"))
            .arg("import")
            .args(args)
            .arg("--out")
            .arg(dir.join("out"))
            .output()
            .unwrap();
        (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let missing = dir.join("missing.rfx");
    let (ok, err) = run(&[missing.to_str().unwrap()]);
    assert!(!ok && err.contains("could not be read"), "{err}");
    std::fs::write(dir.join("empty.rfx"), "").unwrap();
    let (ok, err) = run(&[dir.join("empty.rfx").to_str().unwrap()]);
    assert!(!ok && err.contains("failed"), "{err}");
    let directx = common::root().join("tests/fixtures/rfx/directx_only.rfx");
    let (ok, err) = run(&[directx.to_str().unwrap()]);
    assert!(!ok && err.contains("no OpenGL effect was imported"), "{err}");
    let good = dir.join("good.rfx");
    std::fs::write(&good, workspace("E", "")).unwrap();
    let (ok, err) = run(&[good.to_str().unwrap(), "--require", "nan"]);
    assert!(!ok && err.contains("a share from 0 to 1"), "{err}");
    let (ok, err) = run(&[good.to_str().unwrap(), "--require", "0.5"]);
    assert!(!ok && err.contains("give --render"), "{err}");
    let (ok, err) = run(&[good.to_str().unwrap()]);
    assert!(ok, "{err}");
}

fn relieflab(args: &[&str], dir: &std::path::Path) -> (bool, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    (out.status.success(), text)
}

/// Every file under `dir`, relative, sorted.
fn tree(dir: &std::path::Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
        }
    }
    out.sort();
    out
}

#[test]
fn export_overwrites_nothing_it_did_not_write_and_leaves_nothing_on_failure() {
    let dir = common::scratch("hostile-export");
    // An unrelated file where a texture would go: the export stops before writing anything.
    std::fs::write(dir.join("mine_color_map.png"), b"my own file").unwrap();
    let (ok, text) = relieflab(&["export", "-t", "relief", "-o", "mine.rfx"], &dir);
    assert!(!ok && text.contains("exists already"), "{text}");
    assert_eq!(std::fs::read(dir.join("mine_color_map.png")).unwrap(), b"my own file");
    assert_eq!(tree(&dir), ["mine_color_map.png"], "nothing else was written");
    // The workspace's path is a folder: an error, and no texture left behind.
    std::fs::create_dir_all(dir.join("folder.rfx")).unwrap();
    let (ok, text) = relieflab(&["export", "-t", "relief", "-o", "folder.rfx"], &dir);
    assert!(!ok && text.contains("folder"), "{text}");
    assert_eq!(tree(&dir), ["folder.rfx", "mine_color_map.png"]);
    // A fresh name works; the same again refuses, --force replaces what is there.
    let (ok, text) = relieflab(&["export", "-t", "relief", "-o", "sub/new.rfx"], &dir);
    assert!(ok, "{text}");
    assert!(dir.join("sub/new.rfx").is_file() && dir.join("sub/new_color_map.png").is_file());
    let (ok, text) = relieflab(&["export", "-t", "relief", "-o", "sub/new.rfx"], &dir);
    assert!(!ok && text.contains("--force"), "{text}");
    let (ok, text) = relieflab(&["export", "-t", "relief", "-o", "sub/new.rfx", "--force"], &dir);
    assert!(ok, "{text}");
    assert!(tree(&dir).iter().all(|f| !f.ends_with(".tmp")), "{:?}", tree(&dir));
}

#[test]
fn export_writes_xml_its_import_reads_whatever_the_names_hold() {
    // A technique whose name holds a NUL, `--` and a newline, and whose pass maps a stream:
    // the workspace parses, the names survive as far as XML can hold them, the map travels.
    let dir = common::scratch("hostile-export-names");
    let tech = dir.join("tech");
    std::fs::create_dir_all(&tech).unwrap();
    std::fs::write(
        tech.join("t.vert"),
        "#version 110\nattribute vec4 Vertex;\nvoid main() { gl_Position = gl_ModelViewProjectionMatrix * Vertex; }\n",
    )
    .unwrap();
    std::fs::write(
        tech.join("t.frag"),
        "#version 110\nvoid main() { gl_FragColor = vec4(1.0, 0.5, 0.0, 1.0); }\n",
    )
    .unwrap();
    std::fs::write(
        tech.join("technique.toml"),
        "name = \"a\\u0000b -- c---\\nd\"\nsection = \"x\"\npaper = \"p\"\nsummary = \"s\"\nmodel = \"sphere\"\n\
         vertex = \"t.vert\"\nfragment = \"t.frag\"\n[streams]\nVertex = \"position\"\n",
    )
    .unwrap();
    let (ok, text) = relieflab(&["export", "-t", tech.to_str().unwrap(), "-o", "n.rfx"], &dir);
    assert!(ok, "{text}");
    let xml = std::fs::read_to_string(dir.join("n.rfx")).unwrap();
    assert!(!xml.contains('\0'));
    let ws = rfx::read(&dir.join("n.rfx")).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    let e = &ws.effects[0];
    assert!(e.name.starts_with("ab -- c---"), "{:?}", e.name);
    let manifest =
        String::from_utf8_lossy(&e.files.iter().find(|(n, _)| n == "technique.toml").unwrap().1).into_owned();
    assert!(manifest.contains("Vertex = \"position\""), "the stream map travels:\n{manifest}");
    assert!(e.warnings.iter().all(|w| !w.contains("Vertex")), "{:?}", e.warnings);
}

#[test]
fn out_of_range_numbers_and_long_names_are_said_and_survived() {
    let dir = common::scratch("hostile-numbers");
    let long = "N".repeat(5000);
    let ws = format!(
        r#"<RENDER_MONKEY><RmEffectWorkspace NAME="ws">
  <RmOpenGLEffect NAME="{long}">
   <RmIntegerVariable NAME="Count" VALUE="99999997952"/>
   <RmRenderableTexture NAME="Big" WIDTH="100000" HEIGHT="-5" USE_VIEWPORT_DIMENSIONS="TRUE" WIDTH_RATIO="1000" HEIGHT_RATIO="NaN"/>
   <RmGLPass NAME="{long}" PASS_INDEX="0">
    <RmRenderTarget NAME="Big" RENDER_TO_SCREEN="FALSE"/>
    <RmGLShader PIXEL_SHADER="FALSE"><RmShaderCode><![CDATA[void main() {{ gl_Position = ftransform(); }}]]></RmShaderCode></RmGLShader>
    <RmGLShader PIXEL_SHADER="TRUE"><RmShaderCode><![CDATA[uniform int Count;
void main() {{ gl_FragColor = vec4(float(Count > 0)); }}]]></RmShaderCode></RmGLShader>
   </RmGLPass>
   <RmGLPass NAME="Show" PASS_INDEX="1">
    <RmGLShader PIXEL_SHADER="FALSE"><RmShaderCode><![CDATA[void main() {{ gl_Position = ftransform(); gl_TexCoord[0] = gl_MultiTexCoord0; }}]]></RmShaderCode></RmGLShader>
    <RmGLShader PIXEL_SHADER="TRUE"><RmShaderCode><![CDATA[uniform sampler2D Big;
void main() {{ gl_FragColor = texture2D(Big, gl_TexCoord[0].xy); }}]]></RmShaderCode></RmGLShader>
    <RmTextureObject NAME="Big"><RmTextureReference NAME="Big"/></RmTextureObject>
   </RmGLPass>
  </RmOpenGLEffect>
 </RmEffectWorkspace></RENDER_MONKEY>"#
    );
    let path = dir.join("numbers.rfx");
    std::fs::write(&path, ws).unwrap();
    let e = &rfx::read(&path).unwrap().effects[0];
    let said = |what: &str| e.warnings.iter().any(|w| w.contains(what));
    for value in ["99999997952", "`100000`", "`-5`", "`1000`", "`NaN`"] {
        assert!(said(value), "{value} is not named: {:?}", e.warnings);
    }
    assert!(e.id.len() <= rfx::MAX_NAME && e.files.iter().all(|(n, _)| n.len() < 160), "{}", e.id);
    let manifest =
        String::from_utf8_lossy(&e.files.iter().find(|(n, _)| n == "technique.toml").unwrap().1).into_owned();
    assert!(manifest.contains("default = 2147483647"), "{manifest}");
    // Imported and rendered with the rest of a batch: the long name neither stops it nor
    // leaves a folder half written.
    std::fs::write(dir.join("good.rfx"), workspace("Good", "")).unwrap();
    let (ok, text) = relieflab(
        &[
            "import",
            path.to_str().unwrap(),
            dir.join("good.rfx").to_str().unwrap(),
            "--out",
            "out",
            "--render",
        ],
        &dir,
    );
    assert!(ok, "{text}");
    assert!(text.contains("2 rendered"), "{text}");
    // An imported effect has the colour output only: asked for hits, it says so.
    let folder = dir.join("out/good/good");
    let (ok, text) =
        relieflab(&["render", "-t", folder.to_str().unwrap(), "--output", "hit", "-o", "hit.exr"], &dir);
    assert!(!ok && text.contains("only the colour output"), "{text}");
    assert!(!dir.join("hit.exr").exists());
}

#[cfg(unix)]
#[test]
fn devices_and_pipes_as_a_model_or_a_shader_end_at_once_with_a_clear_error() {
    let dir = common::scratch("hostile-devices");
    let fifo = dir.join("x.obj");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for model in ["/dev/zero", fifo.to_str().unwrap()] {
        let started = std::time::Instant::now();
        let (ok, text) = relieflab(&["render", "-t", "bump", "--model", model, "-o", "m.png"], &dir);
        assert!(!ok && text.contains("not a regular file"), "{model}: {text}");
        assert!(started.elapsed().as_secs() < 30, "{model}: took {:?}", started.elapsed());
    }
    // A technique whose fragment shader is a pipe.
    let tech = dir.join("tech");
    std::fs::create_dir_all(&tech).unwrap();
    std::fs::write(tech.join("t.vert"), "#version 110\nvoid main() { gl_Position = ftransform(); }\n")
        .unwrap();
    assert!(std::process::Command::new("mkfifo").arg(tech.join("t.frag")).status().unwrap().success());
    std::fs::write(
        tech.join("technique.toml"),
        "name = \"t\"\nsection = \"x\"\npaper = \"p\"\nsummary = \"s\"\nvertex = \"t.vert\"\nfragment = \"t.frag\"\n",
    )
    .unwrap();
    let (ok, text) = relieflab(&["render", "-t", tech.to_str().unwrap(), "-o", "t.png"], &dir);
    assert!(!ok && text.contains("t.frag") && text.contains("not a regular file"), "{text}");
}
