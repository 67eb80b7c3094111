//! `relieflab report`: the whole thesis as one page that runs. One self-contained HTML file
//! (images embedded as data, equations as MathML, no script, no network) that walks through
//! the techniques in the thesis's order: per technique its section and paper, the idea, the
//! equations it implements, its shaders highlighted (a line that cites an equation links
//! to it), its variables, its pictures at 0°, 45° and 80° on the plane and the sphere, its
//! figures, one pixel's ray from the probe, its Table 1 row and its error heat-map; chapter
//! 7 on the project's own shaders; Table 1 measured with the chart; a glossary.
//!
//! The prose, the equations and the glossary are data a teacher edits:
//! `docs/lesson/lesson.toml` and `docs/lesson/equations.toml`. The page's shape is the
//! askama template `src/report/report.html`.

mod html;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use askama::Template;
use image::RgbaImage;
use serde::Deserialize;

use crate::assets::{self, Material};
use crate::effect::catalog::{self, glsl_dir};
use crate::effect::{Effect, VariableKind};
use crate::files::{Format, Output};
use crate::offscreen::{self, Shot};
use crate::render::{Renderer, Scene, Values, View};
use html::{data_uri, highlight, markdown_to_html, math};

/// What `relieflab report` is asked for.
pub struct Options {
    /// Smaller pictures and the bench's short run (CI).
    pub quick: bool,
    pub out: PathBuf,
}

#[derive(Deserialize)]
struct Lesson {
    title: String,
    intro: String,
    chapter: Vec<ChapterText>,
    #[serde(default)]
    technique: BTreeMap<String, TechniqueText>,
    #[serde(default)]
    glossary: Vec<Gloss>,
}

#[derive(Deserialize)]
struct ChapterText {
    number: String,
    title: String,
    croatian: String,
    text: String,
    #[serde(default)]
    techniques: Vec<String>,
    #[serde(default)]
    figures: Vec<String>,
}

#[derive(Deserialize, Default)]
struct TechniqueText {
    #[serde(default)]
    idea: String,
    #[serde(default)]
    figures: Vec<String>,
}

#[derive(Deserialize)]
pub(crate) struct Gloss {
    pub(crate) hr: String,
    pub(crate) en: String,
    #[serde(rename = "where", default)]
    pub(crate) at: String,
}

#[derive(Deserialize)]
struct Equations {
    equation: Vec<EquationText>,
}

#[derive(Deserialize)]
struct EquationText {
    technique: String,
    label: String,
    latex: String,
    says: String,
    /// False when the same equation is shown again under another technique (the anchor
    /// stays with the first).
    #[serde(default = "yes")]
    anchor: bool,
}

fn yes() -> bool {
    true
}

/// A picture on the page.
#[derive(Clone)]
pub(crate) struct Img {
    pub(crate) src: String,
    pub(crate) alt: String,
    pub(crate) caption: String,
    pub(crate) width: u32,
    pub(crate) height: u32,
}

impl Img {
    fn of(image: &RgbaImage, alt: &str, caption: &str) -> Result<Img> {
        Ok(Img {
            src: data_uri(image)?,
            alt: alt.to_owned(),
            caption: caption.to_owned(),
            width: image.width(),
            height: image.height(),
        })
    }
}

pub(crate) struct EqView {
    pub(crate) anchor: String,
    pub(crate) label: String,
    pub(crate) mathml: String,
    pub(crate) says: String,
}

pub(crate) struct VarRow {
    pub(crate) name: String,
    pub(crate) ty: String,
    pub(crate) default: String,
    pub(crate) range: String,
    pub(crate) doc: String,
}

pub(crate) struct ShaderView {
    pub(crate) file: String,
    pub(crate) html: String,
}

pub(crate) struct TechniqueView {
    pub(crate) id: String,
    pub(crate) name: String,
    pub(crate) section: String,
    pub(crate) paper: String,
    pub(crate) summary: String,
    pub(crate) idea: String,
    pub(crate) equations: Vec<EqView>,
    pub(crate) shaders: Vec<ShaderView>,
    pub(crate) variables: Vec<VarRow>,
    pub(crate) pictures: Vec<Img>,
    pub(crate) figures: Vec<Img>,
    pub(crate) ray: Option<Img>,
    pub(crate) table_row: String,
    pub(crate) heat_map: Option<Img>,
}

pub(crate) struct ChapterView {
    pub(crate) anchor: String,
    pub(crate) number: String,
    pub(crate) title: String,
    pub(crate) croatian: String,
    pub(crate) text: String,
    pub(crate) techniques: Vec<TechniqueView>,
    pub(crate) figures: Vec<Img>,
    /// Chapter 7's own part: the shader's inputs on bump mapping's lines, the pipeline.
    pub(crate) glsl: Option<GlslChapter>,
    /// Chapter 8's: Table 1 measured.
    pub(crate) results: Option<Results>,
}

pub(crate) struct GlslChapter {
    pub(crate) attributes: String,
    pub(crate) uniforms: String,
    pub(crate) varyings: String,
    pub(crate) pipeline_svg: String,
    pub(crate) legacy_before: String,
    pub(crate) legacy_after: String,
}

pub(crate) struct Results {
    pub(crate) table: String,
    pub(crate) chart: Img,
    pub(crate) device: String,
}

#[derive(Template)]
#[template(path = "report.html")]
struct Page {
    title: String,
    intro: String,
    chapters: Vec<ChapterView>,
    glossary: Vec<Gloss>,
    quick: bool,
}

/// Writes the report; returns its path.
pub fn write(options: &Options) -> Result<PathBuf> {
    let output = Output::check(&options.out, &[Format::Html])?;
    let root = glsl_dir()?.parent().map(Path::to_path_buf).unwrap_or_default();
    let lesson_path = root.join("docs/lesson/lesson.toml");
    let equations_path = root.join("docs/lesson/equations.toml");
    let lesson: Lesson = toml::from_str(&crate::files::read_text(&lesson_path)?)
        .map_err(|e| anyhow!("{}: {e}", lesson_path.display()))?;
    let equations: Equations = toml::from_str(&crate::files::read_text(&equations_path)?)
        .map_err(|e| anyhow!("{}: {e}", equations_path.display()))?;
    let catalog = catalog::catalog(&glsl_dir()?)?;
    let by_id: HashMap<&str, &Effect> = catalog.effects.iter().map(|e| (e.id.as_str(), e)).collect();
    for c in &lesson.chapter {
        for t in &c.techniques {
            if !by_id.contains_key(t.as_str()) {
                anyhow::bail!(
                    "{}: chapter {} names `{t}`, which is no technique",
                    lesson_path.display(),
                    c.number
                );
            }
        }
    }
    // Every equation's anchor, for the shader lines that cite one.
    let anchors: HashMap<String, String> = equations
        .equation
        .iter()
        .filter(|e| e.anchor)
        .map(|e| (e.label.clone(), anchor_of(&e.label)))
        .collect();

    let steps = lesson.chapter.iter().map(|c| c.techniques.len() + c.figures.len()).sum::<usize>() + 2;
    let progress = indicatif::ProgressBar::new(steps as u64).with_style(
        indicatif::ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    progress.set_prefix("report");
    progress.set_message("Table 1: measuring every technique against the ground truth");
    let bench = crate::bench::measure_all(&crate::bench::Options {
        quick: options.quick,
        out: PathBuf::new(),
        techniques: Vec::new(),
    })?;
    progress.inc(1);

    let context = crate::gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let (picture, figure) = if options.quick { (128, 160) } else { (192, 240) };
    let mut figures: HashMap<String, Img> = HashMap::new();
    let mut figure_img = |renderer: &mut Renderer, name: &str| -> Result<Img> {
        if let Some(img) = figures.get(name) {
            return Ok(img.clone());
        }
        let drawn = crate::figures::draw(renderer, name, figure)?;
        let what = crate::figures::FIGURES.iter().find(|(n, _)| *n == name).map(|(_, w)| *w).unwrap_or("");
        let img = Img::of(&drawn, &format!("figure {name}"), &format!("Figure {name}: {what}"))?;
        figures.insert(name.to_owned(), img.clone());
        Ok(img)
    };

    let mut chapters = Vec::new();
    for c in &lesson.chapter {
        let mut techniques = Vec::new();
        for id in &c.techniques {
            progress.set_message(format!("chapter {}: {id}", c.number));
            let effect = by_id[id.as_str()];
            let text = lesson
                .technique
                .get(id)
                .map(|t| TechniqueText { idea: t.idea.clone(), figures: t.figures.clone() });
            let text = text.unwrap_or_default();
            let mut view =
                technique_view(&mut renderer, effect, &text, &equations, &anchors, &bench, picture)?;
            for f in &text.figures {
                view.figures.push(figure_img(&mut renderer, f)?);
            }
            techniques.push(view);
            progress.inc(1);
        }
        let mut chapter_figures = Vec::new();
        for f in &c.figures {
            progress.set_message(format!("chapter {}: figure {f}", c.number));
            chapter_figures.push(figure_img(&mut renderer, f)?);
            progress.inc(1);
        }
        let glsl = (c.number == "7").then(|| glsl_chapter(&by_id)).transpose()?;
        let results = (c.number == "8")
            .then(|| -> Result<Results> {
                Ok(Results {
                    table: markdown_to_html(&bench.table),
                    chart: Img::of(
                        &bench.chart,
                        "hit error against cost",
                        "Hit error against frame time, one point per technique and view.",
                    )?,
                    device: bench.device.clone(),
                })
            })
            .transpose()?;
        chapters.push(ChapterView {
            anchor: format!("chapter-{}", c.number),
            number: c.number.clone(),
            title: c.title.clone(),
            croatian: c.croatian.clone(),
            text: c.text.clone(),
            techniques,
            figures: chapter_figures,
            glsl,
            results,
        });
    }
    progress.set_message("writing");
    let page = Page {
        title: lesson.title.clone(),
        intro: lesson.intro.clone(),
        chapters,
        glossary: lesson.glossary,
        quick: options.quick,
    };
    let html = page.render().context("the report's template")?;
    output.write(html.as_bytes())?;
    progress.inc(1);
    progress.finish_and_clear();
    Ok(output.path().to_owned())
}

/// The anchor of equation `label`: `eq-5-2-1`.
fn anchor_of(label: &str) -> String {
    format!("eq-{}", label.replace(['.', ' '], "-"))
}

/// One technique's page.
#[allow(clippy::too_many_arguments)]
fn technique_view(
    renderer: &mut Renderer,
    effect: &Effect,
    text: &TechniqueText,
    equations: &Equations,
    anchors: &HashMap<String, String>,
    bench: &crate::bench::Results,
    size: u32,
) -> Result<TechniqueView> {
    let equations: Vec<EqView> = equations
        .equation
        .iter()
        .filter(|e| e.technique == effect.id)
        .map(|e| EqView {
            anchor: if e.anchor { anchor_of(&e.label) } else { String::new() },
            label: e.label.clone(),
            mathml: math(&e.latex),
            says: e.says.clone(),
        })
        .collect();
    let mut shaders = Vec::new();
    for pass in &effect.passes {
        for source in [&pass.vertex, &pass.fragment] {
            let file = source.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if shaders.iter().any(|s: &ShaderView| s.file == file) {
                continue;
            }
            let prefix = format!("{}-{}", effect.id, file.replace('.', "-"));
            shaders.push(ShaderView { html: highlight(&source.text, &prefix, anchors), file });
        }
    }
    let variables = effect
        .variables
        .iter()
        .filter_map(|v| match &v.kind {
            VariableKind::Editable(e) => Some(VarRow {
                name: v.name.clone(),
                ty: e.ty.name().to_owned(),
                default: e.default.to_string(),
                range: match (&e.min, &e.max) {
                    (Some(a), Some(b)) => format!("{a} … {b}"),
                    _ => String::new(),
                },
                doc: e.doc.clone(),
            }),
            _ => None,
        })
        .collect();
    // The pictures: 0°, 45°, 80° on the plane (the wall at 80°) and on the sphere.
    let material = Material::resolve_in(&effect.material, &effect.dir())?;
    let mut pictures = Vec::new();
    for model in ["plane", "sphere"] {
        for view in [View::Front, View::Oblique, View::Grazing] {
            let mesh = assets::resolve_model(view.model_for(effect, model))?;
            let scene = Scene { camera: view.framing(&mesh), ..Scene::default() };
            let shot = Shot {
                effect,
                material: &material,
                model: &mesh,
                scene,
                values: Values::new(),
                size: (size, size),
            };
            let caption = format!("{} at {}°", mesh.name, view.pitch());
            match offscreen::render(renderer, &shot) {
                Ok(image) => {
                    pictures.push(Img::of(&image, &format!("{} on the {caption}", effect.id), &caption)?)
                }
                // Relief texture mapping pre-warps for one flat polygon: no sphere.
                Err(e) if model == "sphere" => {
                    let note = crate::picture::figure_panel(&caption, &[], &[format!("not drawn: {e}")]);
                    pictures.push(Img::of(&note, &caption, &caption)?);
                }
                Err(e) => return Err(e),
            }
        }
    }
    // One pixel's ray: the centre of the 45° picture of the plane.
    let ray = if crate::render::probe::probed_by(effect) {
        let plane = assets::resolve_model("plane")?;
        let scene = Scene { camera: View::Oblique.framing(&plane), ..Scene::default() };
        let pixel = (size / 2, size / 2);
        let i = crate::inspect::inspect(
            renderer,
            effect,
            &material,
            &plane,
            &scene,
            &Values::new(),
            (size, size),
            pixel,
        )?;
        let title =
            format!("{} at pixel {},{} of the 45° plane: {}", effect.id, pixel.0, pixel.1, i.counts_text());
        let plot = crate::inspect::plot(std::slice::from_ref(&i), &title, (900, 420))?;
        Some(Img::of(&plot, &format!("the ray of {}", effect.id), &i.summary())?)
    } else {
        None
    };
    // Its Table 1 row (the header and the row as a table of their own) and heat-map.
    let table_row = table_row(&bench.table, &effect.name);
    let heat_map = bench
        .heat_maps
        .iter()
        .find(|(id, _)| *id == effect.id)
        .map(|(_, image)| {
            Img::of(image, "hit-error heat-map", "Hit error at 80° on bricks, 0 (blue) to 8 texels (red).")
        })
        .transpose()?;
    Ok(TechniqueView {
        id: effect.id.clone(),
        name: effect.name.clone(),
        section: effect.section.clone(),
        paper: effect.paper.clone(),
        summary: effect.summary.clone(),
        idea: text.idea.clone(),
        equations,
        shaders,
        variables,
        pictures,
        figures: Vec::new(),
        ray,
        table_row,
        heat_map,
    })
}

/// The technique's row of Table 1 with the table's header, as HTML (empty when the bench
/// does not measure it).
fn table_row(markdown: &str, name: &str) -> String {
    let lines: Vec<&str> = markdown.lines().collect();
    let Some(header) = lines.iter().position(|l| l.starts_with("| technique")) else { return String::new() };
    let prefix = format!("| {name} (");
    let Some(row) = lines.iter().find(|l| l.starts_with(&prefix)) else { return String::new() };
    let table = [lines[header], lines.get(header + 1).copied().unwrap_or(""), row].join("\n");
    markdown_to_html(&table)
}

/// Chapter 7 on the project's own shaders: bump mapping's declarations by kind, the
/// pipeline, and the §7.2 example's legacy built-ins as the harness rewrites them.
fn glsl_chapter(by_id: &HashMap<&str, &Effect>) -> Result<GlslChapter> {
    let bump = by_id.get("bump").context("chapter 7 shows `bump`'s shaders")?;
    let pass = &bump.passes[0];
    let lines_of = |word: &str| -> String {
        let mut out = Vec::new();
        for (file, source) in [("bump.vert", &pass.vertex), ("bump.frag", &pass.fragment)] {
            for (k, line) in source.text.lines().enumerate() {
                if line.trim_start().starts_with(word) {
                    out.push(format!("{file}:{:<3} {line}", k + 1));
                }
            }
        }
        html::escape(&out.join("\n"))
    };
    let temperature = by_id.get("temperature").context("chapter 7 shows the temperature shader")?;
    let vertex = &temperature.passes[0].vertex;
    let after = crate::gl::legacy::translate(&vertex.text, crate::gl::stage::Stage::Vertex)
        .unwrap_or_else(|| vertex.text.clone());
    Ok(GlslChapter {
        attributes: lines_of("attribute"),
        uniforms: lines_of("uniform"),
        varyings: lines_of("varying"),
        pipeline_svg: html::pipeline_svg(),
        legacy_before: html::escape(&vertex.text),
        legacy_after: html::escape(&after),
    })
}
