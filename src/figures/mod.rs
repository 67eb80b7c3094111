//! The thesis's figures, recreated: `relieflab figure 11|24|52|all`. Each is one labelled
//! PNG panel with the parameters that made it and the thesis's caption (translated).
//!
//! | figure | thesis | what it shows |
//! | --- | --- | --- |
//! | 8 | §2.1–2.3, Figs. 8–10 | one polygon on fieldstone: texture mapping, bump mapping, parallax mapping |
//! | 11 | §2.4 | one polygon from one viewpoint: a) bump mapping, b) parallax mapping, c) relief mapping with self-shadowing |
//! | 16 | §4.1, Figs. 16, 21 | the relief texture's channels: the colour, the normal map (RGB), the depth (alpha) |
//! | 24 | §5.2 | parallax mapping with s = 0.06, b = −0.02 beside s = 0.116, b = 0: texture swimming |
//! | 43 | §6.1.4.1, Fig. 43 | dual-depth relief's two layers of the teapot: front and back depth |
//! | 52 | §8.1 | relief mapping with 6 linear + 2 binary steps (stair steps) beside 11 + 5 |
//! | 53 | §8.1 | relief mapping with 11 + 5 steps at a grazing angle beside cone step mapping and relaxed cone stepping |
//! | 22, 38–41, 46, 48 | §5.2, §6.1.2–6.1.3, §6.2.1, §6.4.1 | cross-sections of one pixel's ray from the probe ([`rays`]) |
//! | depth | §6.1.2 | a real polygon crossing a relief plane, relief depth correction off and on (not a thesis figure) |

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use glam::Mat4;
use image::RgbaImage;

use crate::assets::{self, Material};
use crate::effect::catalog::glsl_dir;
use crate::effect::{catalog, Effect};
use crate::files::{self, Format};
use crate::offscreen::{self, Shot};
use crate::picture::figure_panel;
use crate::render::{Camera, Layer, Renderer, Scene, Values, View};

mod rays;

/// The figures relieflab can draw, the thesis's by number and relieflab's own by name, with
/// what each shows.
pub const FIGURES: [(&str, &str); 18] = [
    ("8", "Sec. 2.1-2.3: one polygon on fieldstone: texture, bump and parallax mapping"),
    ("11", "Sec. 2.4: one polygon, one viewpoint: bump, parallax, relief with self-shadowing"),
    ("12", "Sec. 3.1: parallax scrolling, four frames 2 s apart"),
    ("16", "Sec. 4.1: the relief texture's channels: colour, normal map (RGB), depth (alpha)"),
    rays::RAY_FIGURES[0],
    ("24", "Sec. 5.2: parallax mapping, s = 0.06, b = -0.02 beside s = 0.116, b = 0"),
    ("37", "Sec. 6.1.1.5: relief texture mapping's pre-warp, stage by stage"),
    rays::RAY_FIGURES[1],
    rays::RAY_FIGURES[2],
    rays::RAY_FIGURES[3],
    rays::RAY_FIGURES[4],
    ("43", "Sec. 6.1.4.1: dual-depth relief's two layers of the teapot, front and back"),
    ("44", "Sec. 6.1.4.1: the teapot as single-layer and dual-depth relief"),
    rays::RAY_FIGURES[5],
    rays::RAY_FIGURES[6],
    ("52", "Sec. 8.1: relief mapping with 6 + 2 steps beside 11 + 5"),
    ("53", "Sec. 8.1: a grazing view: relief 11 + 5 beside cone and relaxed cone stepping"),
    ("depth", "Sec. 6.1.2: depth correction, without and with"),
];

/// One panel: a technique with some variables set, seen by a camera, optionally with a
/// real polygon drawn into the same frame.
struct Panel {
    label: String,
    technique: &'static str,
    set: Vec<(&'static str, &'static str)>,
    overlay: Option<Overlay>,
    /// A material made for the panel instead of the figure's.
    material: Option<fn() -> Result<Material>>,
}

/// A second object in a panel: `technique` on `material`, the built-in plane turned
/// `tilt` degrees about the x axis.
struct Overlay {
    technique: &'static str,
    material: &'static str,
    tilt: f32,
}

struct Figure {
    title: &'static str,
    caption: Vec<String>,
    material: &'static str,
    model: &'static str,
    /// The camera for the figure's model and the panels' aspect (width / height).
    camera: fn(&assets::Mesh) -> (Camera, f32),
    panels: Vec<Panel>,
}

fn panel(label: &str, technique: &'static str, set: &[(&'static str, &'static str)]) -> Panel {
    Panel { label: label.to_owned(), technique, set: set.to_vec(), overlay: None, material: None }
}

fn figure(name: &str) -> Option<Figure> {
    Some(match name {
        "8" => Figure {
            title: "Fig. 8-10 (Sec. 2.1-2.3): texture, bump and parallax mapping on one polygon",
            caption: vec![
                "One polygon, one view, fieldstone. a) Texture mapping (Sec. 2.1): the colour alone, flat and".into(),
                "unlit. b) Bump mapping (Sec. 2.2, 4.2-4.3): the normal map lights every texel as if the surface"
                    .into(),
                "were tilted there - relief in the shading, none in the outline or the texture's position.".into(),
                "c) Parallax mapping (Sec. 2.3, 5.2): the texture coordinate shifts along the line of sight by the"
                    .into(),
                "height, so raised stones move against the view. 60 degrees; depth_scale and s = 0.06, b = -0.02."
                    .into(),
            ],
            material: "fieldstone",
            model: "plane",
            camera: |mesh| Camera { pitch: 60.0, ..Camera::default() }.whole(mesh),
            panels: vec![
                panel("a) texture mapping", "texture", &[]),
                panel("b) bump mapping", "bump", &[]),
                panel("c) parallax mapping", "parallax", &[]),
            ],
        },
        "11" => Figure {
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
            // The polygon whole (its outline is the point of c), filling its panel.
            camera: |mesh| Camera { pitch: 60.0, ..Camera::default() }.whole(mesh),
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
        "24" => Figure {
            title: "Fig. 24 (Sec. 5.2): parallax mapping, two scalings",
            caption: vec![
                "h' = h*s + b (eq. 5.2.2). Left: s = 0.06, b = -0.02 - the approximation hardly".into(),
                "shows. Right: s = 0.116, b = 0 - texture coordinates run together (swimming) where".into(),
                "the height changes steeply and the view is low. Bricks, sphere, oblique view.".into(),
            ],
            material: "bricks",
            model: "sphere",
            camera: |mesh| (View::Oblique.framing(mesh), 1.0),
            panels: vec![
                panel("s = 0.06, b = -0.02", "parallax", &[("scale", "0.06"), ("bias", "-0.02")]),
                panel("s = 0.116, b = 0", "parallax", &[("scale", "0.116"), ("bias", "0")]),
            ],
        },
        "44" => Figure {
            title: "Fig. 44 (Sec. 6.1.4.1): a non-height-field object, one layer and two",
            caption: vec![
                "The teapot as a relief on one polygon. a) Relief mapping of its front layer alone: a".into(),
                "height field is solid below its surface, so the background never shows - the handle's".into(),
                "hole and the space around the outline are filled down to the floor. b) Dual-depth relief".into(),
                "(Policarpo & Oliveira 2006): a point is inside iff front <= depth <= back, so rays pass".into(),
                "behind the front layer; the hole and the outline are right. Both 48 + 6 steps, depth 0.25, 35°."
                    .into(),
            ],
            material: "bricks",
            model: "plane",
            camera: |mesh| Camera { pitch: 35.0, ..Camera::default() }.whole(mesh),
            panels: vec![
                Panel {
                    material: Some(|| {
                        let teapot = assets::resolve_model("teapot")?;
                        Ok(assets::bakers::dual_depth::front_material(&teapot, 512, 0.05, [204, 158, 82]))
                    }),
                    ..panel(
                        "a) relief, front layer only",
                        "relief",
                        &[
                            ("depth_scale", "0.25"),
                            ("linear_steps", "48"),
                            ("binary_steps", "6"),
                            ("self_shadow", "false"),
                        ],
                    )
                },
                panel("b) dual-depth relief", "dual_depth", &[("depth_scale", "0.25")]),
            ],
        },
        "52" => Figure {
            title: "Fig. 52 (Sec. 8.1): relief mapping, too few steps",
            caption: vec![
                "Left: 6 linear + 2 binary search steps - imprecise hits show as stair steps. Right:".into(),
                "11 + 5, about what relief mapping needs for good results (Sec. 8.1). Bricks, the wall,".into(),
                "65 degrees, depth_scale 0.06, self-shadowing on.".into(),
            ],
            material: "bricks",
            model: "wall",
            camera: |mesh| (Camera { pitch: 65.0, ..Camera::default() }.fit(mesh, 1.0), 1.0),
            panels: vec![
                panel("6 linear + 2 binary", "relief", &[("linear_steps", "6"), ("binary_steps", "2")]),
                panel("11 linear + 5 binary", "relief", &[("linear_steps", "11"), ("binary_steps", "5")]),
            ],
        },
        "53" => Figure {
            title: "Fig. 53 (Sec. 8.1): a grazing view, relief mapping and the cone map",
            caption: vec![
                "a) Relief mapping, 11 linear + 5 binary steps: at a low angle the linear search".into(),
                "steps over thin features and the hits come out wrong. b) Cone step mapping".into(),
                "and c) relaxed cone stepping (15 cone + 6 binary steps) step by the precomputed cone map".into(),
                "(Sec. 6.4.1) and find them. Bricks, the wall, 78 degrees from the normal, depth_scale 0.06."
                    .into(),
            ],
            material: "bricks",
            model: "wall",
            camera: |mesh| (Camera { pitch: 78.0, ..Camera::default() }.fit(mesh, 1.0), 1.0),
            panels: vec![
                panel("a) relief 11 + 5", "relief", &[("linear_steps", "11"), ("binary_steps", "5")]),
                panel("b) cone step 15 + 6", "cone_step", &[("cone_steps", "15"), ("binary_steps", "6")]),
                panel(
                    "c) relaxed cone 15 + 6",
                    "relaxed_cone",
                    &[("cone_steps", "15"), ("binary_steps", "6")],
                ),
            ],
        },
        "depth" => {
            let crossing = |label: &str, on: &'static str| Panel {
                overlay: Some(Overlay { technique: "texture", material: "tiles", tilt: 30.0 }),
                ..panel(label, "relief", &[("depth_correction", on), ("depth_scale", "0.12")])
            };
            Figure {
                title: "Depth correction (Sec. 6.1.2): relief meets real geometry",
                caption: vec![
                    "A real polygon (tiles, tilted 30 degrees about x) crosses a relief plane (bricks,"
                        .into(),
                    "depth_scale 0.12). Left: the relief writes the polygon's depth - the tiles cut".into(),
                    "through where the flat polygon is. Right: it writes its hit's depth - the tiles".into(),
                    "vanish behind the bricks where they pass below the relief's surface.".into(),
                ],
                material: "bricks",
                model: "plane",
                camera: |_| (Camera { pitch: 35.0, yaw: 25.0, distance: 3.0, ..Camera::default() }, 1.0),
                panels: vec![
                    crossing("depth_correction = false", "false"),
                    crossing("depth_correction = true", "true"),
                ],
            }
        }
        _ => return None,
    })
}

/// A figure's settings of `effect`'s variables (name, value as written) as values.
fn values_of(effect: &Effect, set: &[(&str, &str)]) -> Result<Values> {
    set.iter()
        .map(|(name, value)| effect.parse_assignment(&format!("{name}={value}")).map_err(anyhow::Error::msg))
        .collect()
}

/// Draws figure `name` with panels of `size`² pixels.
pub fn draw(renderer: &mut Renderer, name: &str, size: u32) -> Result<RgbaImage> {
    if name == "37" {
        return figure_37(renderer, size);
    }
    if name == "12" {
        return figure_12(renderer, size);
    }
    if name == "16" {
        return figure_16(size);
    }
    if name == "43" {
        return figure_43(size);
    }
    if let Some(figure) = rays::draw(renderer, name, size)? {
        return Ok(figure);
    }
    let Some(fig) = figure(name) else {
        bail!("there is no figure `{name}`; figures are: {}", list());
    };
    let glsl = glsl_dir()?;
    let material = Material::resolve(fig.material)?;
    let model = assets::resolve_model(fig.model)?;
    let (camera, aspect) = (fig.camera)(&model);
    let scene = Scene { camera, ..Scene::default() };
    // `size` the longer side of each panel.
    let dims = if aspect >= 1.0 {
        (size, ((size as f32 / aspect).round() as u32).max(1))
    } else {
        (((size as f32 * aspect).round() as u32).max(1), size)
    };
    let mut panels = Vec::new();
    for p in &fig.panels {
        let effect: Effect = catalog::find(&glsl, p.technique)?;
        let values = values_of(&effect, &p.set)?;
        let own = p.material.map(|make| make()).transpose()?;
        let material = own.as_ref().unwrap_or(&material);
        let picture = match &p.overlay {
            None => {
                let shot = Shot { effect: &effect, material, model: &model, scene, values, size: dims };
                offscreen::render(renderer, &shot)?
            }
            Some(o) => {
                let other = catalog::find(&glsl, o.technique)?;
                let other_material = Material::resolve(o.material)?;
                let none = Values::new();
                let layers = [
                    Layer { effect: &effect, material, mesh: &model, values: &values, world: Mat4::IDENTITY },
                    Layer {
                        effect: &other,
                        material: &other_material,
                        mesh: &model,
                        values: &none,
                        world: Mat4::from_rotation_x(o.tilt.to_radians()),
                    },
                ];
                renderer.render_layers(&layers, &scene, dims)?
            }
        };
        panels.push((p.label.clone(), picture));
    }
    Ok(figure_panel(fig.title, &panels, &fig.caption))
}

/// Fig. 16 and 21 (§4.1): the relief texture — what the tracers sample — channel by
/// channel: the colour, the normal map of eq. 4.1.1 packed by eq. 4.1.2 (RGB), and the
/// depth 1 − h (alpha), on bricks at the catalog's depth.
fn figure_16(size: u32) -> Result<RgbaImage> {
    let material = Material::resolve("bricks")?;
    let depth_scale = 0.06;
    let map = assets::bakers::normal::normal_depth_map(&material.height, depth_scale);
    let fit =
        |img: &RgbaImage| image::imageops::resize(img, size, size, image::imageops::FilterType::Triangle);
    let rgb = RgbaImage::from_fn(map.width(), map.height(), |x, y| {
        let p = map.get_pixel(x, y);
        image::Rgba([p[0], p[1], p[2], 255])
    });
    let alpha = RgbaImage::from_fn(map.width(), map.height(), |x, y| {
        let a = map.get_pixel(x, y)[3];
        image::Rgba([a, a, a, 255])
    });
    let panels = vec![
        ("a) colour".to_owned(), fit(&material.color)),
        ("b) normal map, RGB".to_owned(), fit(&rgb)),
        ("c) depth, alpha".to_owned(), fit(&alpha)),
    ];
    let caption = vec![
        "The relief texture (Sec. 4.1, 5.1) that every tracer samples, on bricks. a) The colour. b) The normal".into(),
        "of eq. 4.1.1 (the cross product of the height field's two tangents) packed into RGB by eq. 4.1.2,".into(),
        "(n + 1) / 2: flat texels are (0.5, 0.5, 1), lavender blue; slopes facing +u are red, +v green.".into(),
        format!("c) The depth 1 - h in alpha: black on top of the bricks, white in the mortar. depth_scale {depth_scale}."),
    ];
    Ok(figure_panel("Fig. 16, 21 (Sec. 4.1): the relief texture, channel by channel", &panels, &caption))
}

/// Fig. 43 (§6.1.4.1): dual-depth relief's two layers, baked from the teapot: the depth of
/// its front surface and of its back surface as seen from above the polygon.
fn figure_43(size: u32) -> Result<RgbaImage> {
    let teapot = assets::resolve_model("teapot")?;
    let n = 256;
    let layers = assets::bakers::dual_depth::layers(&teapot, n, 0.05);
    // The rows and columns the teapot covers, with a margin: the panels show it, not the
    // empty tile around it.
    let covered = |x: u32, y: u32| layers[(y * n + x) as usize].is_some();
    let rows: Vec<u32> = (0..n).filter(|&y| (0..n).any(|x| covered(x, y))).collect();
    let cols: Vec<u32> = (0..n).filter(|&x| (0..n).any(|y| covered(x, y))).collect();
    let margin = n / 40;
    let (y0, y1) = (
        rows.first().copied().unwrap_or(0).saturating_sub(margin),
        (rows.last().copied().unwrap_or(n - 1) + margin).min(n - 1),
    );
    let (x0, x1) = (
        cols.first().copied().unwrap_or(0).saturating_sub(margin),
        (cols.last().copied().unwrap_or(n - 1) + margin).min(n - 1),
    );
    let (w, h) = (x1 - x0 + 1, y1 - y0 + 1);
    let layer = |back: bool| {
        let img = RgbaImage::from_fn(w, h, |x, y| match layers[((y + y0) * n + x + x0) as usize] {
            Some((front, rear)) => {
                let d = if back { rear } else { front };
                let v = (d * 255.0).round() as u8;
                image::Rgba([v, v, v, 255])
            }
            None => image::Rgba([70, 20, 20, 255]),
        });
        let height = (size as f32 * h as f32 / w as f32).round().max(1.0) as u32;
        image::imageops::resize(&img, size, height, image::imageops::FilterType::Triangle)
    };
    let panels = vec![("a) front layer".to_owned(), layer(false)), ("b) back layer".to_owned(), layer(true))];
    let caption = vec![
        "Dual-depth relief (Policarpo & Oliveira 2006, Sec. 6.1.4.1) stores two depths per texel: where a ray".into(),
        "straight into the polygon enters the object (a, front) and where it leaves it (b, back), from 0 black".into(),
        "(nearest the polygon) to 1 white (deepest); dark red where it misses the teapot. A point is inside iff front <= depth"
            .into(),
        "<= back, so rays pass through the handle's hole and behind the outline (Fig. 44).".into(),
    ];
    Ok(figure_panel(
        "Fig. 43 (Sec. 6.1.4.1): the two depth layers of a non-height-field object",
        &panels,
        &caption,
    ))
}

/// Fig. 12–13 (§3.1): parallax scrolling, a strip of frames of `parallax_scroll` as the
/// viewer moves: the pivot layer (the hills) stands still, nearer layers run against the
/// motion, farther ones with it.
fn figure_12(renderer: &mut Renderer, size: u32) -> Result<RgbaImage> {
    let effect = catalog::find(&glsl_dir()?, "parallax_scroll")?;
    let material = Material::resolve("tiles")?;
    let plane = assets::resolve_model("plane")?;
    let camera = View::Front.framing(&plane);
    let default = |name: &str| -> f32 {
        effect.editable().find(|(n, _)| *n == name).map(|(_, e)| e.default.as_f32()).unwrap_or(0.0)
    };
    let (speed, pivot) = (default("speed"), default("pivot_depth"));
    let mut panels = Vec::new();
    for t in [0.0f32, 2.0, 4.0, 6.0] {
        let scene = Scene { camera, time: t, ..Scene::default() };
        let shot = Shot {
            effect: &effect,
            material: &material,
            model: &plane,
            scene,
            values: Values::new(),
            size: (size, size),
        };
        panels.push((
            format!("t = {t} s: viewer at x = {:.1}", t * speed),
            offscreen::render(renderer, &shot)?,
        ));
    }
    let s = |z: f32| 1.0 - pivot / z;
    let caption = vec![
        "Parallax scrolling: the viewer moves right by x; a layer at distance z moves across the picture by".into(),
        format!(
            "x(1 - z_p/z) (Fig. 13), the pivot z_p = {pivot} (the hills) standing still: the trees (z = {}) by {:.2}x,",
            default("trees_depth"),
            s(default("trees_depth"))
        ),
        format!(
            "against the motion; the mountains (z = {}) by {:.2}x and the sun (z = infinity) by 1x, with it.",
            default("mountains_depth"),
            s(default("mountains_depth"))
        ),
    ];
    Ok(figure_panel(
        "Fig. 12-13 (Sec. 3.1): parallax scrolling, layers at their own speeds",
        &panels,
        &caption,
    ))
}

/// Fig. 37 (§6.1.1.5): the stages of relief texture mapping — the source texture, the
/// horizontal pass, the vertical pass (the pre-warped texture) and the final picture —
/// for one camera, from `render::prewarp` itself.
fn figure_37(renderer: &mut Renderer, size: u32) -> Result<RgbaImage> {
    use crate::render::prewarp::Relief;
    let material = Material::resolve("bricks")?;
    let plane = assets::resolve_model("plane")?;
    let camera = Camera { pitch: 50.0, yaw: 35.0, distance: 3.0, ..Camera::default() };
    let depth_scale = 0.12;
    let relief = Relief::new(&plane, &material).map_err(anyhow::Error::msg)?;
    let k = relief.constants(camera.eye(), depth_scale);
    let color = &relief.color;
    let warped = relief.warp(&[color], camera.eye(), depth_scale);
    // Empty texels shown in the background's grey.
    let on_grey = |img: &RgbaImage| {
        let mut out = RgbaImage::from_pixel(img.width(), img.height(), image::Rgba([26, 26, 30, 255]));
        for (o, p) in out.pixels_mut().zip(img.pixels()) {
            if p[3] > 0 {
                *o = *p;
            }
        }
        image::imageops::resize(&out, size, size, image::imageops::FilterType::Triangle)
    };
    let effect = catalog::find(&glsl_dir()?, "relief_texture")?;
    let values: Values =
        [effect.parse_assignment(&format!("depth_scale={depth_scale}")).map_err(anyhow::Error::msg)?]
            .into_iter()
            .collect();
    let scene = Scene { camera, ..Scene::default() };
    let shot =
        Shot { effect: &effect, material: &material, model: &plane, scene, values, size: (size, size) };
    let panels = vec![
        ("a) source texture".to_owned(), on_grey(color)),
        ("b) after the row pass".to_owned(), on_grey(&warped.horizontal)),
        ("c) after the column pass".to_owned(), on_grey(&warped.images[0])),
        ("d) texture-mapped".to_owned(), offscreen::render(renderer, &shot)?),
    ];
    let caption = vec![
        "Relief texture mapping (Oliveira, Bishop, McAllister 2000) for one camera (50 degrees, yaw 35):"
            .into(),
        format!(
            "k1 = {:.4}, k2 = {:.4}, k3 = {:.4}; u_i = (u_s + k1 displ)/(1 + k3 displ), v_i likewise. Each",
            k.k1, k.k2, k.k3
        ),
        "row's texels move to their u_i (b), then each column's to their v_i (c), in occlusion-compatible"
            .into(),
        "order; c) texture-mapped onto the polygon gives d). Bricks, depth_scale 0.12; grey: no texel."
            .into(),
    ];
    Ok(figure_panel("Fig. 37 (Sec. 6.1.1.5): the stages of relief texture mapping", &panels, &caption))
}

/// "11, 24, 52, 53, depth".
pub fn list() -> String {
    FIGURES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

/// Writes figure `which` (one of [`FIGURES`] or `all`) as `out/figure_<name>.png`; returns
/// the paths.
pub fn write(which: &str, out: &Path, size: u32) -> Result<Vec<PathBuf>> {
    let numbers: Vec<&str> = match which {
        "all" => FIGURES.iter().map(|(n, _)| *n).collect(),
        n => match FIGURES.iter().find(|(f, _)| *f == n) {
            Some((n, _)) => vec![*n],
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
        output.write_png(&draw(&mut renderer, n, size)?)?;
        written.push(output.path().to_owned());
    }
    Ok(written)
}
