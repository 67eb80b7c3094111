//! The command line: `relieflab` (the main job), `list`, `render`, `sheet`, `media`.

/// `println!` through [`crate::files::shown`]: what a command prints of a name or text from
/// outside (a file's, a workspace's, a technique folder's) has its control characters
/// escaped before it reaches the terminal. Defined before the modules, so that each has it.
macro_rules! say {
    () => {
        println!()
    };
    ($($arg:tt)*) => {
        println!("{}", crate::files::shown(&format!($($arg)*)))
    };
}

/// [`say!`] on stderr.
macro_rules! say_err {
    ($($arg:tt)*) => {
        eprintln!("{}", crate::files::shown(&format!($($arg)*)))
    };
}

mod args;
mod bake;
mod check;
mod draw;
mod list;
mod progress;
mod rfx;

use args::*;
use bake::{bake, media};
use draw::{compare, goldens, inspect, render, sheet, show};
use list::{list, ListArgs};
pub use progress::install_progress_bars;
use rfx::{export, import};

use anyhow::{anyhow, bail, Result};
use clap::{Parser, Subcommand};
use glam::Vec3;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "relieflab",
    version,
    about = "Relief texture mapping techniques (Medić 2009) as GLSL 1.x shaders",
    // A later option wins over an earlier one, as in most tools (`--size 64 ... --size 128`).
    args_override_self = true
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The names `relieflab figure` takes: each of [`crate::figures::FIGURES`], and `all`.
fn figure_names() -> clap::builder::PossibleValuesParser {
    let names = crate::figures::FIGURES.iter().map(|(name, _)| *name).chain(["all"]);
    clap::builder::PossibleValuesParser::new(names)
}

/// What `relieflab bench` measures.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Suite {
    /// Every technique against the exact ground truth: Table 1 as numbers.
    Techniques,
    /// The cone bakers, fast against brute force.
    Bake,
    /// The tracers at three sizes of one field: error, fetches and their growth, bakes beside frame times.
    Scale,
}

#[derive(Subcommand)]
enum Command {
    /// List the techniques with their variables (defaults and ranges), and every other
    /// registry: materials, models, bakers, texture sources, output modes, views, figures.
    List(ListArgs),
    /// Render one picture offscreen.
    Render(RenderArgs),
    /// Show one technique in a window (drag to orbit, scroll to zoom, Esc to close).
    Show(ShowArgs),
    /// Two techniques (or one with two parameter sets) in the same scene, side by side with
    /// their FLIP error map, as one PNG; prints the FLIP mean and 99th percentile.
    Compare(CompareArgs),
    /// One pixel's ray as the shader traced it: every height-map fetch (numbered, by kind)
    /// on a cross-section of the relief along the ray, the technique's hit and the exact one.
    Inspect(InspectArgs),
    /// The lesson: the whole thesis as one self-contained HTML page, generated from the
    /// shaders (equations as MathML, pictures, rays, Table 1 measured, a glossary).
    Report {
        /// Smaller pictures and the bench's short run.
        #[arg(long)]
        quick: bool,
        /// The page to write.
        #[arg(short = 'o', long = "out", default_value = "out/report.html")]
        out: PathBuf,
    },
    /// Start a technique of your own (homework): a copy of --from (default: bump) as
    /// DIR/NAME, its shaders renamed NAME.vert and NAME.frag, ready to render and edit.
    New {
        /// The new technique's name: its folder and its shaders' stem (letters, digits, _ and -).
        name: String,
        /// The technique to start from (a name or a folder).
        #[arg(long, default_value = "bump")]
        from: String,
        /// Where the folder goes.
        #[arg(long, default_value = ".")]
        dir: PathBuf,
    },
    /// The main job: every technique from the four views into a folder, plus sheet.png.
    Sheet {
        #[arg(short, long, default_value = "out")]
        out: PathBuf,
        /// Edge of each picture in pixels.
        #[arg(long, default_value_t = 256)]
        size: u32,
    },
    /// Run a baker on a height field: `normal` is the thesis's relief texture (eq. 4.1.1,
    /// packed by eq. 4.1.2, depth 1 - h in alpha).
    Bake {
        /// The baker (`relieflab list bakers` shows them with their parameters).
        #[arg(value_parser = clap::builder::PossibleValuesParser::new(crate::assets::bakers::names()))]
        baker: String,
        /// A height-map image, a built-in material's name, or a material folder.
        input: String,
        /// Set a parameter: --set depth_scale=0.1 (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// The PNG to write [default: <baker>.png] (also --output).
        #[arg(short = 'o', long = "out", visible_alias = "output")]
        out: Option<PathBuf>,
    },
    /// Draw one of the thesis's figures, relieflab's own, or all of them as labelled PNG panels.
    Figure {
        /// A figure (`relieflab list figures` says what each shows), or `all`.
        #[arg(value_parser = figure_names())]
        which: String,
        /// Folder for figure_<n>.png.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Edge of each panel in pixels.
        #[arg(long, default_value_t = 320)]
        size: u32,
    },
    /// Measure every technique against the exact ground truth: Table 1 as numbers, with a
    /// CSV of every row, a chart of error against cost and hit-error heat-maps. `bench bake`
    /// times the cone bakers instead (fast against brute force).
    Bench {
        /// What to measure.
        #[arg(value_enum, default_value_t = Suite::Techniques)]
        suite: Suite,
        /// A short run: two materials at 128², three timed frames (bake: small sizes).
        #[arg(long)]
        quick: bool,
        /// The height field `bench bake` and `bench scale` resample: a height-map image, a
        /// material folder or a built-in material [default: emblem] (bake and scale only).
        #[arg(long)]
        material: Option<String>,
        /// Folder for table1.md, bench.csv, chart.png and error_<technique>_80.png
        /// [default: out/bench] (techniques only).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Measure only this technique (a name or a folder: a student's), repeatable; the
        /// table gives its row against the ground truth, texture mapping the baseline.
        #[arg(short = 't', long = "technique", value_name = "TECHNIQUE")]
        techniques: Vec<String>,
    },
    /// Import RenderMonkey workspaces (.rfx): one technique folder per OpenGL effect, under
    /// --out/<workspace>/<effect>/. With --render, each effect is also rendered (oblique
    /// view, time 0) and one line per effect says what became of it.
    Import {
        /// The .rfx files.
        #[arg(required = true)]
        workspaces: Vec<PathBuf>,
        #[arg(long, default_value = "imported")]
        out: PathBuf,
        /// Render each imported effect to --out/<workspace>/<effect>.png.
        #[arg(long)]
        render: bool,
        /// Fail unless at least this share of the OpenGL effects renders a picture that is
        /// not blank (with --render), e.g. 0.9.
        #[arg(long, value_name = "SHARE")]
        require: Option<f64>,
        /// Also write the results as a Markdown table (workspace, effect, result).
        #[arg(long, value_name = "FILE.md")]
        table: Option<PathBuf>,
    },
    /// Write a technique as a RenderMonkey 1.82 workspace (.rfx), its textures as PNG files
    /// beside it (the material's maps and bakes for --material), so the shaders can travel
    /// back to RenderMonkey; `relieflab import` reads it again.
    Export {
        #[arg(short = 't', long = "technique")]
        technique: String,
        /// Built-in material name or folder [default: the technique's].
        #[arg(short, long)]
        material: Option<String>,
        #[arg(short = 'o', long = "out", default_value = "out.rfx")]
        out: PathBuf,
        /// Replace the workspace and its textures when they exist already (by default a
        /// file already there stops the export before anything is written).
        #[arg(long)]
        force: bool,
    },
    /// Regression rendering of your own shaders: every technique folder and `.rfx` workspace
    /// under the paths, rendered at the views, models, materials and outputs its `[check]`
    /// names (default: plane and sphere at 0°, 45°, 80°) and compared with its references
    /// in `<folder>/check/` by FLIP (hits by an absolute bound); `--update` writes them.
    /// Exit status 1 when a case failed, 2 when nothing could run.
    Check(check::CheckArgs),
    /// Compare pictures rendered elsewhere with the golden images: the browser build's
    /// (`.ci/web_check.py` writes them), each `<technique>_<model>_<view>.png` in DIR at 0°,
    /// 45° and 80° against tests/golden by FLIP, within each technique's `[check] web_flip`
    /// and nearer its own golden image than any other technique's of the same model and view;
    /// one line per case, and an error when any is missing, beyond its bounds or nearer another.
    Goldens {
        /// The folder of pictures.
        dir: PathBuf,
    },
    /// Regenerate the procedural materials and built-in models (or check them).
    Media {
        /// Compare instead of writing; fails when anything differs.
        #[arg(long)]
        check: bool,
        #[arg(long)]
        dir: Option<PathBuf>,
    },
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => sheet(&PathBuf::from("out"), 256),
        Some(Command::Sheet { out, size }) => sheet(&out, size),
        Some(Command::New { name, from, dir }) => new_technique(&name, &from, &dir),
        Some(Command::List(args)) => list(&args),
        Some(Command::Render(args)) => render(args),
        Some(Command::Show(args)) => show(args),
        Some(Command::Compare(args)) => compare(args),
        Some(Command::Goldens { dir }) => goldens(&dir),
        Some(Command::Check(args)) => check::check(args),
        Some(Command::Inspect(args)) => inspect(args),
        Some(Command::Report { quick, out }) => {
            let path = crate::report::write(&crate::report::Options { quick, out })?;
            let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            println!("wrote {} ({:.1} MB)", path.display(), size as f64 / 1e6);
            Ok(())
        }
        Some(Command::Media { check, dir }) => media(check, dir),
        Some(Command::Bench { suite, quick, out, material, techniques }) => {
            if suite == Suite::Scale {
                if out.is_some() || !techniques.is_empty() {
                    bail!(
                        "bench scale prints its table and writes nothing; it takes no --out or --technique"
                    );
                }
                say!("{}", crate::bench::scale::run(material.as_deref().unwrap_or("emblem"), quick)?.1);
                return Ok(());
            }
            if suite == Suite::Bake {
                if out.is_some() || !techniques.is_empty() {
                    bail!("bench bake prints its table and writes nothing: --out and --technique are for `bench` (the techniques)");
                }
                say!("{}", crate::bench::bake::run(material.as_deref().unwrap_or("emblem"), quick)?.1);
                return Ok(());
            }
            if material.is_some() {
                bail!(
                    "--material is for `bench bake` and `bench scale`; `bench` measures every technique on its own materials"
                );
            }
            let out = out.unwrap_or_else(|| PathBuf::from("out/bench"));
            let (_, table) =
                crate::bench::run(&crate::bench::Options { quick, out: out.clone(), techniques })?;
            say!("{table}");
            println!("wrote {}/table1.md, bench.csv, chart.png and error_<technique>_80.png", out.display());
            Ok(())
        }
        Some(Command::Figure { which, out, size }) => {
            if !(16..=2048).contains(&size) {
                bail!("--size must be between 16 and 2048, got {size}");
            }
            for path in crate::figures::write(&which, &out, size)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Some(Command::Bake { baker, input, set, out }) => bake(&baker, &input, &set, out),
        Some(Command::Export { technique, material, out, force }) => {
            export(&technique, material.as_deref(), &out, force)
        }
        Some(Command::Import { workspaces, out, render, require, table }) => {
            import(&workspaces, &out, render, require, table.as_deref())
        }
    }
}

/// The command line's number rule: [`crate::number::parse`] (finite, or an error that clap
/// prefixes with the option's name).
fn finite(text: &str) -> Result<f32, crate::number::NumberError> {
    crate::number::parse(text)
}

/// `x,y,z`, three finite numbers; `what` names the option in messages.
fn parse_vec3(what: &str, text: &str) -> Result<Vec3> {
    let parts = text
        .split(',')
        .map(crate::number::parse)
        .collect::<Result<Vec<f32>, _>>()
        .map_err(|e| anyhow!("{what} {text}: {e}; expected x,y,z"))?;
    match parts.as_slice() {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => bail!("{what} {text}: expected x,y,z (three numbers), found {}", parts.len()),
    }
}

/// Prints a warning on stderr.
fn warn(message: &str) {
    say_err!("warning: {message}");
}

pub use check::Exit;

/// An error and its chain of causes, each said once: a cause whose text the message
/// already holds (a shader log wrapped by the effect that compiled it) adds nothing.
pub fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let line = cause.to_string();
        if text.contains(line.trim()) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&line);
    }
    crate::files::shown(&text).into_owned()
}

/// `relieflab new`: `from`'s folder copied as `dir/name`, every file whose stem is `from`'s
/// id renamed to `name` and the manifest's references to them rewritten, its `name` line
/// the new name; refused where the folder exists (nothing is overwritten). The copy loads
/// and renders as it is.
fn new_technique(name: &str, from: &str, dir: &std::path::Path) -> Result<()> {
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
        bail!("`{name}`: a technique's name is its folder's: letters, digits, _ and - only");
    }
    let source = crate::effect::catalog::find(&crate::effect::catalog::glsl_dir()?, from)?;
    let target = dir.join(name);
    if target.exists() {
        bail!("{}: exists already; choose another name or --dir (nothing was written)", target.display());
    }
    let old = source.id.clone();
    let mut files = Vec::new();
    for entry in std::fs::read_dir(source.dir())? {
        let entry = entry?;
        let path = entry.path();
        if !path.is_file() {
            continue;
        }
        let file = entry.file_name().to_string_lossy().into_owned();
        let renamed = match file.split_once('.') {
            Some((stem, ext)) if stem == old => format!("{name}.{ext}"),
            _ => file.clone(),
        };
        let mut bytes = crate::files::read_bounded(&path, crate::files::MAX_BINARY_BYTES)
            .map_err(|e| anyhow!("{}: {e}", path.display()))?;
        if file == "technique.toml" {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let mut out = String::with_capacity(text.len());
            let mut named = false;
            for line in text.lines() {
                let line = line.replace(&format!("\"{old}."), &format!("\"{name}."));
                if !named && line.trim_start().starts_with("name ") && line.contains('=') {
                    out.push_str(&format!("name = \"{name} (from {})\"", source.name.replace('"', "'")));
                    named = true;
                } else {
                    out.push_str(&line);
                }
                out.push('\n');
            }
            bytes = out.into_bytes();
        }
        files.push((target.join(renamed), bytes));
    }
    crate::files::write_all(&files, crate::files::Existing::Keep)?;
    // It must load as it is.
    let made = crate::effect::manifest::load(&target)?;
    println!(
        "wrote {} ({} files, from {}): render it with `relieflab render -t {}`",
        target.display(),
        files.len(),
        old,
        target.display()
    );
    for w in &made.warnings {
        warn(w);
    }
    Ok(())
}
