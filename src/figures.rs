//! The thesis's figures, recreated: `relieflab figure 11|24|52|all`. Each is one labelled
//! PNG panel with the parameters that made it and the thesis's caption (translated).
//!
//! | figure | thesis | what it shows |
//! | --- | --- | --- |
//! | 11 | §2.4 | one polygon from one viewpoint: a) bump mapping, b) parallax mapping, c) relief mapping with self-shadowing |
//! | 24 | §5.2 | parallax mapping with s = 0.06, b = −0.02 beside s = 0.116, b = 0: texture swimming |
//! | 52 | §8.1 | relief mapping with 6 linear + 2 binary steps (stair steps) beside 11 + 5 |

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use image::RgbaImage;

use crate::assets::{self, Material};
use crate::effect::{manifest, Effect};
use crate::files::{self, Format};
use crate::offscreen::{self, figure_panel, glsl_dir, Shot};
use crate::render::{Camera, Renderer, Scene, Values, View};

/// The figures relieflab can draw, by number.
pub const FIGURES: [u32; 3] = [11, 24, 52];

/// One panel: a technique with some variables set, seen by a camera.
struct Panel {
    label: String,
    technique: &'static str,
    set: Vec<(&'static str, &'static str)>,
}

struct Figure {
    title: &'static str,
    caption: Vec<String>,
    material: &'static str,
    model: &'static str,
    camera: fn(&assets::Mesh) -> Camera,
    panels: Vec<Panel>,
}

fn panel(label: &str, technique: &'static str, set: &[(&'static str, &'static str)]) -> Panel {
    Panel { label: label.to_owned(), technique, set: set.to_vec() }
}

fn figure(number: u32) -> Option<Figure> {
    Some(match number {
        11 => Figure {
            title: "Fig. 11 (Sec. 2.4): one polygon, one viewpoint, three techniques",
            caption: vec![
                "One polygon drawn from the same viewpoint with three techniques: a) bump mapping,".into(),
                "b) parallax mapping, c) relief mapping with self-shadowing. Only c) hides what is".into(),
                "behind the bricks and casts their shadows; a) has no parallax at all.".into(),
                "Bricks, plane, 60 degrees; depth_scale 0.06; parallax s = 0.06, b = -0.02; relief 11 + 5,"
                    .into(),
                "rays that leave the tile discarded (clip_tile), so c) has the relief's silhouette.".into(),
            ],
            material: "bricks",
            model: "plane",
            camera: |_| Camera { pitch: 60.0, distance: 3.0, ..Camera::default() },
            panels: vec![
                panel("a) bump mapping", "bump", &[]),
                panel("b) parallax mapping", "parallax", &[]),
                panel(
                    "c) relief + self-shadowing",
                    "relief",
                    &[("self_shadow", "true"), ("clip_tile", "true")],
                ),
            ],
        },
        24 => Figure {
            title: "Fig. 24 (Sec. 5.2): parallax mapping, two scalings",
            caption: vec![
                "h' = h*s + b (eq. 5.2.2). Left: s = 0.06, b = -0.02 - the approximation hardly".into(),
                "shows. Right: s = 0.116, b = 0 - texture coordinates run together (swimming) where".into(),
                "the height changes steeply and the view is low. Bricks, sphere, oblique view.".into(),
            ],
            material: "bricks",
            model: "sphere",
            camera: |mesh| View::Oblique.framing(mesh),
            panels: vec![
                panel("s = 0.06, b = -0.02", "parallax", &[("scale", "0.06"), ("bias", "-0.02")]),
                panel("s = 0.116, b = 0", "parallax", &[("scale", "0.116"), ("bias", "0")]),
            ],
        },
        52 => Figure {
            title: "Fig. 52 (Sec. 8.1): relief mapping, too few steps",
            caption: vec![
                "Left: 6 linear + 2 binary search steps - imprecise hits show as stair steps. Right:".into(),
                "11 + 5, about what relief mapping needs for good results (Sec. 8.1). Bricks, plane,".into(),
                "65 degrees, depth_scale 0.06, self-shadowing on.".into(),
            ],
            material: "bricks",
            model: "plane",
            camera: |_| Camera { pitch: 65.0, distance: 2.2, ..Camera::default() },
            panels: vec![
                panel("6 linear + 2 binary", "relief", &[("linear_steps", "6"), ("binary_steps", "2")]),
                panel("11 linear + 5 binary", "relief", &[("linear_steps", "11"), ("binary_steps", "5")]),
            ],
        },
        _ => return None,
    })
}

/// Draws figure `number` with panels of `size`² pixels.
pub fn draw(renderer: &mut Renderer, number: u32, size: u32) -> Result<RgbaImage> {
    let Some(fig) = figure(number) else {
        bail!("there is no figure {number}; figures are: {}", list());
    };
    let glsl = glsl_dir()?;
    let material = Material::resolve(fig.material)?;
    let model = assets::resolve_model(fig.model)?;
    let scene = Scene { camera: (fig.camera)(&model), ..Scene::default() };
    let mut panels = Vec::new();
    for p in &fig.panels {
        let effect: Effect = manifest::find(&glsl, p.technique)?;
        let mut values = Values::new();
        for (name, value) in &p.set {
            let (name, value) =
                effect.parse_assignment(&format!("{name}={value}")).map_err(anyhow::Error::msg)?;
            values.insert(name, value);
        }
        let shot = Shot { effect: &effect, material: &material, model: &model, scene, values, size };
        panels.push((p.label.clone(), offscreen::render(renderer, &shot)?));
    }
    Ok(figure_panel(fig.title, &panels, &fig.caption))
}

/// "11, 24, 52".
pub fn list() -> String {
    FIGURES.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")
}

/// Writes figure `which` (a number or `all`) as `out/figure_<n>.png`; returns the paths.
pub fn write(which: &str, out: &Path, size: u32) -> Result<Vec<PathBuf>> {
    let numbers: Vec<u32> = match which {
        "all" => FIGURES.to_vec(),
        n => match n.parse::<u32>().ok().filter(|n| FIGURES.contains(n)) {
            Some(n) => vec![n],
            None => bail!("there is no figure `{which}`; figures are: {}, or all", list()),
        },
    };
    let outputs = numbers
        .iter()
        .map(|n| files::Output::check(&out.join(format!("figure_{n}.png")), &[Format::Png]))
        .collect::<Result<Vec<_>, _>>()?;
    let context = crate::gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let mut written = Vec::new();
    for (n, output) in numbers.iter().zip(outputs) {
        output.write_png(&draw(&mut renderer, *n, size)?)?;
        written.push(output.path().to_owned());
    }
    Ok(written)
}
