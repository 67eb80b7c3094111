//! The bad-input corpus: what a new user might type or hand over, each case run through
//! the real binary. Every case asserts the exit status, that nothing panicked, what the
//! message names (the file, option or key and the problem), that the message is said
//! once, and that a picture which was already at the output path is byte for byte as it
//! was.
//!
//! Fixtures are made here, in a scratch folder: materials with broken, mislabelled,
//! oversized and mismatched images; OBJ files with every kind of syntax and geometry
//! fault; a project root whose `glsl/` holds broken techniques beside good ones.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use image::{Rgba, RgbaImage};

/// How a case must end.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exit {
    /// Refused: non-zero status.
    Fails,
    /// Accepted (the input is odd but usable); warnings may be printed.
    Succeeds,
}

struct Case {
    name: &'static str,
    args: Vec<String>,
    /// `RELIEFLAB_ROOT` for this case (the broken-techniques root), if any.
    root: Option<PathBuf>,
    exit: Exit,
    /// Each must appear in stderr.
    says: Vec<String>,
    /// Each must appear in stderr exactly once.
    once: Vec<String>,
}

fn case(name: &'static str, exit: Exit, args: &[&str], says: &[&str]) -> Case {
    Case {
        name,
        args: args.iter().map(|s| s.to_string()).collect(),
        root: None,
        exit,
        says: says.iter().map(|s| s.to_string()).collect(),
        once: Vec::new(),
    }
}

impl Case {
    fn root(mut self, root: &Path) -> Case {
        self.root = Some(root.to_owned());
        self
    }

    fn once(mut self, text: &str) -> Case {
        self.once.push(text.to_owned());
        self
    }
}

/// The scratch world every case runs in.
struct World {
    dir: PathBuf,
    /// A picture that was there before; no failing case may touch it.
    keep: PathBuf,
    keep_bytes: Vec<u8>,
}

impl World {
    fn new(test: &str) -> World {
        let dir = common::scratch(test);
        let keep = dir.join("keep.png");
        let picture = RgbaImage::from_fn(8, 8, |x, y| Rgba([x as u8 * 30, y as u8 * 30, 99, 255]));
        picture.save(&keep).unwrap();
        let keep_bytes = std::fs::read(&keep).unwrap();
        // A second pre-existing file under a name the program cannot write.
        std::fs::write(dir.join("keep.exr"), b"an EXR the user cares about").unwrap();
        World { dir, keep, keep_bytes }
    }

    fn path(&self, name: &str) -> String {
        self.dir.join(name).to_str().unwrap().to_owned()
    }

    /// Runs every case, collecting all failures into one report.
    fn run(&self, cases: Vec<Case>) {
        assert!(!cases.is_empty());
        let mut problems = Vec::new();
        for case in &cases {
            let mut command = Command::new(env!("CARGO_BIN_EXE_relieflab"));
            command.args(&case.args).current_dir(&self.dir);
            command.env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
            match &case.root {
                Some(root) => command.env("RELIEFLAB_ROOT", root),
                None => command.env_remove("RELIEFLAB_ROOT"),
            };
            let out = command.output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr).into_owned();
            let mut fail =
                |what: String| problems.push(format!("[{}] {what}\n--- stderr:\n{err}", case.name));
            let succeeded = out.status.success();
            if succeeded != (case.exit == Exit::Succeeds) {
                fail(format!("expected {:?}, exit status {:?}", case.exit, out.status.code()));
            }
            if !succeeded && out.status.code() != Some(1) && out.status.code() != Some(2) {
                fail(format!("exit status {:?} (a crash?)", out.status.code()));
            }
            if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
                fail("panicked".into());
            }
            for text in &case.says {
                if !err.contains(text.as_str()) {
                    fail(format!("stderr does not say `{text}`"));
                }
            }
            for text in &case.once {
                let n = err.matches(text.as_str()).count();
                if n != 1 {
                    fail(format!("`{text}` is said {n} times, not once"));
                }
            }
            if !succeeded && err.trim().is_empty() {
                fail("failed without a message".into());
            }
            if std::fs::read(&self.keep).ok().as_deref() != Some(self.keep_bytes.as_slice()) {
                fail("keep.png was changed".into());
                let _ = std::fs::write(&self.keep, &self.keep_bytes);
            }
            if std::fs::read(self.dir.join("keep.exr")).ok().as_deref()
                != Some(b"an EXR the user cares about".as_slice())
            {
                fail("keep.exr was changed".into());
                let _ = std::fs::write(self.dir.join("keep.exr"), b"an EXR the user cares about");
            }
        }
        assert!(
            problems.is_empty(),
            "{} of {} cases failed:\n\n{}",
            problems.len(),
            cases.len(),
            problems.join("\n\n")
        );
        eprintln!("{} cases passed", cases.len());
    }
}

fn render_args(world: &World, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> =
        ["render", "-t", "bump", "--size", "32", "-o"].iter().map(|s| s.to_string()).collect();
    args.push(world.path("keep.png"));
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

fn render_case(world: &World, name: &'static str, extra: &[&str], says: &[&str]) -> Case {
    let mut c = case(name, Exit::Fails, &[], says);
    c.args = render_args(world, extra);
    c
}

#[test]
fn output_paths_are_checked_before_rendering_and_nothing_is_destroyed() {
    let w = World::new("bad-outputs");
    std::fs::create_dir_all(w.dir.join("adir")).unwrap();
    std::fs::write(w.dir.join("afile"), b"x").unwrap();
    let exr = w.path("keep.exr");
    let cases = vec![
        case(
            "render -o existing .exr",
            Exit::Fails,
            &["render", "-t", "bump", "-o", &exr],
            &["keep.exr", "`.exr`", ".png"],
        ),
        case("render -o .jpg", Exit::Fails, &["render", "-t", "bump", "-o", "x.jpg"], &["x.jpg", "`.jpg`"]),
        case(
            "render -o no extension",
            Exit::Fails,
            &["render", "-t", "bump", "-o", "picture"],
            &["picture", "no extension"],
        ),
        case(
            "render -o a folder",
            Exit::Fails,
            &["render", "-t", "bump", "-o", "adir"],
            &["adir", "is a folder"],
        ),
        case("render -o empty", Exit::Fails, &["render", "-t", "bump", "-o", ""], &["--out"]),
        case(
            "render -o inside a file",
            Exit::Fails,
            &["render", "-t", "bump", "-o", "afile/x.png"],
            &["afile", "is a file, not a folder"],
        ),
        case(
            "bake -o .jpg",
            Exit::Fails,
            &["bake", "normal", "tiles", "-o", "normal.jpg"],
            &["normal.jpg", "`.jpg`"],
        ),
        case(
            "sheet --out a file",
            Exit::Fails,
            &["sheet", "--out", "afile", "--size", "32"],
            &["afile", "is a file, not a folder"],
        ),
        case(
            "show --screenshot .jpg",
            Exit::Fails,
            &["show", "-t", "bump", "--frames", "1", "--screenshot", "s.jpg"],
            &["s.jpg", "`.jpg`"],
        ),
        case(
            "show --screenshot without --frames",
            Exit::Fails,
            &["show", "-t", "bump", "--screenshot", "s.png"],
            &["--frames"],
        ),
        // A failing render never reaches the file: the old picture stays.
        render_case(
            &w,
            "render over keep.png with a bad variable",
            &["--set", "shininess=nan"],
            &["shininess", "finite"],
        ),
    ];
    w.run(cases);
    assert!(!w.dir.join("x.jpg").exists() && !w.dir.join("normal.jpg").exists());
    // No temporary file is left behind by the checks.
    let leftovers: Vec<_> = std::fs::read_dir(&w.dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn numbers_are_finite_and_in_range_everywhere() {
    let w = World::new("bad-numbers");
    let r = |name, extra: &[&str], says: &[&str]| render_case(&w, name, extra, says);
    let cases = vec![
        r("--yaw nan", &["--yaw", "nan"], &["--yaw", "not a finite number"]),
        r("--yaw inf", &["--yaw", "inf"], &["--yaw", "not a finite number"]),
        r("--pitch inf", &["--pitch", "inf"], &["--pitch", "not a finite number"]),
        r("--pitch 200", &["--pitch", "200"], &["--pitch", "-90 and 90"]),
        r("--distance nan", &["--distance", "nan"], &["--distance", "not a finite number"]),
        r("--distance -1", &["--distance", "-1"], &["--distance must be positive", "-1"]),
        r("--distance 0", &["--distance", "0"], &["--distance must be positive"]),
        r("--yaw words", &["--yaw", "ten"], &["--yaw", "`ten` is not a number"]),
        r("--light nan", &["--light", "nan,0,0"], &["--light", "not a finite number"]),
        r("--light two numbers", &["--light", "1,2"], &["--light", "three numbers", "found 2"]),
        r(
            "--set shininess=nan",
            &["--set", "shininess=nan"],
            &["--set shininess=nan", "not a finite number"],
        ),
        r("--set depth_scale=nan", &["--set", "depth_scale=nan"], &["depth_scale", "not a finite number"]),
        r("--set depth_scale=-inf", &["--set", "depth_scale=-inf"], &["depth_scale", "not a finite number"]),
        r("--set shininess too big", &["--set", "shininess=1e9"], &["shininess", "above the maximum 128"]),
        r(
            "--set ambient one number",
            &["--set", "ambient=0.5"],
            &["ambient", "3 or 4 components", "found 1"],
        ),
        r("--set ambient nan", &["--set", "ambient=0.1,nan,0.1"], &["ambient", "not a finite number"]),
        r("--set unknown variable", &["--set", "gloss=2"], &["no variable `gloss`", "shininess"]),
        r("--set without =", &["--set", "shininess"], &["not name=value"]),
        r("--size 0", &["--size", "0"], &["--size", "got 0"]),
        case(
            "bake --depth-scale nan",
            Exit::Fails,
            &["bake", "normal", "tiles", "--set", "depth_scale=nan", "-o", "n.png"],
            &["depth_scale=nan", "not a finite number"],
        ),
        case(
            "bake --depth-scale -1",
            Exit::Fails,
            &["bake", "normal", "tiles", "--set", "depth_scale=-1", "-o", "n.png"],
            &["depth_scale must be in [0, 10]", "-1"],
        ),
    ];
    w.run(cases);
    // Negative numbers are numbers for every option that takes one.
    let out = w.path("negative.png");
    let ok = Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .args([
            "render", "-t", "bump", "--size", "32", "--yaw", "-30", "--pitch", "-10", "--light", "-3,1,2",
            "-o", &out,
        ])
        .output()
        .unwrap();
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
}

/// Writes a material folder `name` with the given color and height images (raw bytes).
fn material(w: &World, name: &str, color: &[u8], height: &[u8]) -> String {
    let dir = w.dir.join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("color.png"), color).unwrap();
    std::fs::write(dir.join("height.png"), height).unwrap();
    w.path(name)
}

fn png(img: &RgbaImage) -> Vec<u8> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png).unwrap();
    bytes.into_inner()
}

#[test]
fn materials_and_images_say_which_file_and_what_is_wrong() {
    let w = World::new("bad-materials");
    let tile = png(&RgbaImage::from_pixel(16, 16, Rgba([200, 120, 80, 255])));
    let grey = png(&RgbaImage::from_fn(16, 16, |x, _| Rgba([x as u8 * 16, x as u8 * 16, x as u8 * 16, 255])));
    let mut jpeg = std::io::Cursor::new(Vec::new());
    image::DynamicImage::ImageRgba8(RgbaImage::from_pixel(16, 16, Rgba([10, 200, 30, 255])))
        .to_rgb8()
        .write_to(&mut jpeg, image::ImageFormat::Jpeg)
        .unwrap();
    let wide = png(&RgbaImage::from_pixel(70_000, 1, Rgba([1, 2, 3, 255])));
    let garbage = material(&w, "garbage", &tile, b"not a png at all");
    let empty = material(&w, "emptyfile", b"", &grey);
    let gif = material(&w, "gif", b"GIF89a\x10\x00\x10\x00\x00\x00\x00;", &grey);
    let truncated = material(&w, "truncated", &tile[..tile.len() / 2], &grey);
    let jpeg_named_png = material(&w, "jpegnamedpng", jpeg.get_ref(), &grey);
    let too_wide = material(&w, "toowide", &wide, &grey);
    let mismatch = material(&w, "mismatch", &png(&RgbaImage::from_pixel(32, 8, Rgba([9, 9, 9, 255]))), &grey);
    std::fs::create_dir_all(w.dir.join("nocolor")).unwrap();
    std::fs::write(w.dir.join("nocolor/height.png"), &grey).unwrap();
    std::fs::create_dir_all(w.dir.join("dircolor/color.png")).unwrap();
    std::fs::write(w.dir.join("dircolor/height.png"), &grey).unwrap();
    std::fs::write(w.dir.join("plainfile"), b"x").unwrap();
    let r = |name, extra: &[&str], says: &[&str]| render_case(&w, name, extra, says);
    let cases = vec![
        r("height.png is not an image", &["-m", &garbage], &["garbage/height.png", "not an image format"]),
        r("color.png is empty", &["-m", &empty], &["emptyfile/color.png", "empty"]),
        r("color.png is a GIF", &["-m", &gif], &["gif/color.png", "Gif", "PNG, JPEG"]),
        r("color.png is cut short", &["-m", &truncated], &["truncated/color.png", "not a valid Png file"]),
        r(
            "wider than the driver allows",
            &["-m", &too_wide],
            &["toowide/color.png", "70000x1", "GL_MAX_TEXTURE_SIZE"],
        ),
        r("no color.png", &["-m", &w.path("nocolor")], &["nocolor/color.png", "no such file"]),
        r("color.png is a folder", &["-m", &w.path("dircolor")], &["dircolor/color.png", "is a folder"]),
        r(
            "material folder missing",
            &["-m", "./nosuchmaterial"],
            &["--material", "nosuchmaterial", "no such file or folder"],
        ),
        r("material name unknown", &["-m", "marble"], &["unknown material `marble`", "fieldstone"]),
        r("material is a file", &["-m", "plainfile"], &["plainfile", "is a file, not a material folder"]),
        r("material is empty", &["-m", ""], &["--material", "empty"]),
        case(
            "bake a missing material",
            Exit::Fails,
            &["bake", "normal", "nosuch/dir", "-o", "n.png"],
            &["nosuch/dir", "no such file or folder"],
        ),
        {
            let mut c = case("a JPEG named .png loads by its bytes", Exit::Succeeds, &[], &[]);
            c.args = vec![
                "render".into(),
                "-t".into(),
                "bump".into(),
                "--size".into(),
                "32".into(),
                "-m".into(),
                jpeg_named_png,
                "-o".into(),
                w.path("jpeg.png"),
            ];
            c
        },
        {
            let mut c = case(
                "sizes differ: a warning that says how",
                Exit::Succeeds,
                &[],
                &["warning:", "32x8", "16x16", "stretched"],
            );
            c.args = vec![
                "render".into(),
                "-t".into(),
                "bump".into(),
                "--size".into(),
                "32".into(),
                "-m".into(),
                mismatch,
                "-o".into(),
                w.path("mismatch.png"),
            ];
            c
        },
    ];
    w.run(cases);
    // `-m .` inside a material folder is that folder, labelled by its real name.
    let dir = w.dir.join("jpegnamedpng");
    for arg in [".", "./"] {
        let out = Command::new(env!("CARGO_BIN_EXE_relieflab"))
            .args(["render", "-t", "bump", "--size", "32", "-m", arg, "-o", "here.png"])
            .current_dir(&dir)
            .env_remove("RELIEFLAB_ROOT")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(stdout.contains("bump on jpegnamedpng"), "-m {arg}: {stdout}");
    }
}

fn obj(w: &World, name: &str, text: &[u8]) -> String {
    std::fs::write(w.dir.join(name), text).unwrap();
    w.path(name)
}

#[test]
fn meshes_name_the_file_and_line() {
    let w = World::new("bad-meshes");
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
    let m = |name: &str, text: &str| obj(&w, name, text.as_bytes());
    let cases = vec![
        (
            "all faces degenerate",
            m(
                "degenerate.obj",
                "v 0 0 0\nv 1 0 0\nv 2 0 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\nf 1/1 1/1 2/2\n",
            ),
            vec!["degenerate.obj", "nothing to draw", "2 face(s)"],
        ),
        (
            "two-corner faces",
            m("lines.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nvt 1 0\nf 1/1 2/2\n"),
            vec!["lines.obj", "nothing to draw", "fewer than 3 corners"],
        ),
        ("no faces", m("nofaces.obj", tri), vec!["nofaces.obj", "no faces"]),
        ("only comments", m("comments.obj", "# nothing\n# here\n"), vec!["comments.obj", "no faces"]),
        (
            "coordinates of 1e30",
            m("huge.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1e30 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"),
            vec!["huge.obj", "line 2", "too large"],
        ),
        (
            "NaN position",
            m("nanpos.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"),
            vec!["nanpos.obj", "line 2", "not a finite number"],
        ),
        (
            "NaN texture coordinate",
            m("nanuv.obj", &format!("{tri}vt nan 0.5\nf 1/7 2/2 3/3\n")),
            vec!["nanuv.obj", "line 7", "texture coordinate", "not a finite number"],
        ),
        (
            "infinite normal",
            m("infn.obj", &format!("{tri}vn 0 0 inf\nf 1/1/1 2/2/1 3/3/1\n")),
            vec!["infn.obj", "line 7", "normal", "not a finite number"],
        ),
        (
            "face index out of bounds",
            m("oob.obj", &format!("{tri}f 1/1 2/2 9/3\n")),
            vec!["oob.obj", "line 7", "vertex 9", "only 3"],
        ),
        (
            "face index zero",
            m("zero.obj", &format!("{tri}f 0/1 2/2 3/3\n")),
            vec!["zero.obj", "line 7", "vertex 0"],
        ),
        (
            "negative index too far back",
            m("neg.obj", &format!("{tri}f -1/-1 -2/-2 -4/-3\n")),
            vec!["neg.obj", "line 7", "vertex -4"],
        ),
        (
            "texcoord index out of bounds",
            m("vtoob.obj", &format!("{tri}f 1/1 2/2 3/8\n")),
            vec!["vtoob.obj", "line 7", "texture coordinate 8"],
        ),
        (
            "face before its vertices",
            m("early.obj", "f 1/1 2/2 3/3\nv 0 0 0\n"),
            vec!["early.obj", "line 1", "only 0 vertices"],
        ),
        (
            "position parse error",
            m("parse.obj", "v 0 0 0\nv 1 zero 0\n"),
            vec!["parse.obj", "line 2", "`zero` is not a number"],
        ),
        ("short position", m("short.obj", "v 0 0\n"), vec!["short.obj", "line 1", "needs 3 numbers"]),
        (
            "index not a number",
            m("word.obj", &format!("{tri}f a/1 2/2 3/3\n")),
            vec!["word.obj", "line 7", "`a` is not an index"],
        ),
        (
            "no texture coordinates",
            m("nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
            vec!["nouv.obj", "no texture coordinates"],
        ),
        ("empty file", m("empty.obj", ""), vec!["empty.obj", "empty"]),
        (
            "binary file",
            obj(&w, "binary.obj", b"\x7fELF\x02\x01\x01\x00\x00\x00\x00"),
            vec!["binary.obj", "binary"],
        ),
        (
            "an image given as a model",
            obj(&w, "picture.obj", &std::fs::read(&w.keep).unwrap()),
            vec!["picture.obj", "Png image, not an OBJ"],
        ),
        (
            "not UTF-8",
            obj(&w, "latin1.obj", b"# caf\xe9\nv 0 0 0\n"),
            vec!["latin1.obj", "line 1", "not UTF-8"],
        ),
        (
            "a folder",
            {
                std::fs::create_dir_all(w.dir.join("folder.obj")).unwrap();
                w.path("folder.obj")
            },
            vec!["folder.obj", "is a folder, not an OBJ"],
        ),
        ("missing file", w.path("absent.obj"), vec!["absent.obj", "no such file"]),
        ("unknown model name", "donut".to_owned(), vec!["unknown model `donut`", "torus"]),
    ];
    let mut all: Vec<Case> = cases
        .into_iter()
        .map(|(name, model, says)| render_case(&w, name, &["--model", &model], &says))
        .collect();
    // Far from the origin: every view frames the model where it is, so it is drawn.
    let far =
        m("far.obj", "v 100 100 100\nv 101 100 100\nv 100 101 100\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
    let mut c = case("a model far from the origin is framed where it is", Exit::Succeeds, &[], &[]);
    c.args = ["render", "-t", "texture", "--size", "32", "--model", &far, "-o", &w.path("far.png")]
        .map(String::from)
        .to_vec();
    all.push(c);
    // Some degenerate faces among good ones: drawn, with a warning.
    let mixed = m("mixed.obj", &format!("{tri}v 5 0 0\nf 1/1 2/2 3/3\nf 1/1 2/2 4/3\nf 1/1 2/2\n"));
    let mut c =
        case("some faces draw nothing", Exit::Succeeds, &[], &["warning:", "mixed.obj", "2 of its faces"]);
    c.args = vec![
        "render".into(),
        "-t".into(),
        "texture".into(),
        "--size".into(),
        "32".into(),
        "--model".into(),
        mixed,
        "-o".into(),
        w.path("mixed.png"),
    ];
    all.push(c);
    w.run(all);
}

/// A project root beside the real one: the real `media/`, and a `glsl/` with good and
/// broken techniques.
fn broken_root(w: &World) -> PathBuf {
    let root = w.dir.join("root");
    let glsl = root.join("glsl");
    std::fs::create_dir_all(&glsl).unwrap();
    std::os::unix::fs::symlink(common::root().join("media"), root.join("media")).unwrap();
    let real = common::root().join("glsl");
    let copy = |from: &str, to: &str, edit: &dyn Fn(&str, String) -> String| {
        let dir = glsl.join(to);
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["vert", "frag"] {
            let text = std::fs::read_to_string(real.join(from).join(format!("{from}.{ext}"))).unwrap();
            std::fs::write(dir.join(format!("{to}.{ext}")), edit(ext, text)).unwrap();
        }
        let toml = std::fs::read_to_string(real.join(from).join("technique.toml")).unwrap();
        std::fs::write(dir.join("technique.toml"), edit("toml", toml)).unwrap();
    };
    let same = |_: &str, t: String| t;
    // A copy of bump whose manifest is edited.
    let copy_toml = |to: &str, edit: &dyn Fn(String) -> String| {
        copy("bump", to, &|ext, t| if ext == "toml" { edit(t) } else { t })
    };
    copy("texture", "texture", &same);
    copy("bump", "bump", &same);
    copy("bump", "bump.v2", &same);
    copy("bump", "typo", &|ext, t| {
        if ext == "frag" {
            t.replace("normalize(light_ts)", "normalize(light_tz)")
        } else {
            t
        }
    });
    copy("bump", "mismatch", &|ext, t| {
        if ext == "frag" {
            t.replace("varying vec3 view_ts;", "varying vec4 view_ts;")
                .replace("normalize(view_ts)", "normalize(view_ts.xyz)")
        } else {
            t
        }
    });
    copy_toml("badkey", &|t| t.replace("[variables.shininess]", "[variables.shininess]\nslider = true"));
    copy_toml("nandefault", &|t| t.replace("default = 24.0", "default = nan"));
    copy_toml("nanclear", &|t| format!("{t}\n[states]\nclear_color = [0.1, nan, 0.1, 1.0]\n"));
    copy_toml("marble", &|t| t.replace("material = \"bricks\"", "material = \"marble\""));
    copy_toml("nomodel", &|t| t.replace("model = \"plane\"", "model = \"donut\""));
    copy_toml("badaniso", &|t| t.replacen("anisotropy = 8.0", "anisotropy = inf", 1));
    std::fs::create_dir_all(glsl.join("nomanifest")).unwrap();
    std::fs::write(glsl.join("nomanifest/nomanifest.vert"), "#version 110\nvoid main() {}\n").unwrap();
    root
}

#[test]
fn one_broken_technique_hides_nothing() {
    let w = World::new("bad-techniques");
    let root = broken_root(&w);
    // The line of bump.frag that the `typo` copy breaks.
    let bump = std::fs::read_to_string(common::root().join("glsl/bump/bump.frag")).unwrap();
    let line = bump.lines().position(|l| l.contains("normalize(light_ts)")).unwrap() + 1;
    let (at, marked) = (format!("typo.frag:{line}"), format!(">{line:03}:"));
    let r = |name, t: &str, says: &[&str]| render_case(&w, name, &["-t", t], says).root(&root);
    let cases = vec![
        r("shader typo: file, stage, line, once", "typo", &[&at, "fragment shader", "light_tz", &marked])
            .once("failed to compile"),
        r(
            "varying mismatch: both files, once",
            "mismatch",
            &["mismatch.vert + ", "mismatch.frag", "view_ts"],
        )
        .once("failed to link"),
        r("unknown manifest key", "badkey", &["badkey/technique.toml", "variables.shininess", "slider"]),
        r(
            "default = nan",
            "nandefault",
            &["nandefault/technique.toml", "variables.shininess", "not a finite number"],
        ),
        r("clear_color nan", "nanclear", &["nanclear/technique.toml", "clear_color", "not a finite number"]),
        r("anisotropy inf", "badaniso", &["badaniso/technique.toml", "anisotropy"]),
        r(
            "unknown default material names the manifest",
            "marble",
            &["marble/technique.toml", "material = \"marble\"", "unknown material"],
        ),
        r(
            "unknown default model names the manifest",
            "nomodel",
            &["nomodel/technique.toml", "model = \"donut\"", "unknown model"],
        ),
        r("folder without technique.toml", "nomanifest", &["nomanifest", "no technique.toml"]),
        r(
            "unknown technique lists the good ones",
            "nope",
            &["unknown technique `nope`", "texture, bump", "broken", "typo"],
        ),
        r("empty technique", "", &["unknown technique ``", "empty"]),
        r(
            "technique path that is a file",
            "root/glsl/bump/technique.toml",
            &["technique.toml", "is a file, not a technique folder"],
        ),
        {
            let mut c = case("a dotted name renders", Exit::Succeeds, &[], &[]).root(&root);
            c.args = vec![
                "render".into(),
                "-t".into(),
                "bump.v2".into(),
                "--size".into(),
                "32".into(),
                "-o".into(),
                w.path("v2.png"),
            ];
            c
        },
        {
            let mut c = case("a technique folder by path renders", Exit::Succeeds, &[], &[]);
            c.args = vec![
                "render".into(),
                "-t".into(),
                w.path("root/glsl/bump.v2"),
                "--size".into(),
                "32".into(),
                "-o".into(),
                w.path("v2path.png"),
            ];
            c
        },
        case("list keeps going and shows the broken", Exit::Succeeds, &["list"], &[]).root(&root),
        case(
            "the main job renders the good, names the bad, fails",
            Exit::Fails,
            &["sheet", "--out", "sheet-out", "--size", "32"],
            &[
                "failed: typo",
                &at,
                "failed: badkey",
                "failed: marble",
                "failed: nomanifest",
                "the sheet shows the 3 that rendered",
            ],
        )
        .root(&root),
        case(
            "a root with no glsl/",
            Exit::Fails,
            &["render", "-t", "bump"],
            &["/nowhere", "no glsl/ folder", "RELIEFLAB_ROOT"],
        )
        .root(Path::new("/nowhere")),
        case("the main job with no glsl/", Exit::Fails, &[], &["/nowhere", "no glsl/ folder"])
            .root(Path::new("/nowhere")),
    ];
    w.run(cases);

    // What `list` printed: the good ones with their variables, each broken one with its error.
    let out = Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .arg("list")
        .env("RELIEFLAB_ROOT", &root)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("bump.v2") && stdout.contains("shininess"), "{stdout}");
    for broken in ["typo", "mismatch", "badkey", "nandefault", "nomanifest"] {
        assert!(stdout.lines().any(|l| l.starts_with(broken) && l.contains("BROKEN")), "{broken}:\n{stdout}");
    }
    // The main job wrote the sheet and the pictures of what rendered, and no others.
    let sheet = w.dir.join("sheet-out");
    assert!(sheet.join("sheet.png").is_file() && sheet.join("bump.v2_grazing.png").is_file());
    assert!(!sheet.join("typo_front.png").exists() && !sheet.join("marble_front.png").exists());
}

/// A name from outside — a height map's, a workspace's — reaches the terminal with its
/// control characters escaped: an escape sequence in it cannot clear the screen or retitle
/// the window, and the message still names the file.
#[test]
fn control_characters_in_names_reach_the_terminal_escaped() {
    let w = World::new("control-names");
    let evil = "evil\u{1b}[2J\u{1b}]0;owned\u{7}\rname";
    let height = w.dir.join(format!("{evil}.png"));
    std::fs::write(&height, b"not a png at all").unwrap();
    let workspaces = w.dir.join("workspaces");
    std::fs::create_dir_all(&workspaces).unwrap();
    std::fs::copy("tests/fixtures/rfx/malformed.rfx", workspaces.join(format!("{evil}.rfx"))).unwrap();
    std::fs::copy("tests/fixtures/rfx/features.rfx", workspaces.join(format!("{evil}2.rfx"))).unwrap();
    // The binary on `args` (under RELIEFLAB_ROOT = `root`, if any): whether it succeeded, and
    // what it printed on stdout and stderr.
    let relieflab = |args: &[&std::ffi::OsStr], root: Option<&Path>| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_relieflab"));
        command.args(args).env_remove("RELIEFLAB_ROOT");
        if let Some(root) = root {
            command.env("RELIEFLAB_ROOT", root);
        }
        let out = command.output().unwrap();
        let printed =
            format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        (out.status.success(), printed)
    };
    let (cone, imported) = (w.dir.join("cone.png"), w.dir.join("imported"));
    let (one, two) = (workspaces.join(format!("{evil}.rfx")), workspaces.join(format!("{evil}2.rfx")));
    let runs: [&[&std::ffi::OsStr]; 2] = [
        &["bake".as_ref(), "cone".as_ref(), height.as_os_str(), "-o".as_ref(), cone.as_os_str()],
        &["import".as_ref(), one.as_os_str(), two.as_os_str(), "--out".as_ref(), imported.as_os_str()],
    ];
    for args in runs {
        let (ok, all) = relieflab(args, None);
        assert!(!ok || args[0] == "import", "{args:?}: {all}");
        for c in ['\u{1b}', '\u{7}', '\r'] {
            assert!(!all.contains(c), "{args:?} printed {c:?} raw: {all:?}");
        }
        assert!(
            all.contains("evil\\u{1b}[2J\\u{1b}]0;owned\\u{7}\\u{d}name"),
            "{args:?}: names the file: {all}"
        );
    }
    // XML refuses C0 controls in a workspace, but not C1 ones (U+009B is a terminal's CSI):
    // an effect so named is imported, and `list` shows its name escaped.
    let rfx = std::fs::read_to_string("tests/fixtures/rfx/features.rfx").unwrap();
    assert!(rfx.contains("RmOpenGLEffect NAME=\"Two Passes\""));
    let csi = workspaces.join("csi.rfx");
    std::fs::write(&csi, rfx.replace("NAME=\"Two Passes\"", "NAME=\"Two\u{9b}2JPasses\"")).unwrap();
    let root = w.dir.join("root");
    std::fs::create_dir_all(root.join("media")).unwrap();
    let (ok, printed) =
        relieflab(&["import".as_ref(), csi.as_os_str(), "--out".as_ref(), root.as_os_str()], None);
    assert!(ok, "import: {printed}");
    std::fs::rename(root.join("csi"), root.join("glsl")).unwrap();
    let (ok, listed) = relieflab(&["list".as_ref(), "techniques".as_ref()], Some(&root));
    assert!(ok, "list: {listed}");
    assert!(!listed.contains('\u{9b}'), "list printed U+009B raw: {listed:?}");
    assert!(listed.contains("Two\\u{9b}2JPasses"), "list names the effect: {listed}");
}
