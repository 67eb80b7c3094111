//! The thesis's explanatory figures, drawn from the probe: the cross-section of one pixel's
//! ray as the shader itself traced it (`crate::inspect`), beside the picture with that
//! pixel marked. Each pixel is picked by a rule written here (scanning the picture's centre
//! row), never by hand, so the figures follow the shaders and the materials.
//!
//! | figure | thesis | what it shows |
//! | --- | --- | --- |
//! | 22 | §5.2, Figs. 22–23 | parallax mapping's one read and where it shades, against the true intersection |
//! | 38 | §6.1.2, Fig. 38 | relief mapping: the linear search, then the binary search, numbered |
//! | 39 | §6.1.2, Fig. 39 | a binary search alone converging on the wrong intersection, beside linear + binary |
//! | 40 | §6.1.2, Fig. 40 | the linear search alone, its samples evenly spaced in depth |
//! | 41 | §6.1.3, Fig. 41 | the shadow ray from the light to the hit, and where it is blocked |
//! | 46 | §6.2.1, Fig. 46 | POM's last segment and its intersection with the ray |
//! | 48 | §6.4.1, Fig. 48 | cone steps, each sample's cone drawn |

use anyhow::Result;
use glam::{DVec2, Vec3};
use image::{Rgba, RgbaImage};

use crate::assets::{self, Material, Mesh};
use crate::effect::catalog::glsl_dir;
use crate::effect::{catalog, Effect};
use crate::inspect::{self, Extras, Inspection};
use crate::picture::figure_panel;
use crate::render::{Camera, OutputMode, Renderer, Scene, Values};
use crate::truth::DepthField;

/// The figures of this module, with what each shows (listed with the others').
pub const RAY_FIGURES: [(&str, &str); 7] = [
    ("22", "Sec. 5.2: parallax mapping's offset point against the true intersection (cross-section)"),
    ("38", "Sec. 6.1.2: relief mapping's linear then binary search, numbered (cross-section)"),
    ("39", "Sec. 6.1.2: a binary search alone finds the wrong intersection (cross-section)"),
    ("40", "Sec. 6.1.2: the linear search, evenly spaced in depth (cross-section)"),
    ("41", "Sec. 6.1.3: the shadow ray, blocked on its way to the hit (cross-section)"),
    ("46", "Sec. 6.2.1: parallax occlusion mapping's last segment (cross-section)"),
    ("48", "Sec. 6.4.1: cone steps with their cones (cross-section)"),
];

/// The picture the pixels are picked in (small: every rule looks at each pixel of its
/// centre row), and the scene.
const PROBE_SIZE: u32 = 160;

/// What a rule knows of one pixel of the centre row for one parameter set.
struct Facts {
    /// The `hit` output: (u, v, depth, fetches); None where nothing was drawn.
    hit: Option<[f32; 4]>,
    /// Texels between the hit and the exact one.
    error: Option<f64>,
    /// The exact hit's depth.
    truth_depth: Option<f64>,
    /// The `shadow` output (1 lit, 0 in shadow).
    lit: f32,
}

/// A technique with its parameters, as a figure draws it.
struct Setup {
    effect: Effect,
    values: Values,
    label: String,
}

fn setup(technique: &str, set: &[(&str, &str)], label: &str) -> Result<Setup> {
    let effect = catalog::find(&glsl_dir()?, technique)?;
    let values = super::values_of(&effect, set)?;
    Ok(Setup { effect, values, label: label.to_owned() })
}

/// The scene every ray figure shares: bricks on the plane, 60° from the normal, the light
/// low on the left so that shadows are long.
fn scene(plane: &Mesh) -> Scene {
    Scene {
        camera: Camera { pitch: 60.0, ..Camera::default() }.fit(plane, 1.0),
        light: Vec3::new(-3.0, 0.6, 1.2),
        ..Scene::default()
    }
}

/// The facts of every pixel of the centre row.
fn centre_row(
    renderer: &mut Renderer,
    s: &Setup,
    material: &Material,
    plane: &Mesh,
    scene: &Scene,
    field: &DepthField,
) -> Result<Vec<Facts>> {
    let size = (PROBE_SIZE, PROBE_SIZE);
    let hits = renderer.render_float(&s.effect, material, plane, scene, &s.values, size, OutputMode::Hit)?;
    let shadow =
        renderer.render_float(&s.effect, material, plane, scene, &s.values, size, OutputMode::Shadow)?;
    let rays = renderer.rays(&s.effect, material, plane, scene, &s.values, size)?;
    let row = PROBE_SIZE / 2;
    let texels = DVec2::new(field.width as f64, field.height as f64);
    Ok((0..PROBE_SIZE)
        .map(|x| {
            let k = (row * PROBE_SIZE + x) as usize;
            let h = &hits.data[4 * k..4 * k + 4];
            let hit = (h[3] >= 0.0).then(|| [h[0], h[1], h[2], h[3]]);
            let truth = rays[k].map(|r| field.first_hit(r.entry.as_dvec2(), r.step.as_dvec2()));
            let error = match (hit, truth) {
                (Some(h), Some(t)) => Some(((DVec2::new(h[0] as f64, h[1] as f64) - t.uv) * texels).length()),
                _ => None,
            };
            Facts { hit, error, truth_depth: truth.map(|t| t.depth), lit: shadow.data[4 * k] }
        })
        .collect())
}

/// Pixels this close to the picture's edge are not picked (the mark would leave it).
const EDGE: usize = 12;

/// The first pixel of the row (away from its ends) where `good`, else the best by `score`
/// (largest first).
fn pick(row: &[Facts], good: impl Fn(&Facts) -> bool, score: impl Fn(&Facts) -> f64) -> Option<u32> {
    let inner = || row.iter().enumerate().skip(EDGE).take(row.len().saturating_sub(2 * EDGE));
    if let Some((x, _)) = inner().find(|(_, f)| f.hit.is_some() && good(f)) {
        return Some(x as u32);
    }
    inner()
        .filter(|(_, f)| f.hit.is_some())
        .max_by(|a, b| score(a.1).total_cmp(&score(b.1)))
        .map(|(x, _)| x as u32)
}

/// The technique's picture at the probe's size with the pixel marked, enlarged to `size`.
fn marked(
    renderer: &mut Renderer,
    s: &Setup,
    material: &Material,
    plane: &Mesh,
    scene: &Scene,
    x: u32,
    size: u32,
) -> Result<RgbaImage> {
    let picture =
        renderer.render_image(&s.effect, material, plane, scene, &s.values, (PROBE_SIZE, PROBE_SIZE))?;
    let mut big = image::imageops::resize(&picture, size, size, image::imageops::FilterType::Nearest);
    let k = size as f32 / PROBE_SIZE as f32;
    let (cx, cy) = (((x as f32 + 0.5) * k) as i64, (((PROBE_SIZE / 2) as f32 + 0.5) * k) as i64);
    let yellow = Rgba([255, 230, 60, 255]);
    // A crosshair with a gap at the pixel, so the pixel itself stays visible.
    for d in 6..22i64 {
        for (px, py) in [(cx + d, cy), (cx - d, cy), (cx, cy + d), (cx, cy - d)] {
            for w in -1..=1i64 {
                let (qx, qy) = if px == cx { (px + w, py) } else { (px, py + w) };
                if qx >= 0 && qy >= 0 && (qx as u32) < size && (qy as u32) < size {
                    big.put_pixel(qx as u32, qy as u32, yellow);
                }
            }
        }
    }
    Ok(big)
}

/// Draws ray figure `name` (one of [`RAY_FIGURES`]) with panels about `size` tall; None for
/// another name.
pub(super) fn draw(renderer: &mut Renderer, name: &str, size: u32) -> Result<Option<RgbaImage>> {
    if !RAY_FIGURES.iter().any(|(n, _)| *n == name) {
        return Ok(None);
    }
    let material = Material::resolve("bricks")?;
    let plane = assets::resolve_model("plane")?;
    let scene = scene(&plane);
    let field = DepthField::from_height(&material.height);
    let relief_11_5 = || {
        setup(
            "relief",
            &[("linear_steps", "11"), ("binary_steps", "5"), ("self_shadow", "false")],
            "relief 11 + 5",
        )
    };
    // The setups plotted (the first is pictured), the rule's sentence, its pixel, extras.
    let (setups, rule, x, title, mut caption): (Vec<Setup>, &str, u32, &str, Vec<String>) = match name {
        "22" => {
            let s = setup("parallax", &[], "parallax")?;
            let row = centre_row(renderer, &s, &material, &plane, &scene, &field)?;
            let x = pick(&row, |_| false, |f| f.error.unwrap_or(0.0)).unwrap_or(PROBE_SIZE / 2);
            (
                vec![s],
                "the centre-row pixel where parallax mapping's shaded point is farthest from the true one",
                x,
                "Fig. 22-23 (Sec. 5.2): parallax mapping's guess against the true intersection",
                vec![
                    "Parallax mapping reads the depth once, where the view ray enters the polygon (1), and shifts the"
                        .into(),
                    "texture coordinate by the scaled height along V (eq. 5.2.1): it shades the diamond, as if the"
                        .into(),
                    "surface there were flat at that height. The true intersection (the cross) is where the ray first"
                        .into(),
                    "meets the relief; wherever the height changes along the ray the two differ.".into(),
                ],
            )
        }
        "38" | "40" => {
            let s = if name == "40" {
                setup(
                    "relief",
                    &[("linear_steps", "11"), ("binary_steps", "0"), ("self_shadow", "false")],
                    "relief 11 + 0",
                )?
            } else {
                relief_11_5()?
            };
            let row = centre_row(renderer, &s, &material, &plane, &scene, &field)?;
            // A deep hit shows many numbered steps; one where the search is right.
            let x = pick(
                &row,
                |_| false,
                |f| {
                    let ok = f.error.is_some_and(|e| e < 1.5);
                    if ok {
                        f.hit.map_or(0.0, |h| h[2] as f64)
                    } else {
                        -1.0
                    }
                },
            )
            .unwrap_or(PROBE_SIZE / 2);
            let caption = if name == "40" {
                vec![
                    "The linear search of relief mapping (Sec. 6.1.2): samples at depths 1/n, 2/n, ... along the".into(),
                    "view ray (n = 11), each comparing the ray's depth with the relief's depth read there (the thin".into(),
                    "line to the profile). It stops at the first sample inside the relief; without a refinement that"
                        .into(),
                    "sample is the hit, up to 1/n too deep.".into(),
                ]
            } else {
                vec![
                    "Relief mapping (Sec. 6.1.2): the linear search (blue, numbered) finds the first sample inside"
                        .into(),
                    "the relief; the binary search (red) then halves the interval between it and the sample before"
                        .into(),
                    "it five times, keeping the half whose ends lie on opposite sides of the surface. Its hit (the"
                        .into(),
                    "diamond) is the last point known inside, next to the exact intersection (the cross).".into(),
                ]
            };
            let title = if name == "40" {
                "Fig. 40 (Sec. 6.1.2): the linear search"
            } else {
                "Fig. 38 (Sec. 6.1.2): linear search, then binary search"
            };
            (
                vec![s],
                "the deepest hit on the centre row that this search gets right (within 1.5 texels)",
                x,
                title,
                caption,
            )
        }
        "39" => {
            let alone = setup(
                "relief",
                &[("linear_steps", "1"), ("binary_steps", "8"), ("self_shadow", "false")],
                "binary search alone (1 + 8)",
            )?;
            let both = relief_11_5()?;
            let row_alone = centre_row(renderer, &alone, &material, &plane, &scene, &field)?;
            let row_both = centre_row(renderer, &both, &material, &plane, &scene, &field)?;
            let x = (EDGE..row_alone.len() - EDGE)
                .find(|&x| {
                    row_alone[x].error.is_some_and(|e| e > 4.0) && row_both[x].error.is_some_and(|e| e < 1.0)
                })
                .map(|x| x as u32)
                .or_else(|| pick(&row_alone, |_| false, |f| f.error.unwrap_or(0.0)))
                .unwrap_or(PROBE_SIZE / 2);
            (
                vec![alone, both],
                "the first centre-row pixel where the binary search alone misses by more than 4 texels and 11 + 5 is within 1",
                x,
                "Fig. 39 (Sec. 6.1.2): a binary search alone finds the wrong intersection",
                vec![
                    "A: a binary search alone (one linear step, eight halvings) between the polygon and depth 1 keeps"
                        .into(),
                    "whichever half has its ends on opposite sides of the surface - here one past the thin feature the"
                        .into(),
                    "ray meets first, so it converges on a later, wrong intersection. B: with the linear search first"
                        .into(),
                    "(11 + 5) the bracket is the first crossing, and the hit is the exact one.".into(),
                ],
            )
        }
        "41" => {
            let s = setup(
                "relief",
                &[("linear_steps", "11"), ("binary_steps", "5"), ("self_shadow", "true")],
                "relief + self-shadowing",
            )?;
            let row = centre_row(renderer, &s, &material, &plane, &scene, &field)?;
            let x = pick(&row, |f| f.lit < 0.5 && f.error.is_some_and(|e| e < 1.0), |f| 1.0 - f.lit as f64)
                .unwrap_or(PROBE_SIZE / 2);
            (
                vec![s],
                "the first centre-row pixel in shadow whose hit is right (within a texel)",
                x,
                "Fig. 41 (Sec. 6.1.3): the shadow ray",
                vec![
                    "Self-shadowing (Sec. 6.1.3): from the hit (the diamond) a ray goes toward the light; it enters the"
                        .into(),
                    "relief at the polygon above and comes down to the hit (orange line). Its samples (orange) compare"
                        .into(),
                    "its depth with the relief's: where the relief is above the ray before it reaches the hit, the light"
                        .into(),
                    "is blocked and the point is in shadow.".into(),
                ],
            )
        }
        "46" => {
            let s = setup("pom", &[("self_shadow", "false")], "parallax occlusion mapping")?;
            let row = centre_row(renderer, &s, &material, &plane, &scene, &field)?;
            let x = pick(
                &row,
                |_| false,
                |f| {
                    if f.error.is_some_and(|e| e < 1.5) {
                        f.truth_depth.unwrap_or(0.0)
                    } else {
                        -1.0
                    }
                },
            )
            .unwrap_or(PROBE_SIZE / 2);
            (
                vec![s],
                "the deepest hit on the centre row that POM gets within 1.5 texels",
                x,
                "Fig. 46 (Sec. 6.2.1): parallax occlusion mapping's last segment",
                vec![
                    "Parallax occlusion mapping (Sec. 6.2.1) steps linearly like relief mapping, then takes the".into(),
                    "profile between its last two samples as a straight segment (purple) and intersects the view ray"
                        .into(),
                    "with it: the hit (the diamond) is interpolated, without a further fetch.".into(),
                ],
            )
        }
        "48" => {
            let s = setup("cone_step", &[("self_shadow", "false")], "cone step mapping")?;
            let row = centre_row(renderer, &s, &material, &plane, &scene, &field)?;
            // Few steps, each cone large enough to see: the fewest fetches among the pixels
            // it gets right with a long way down (a hit below depth 0.5).
            let x = pick(
                &row,
                |_| false,
                |f| {
                    let deep = f.hit.is_some_and(|h| h[2] > 0.5);
                    if deep && f.error.is_some_and(|e| e < 1.0) {
                        -f.hit.map_or(0.0, |h| h[3] as f64)
                    } else {
                        -1e9
                    }
                },
            )
            .unwrap_or(PROBE_SIZE / 2);
            (
                vec![s],
                "the centre-row pixel with the fewest fetches among those cone step mapping gets right (within a texel) below depth 0.5",
                x,
                "Fig. 48 (Sec. 6.4.1): cone steps",
                vec![
                    "Cone step mapping (Sec. 6.4.1): at each step the ray reads the cone stored where it is - the".into(),
                    "widest cone standing on the surface there that holds no relief (green lines) - and moves to where"
                        .into(),
                    "it leaves that cone, which cannot miss the surface. Near the surface the steps shrink; a binary"
                        .into(),
                    "search (red) then refines between the last point above and the first below.".into(),
                ],
            )
        }
        _ => unreachable!("checked above"),
    };
    let pixel = (x, PROBE_SIZE / 2);
    let mut inspections: Vec<Inspection> = Vec::new();
    for s in &setups {
        let mut i = inspect::inspect(
            renderer,
            &s.effect,
            &material,
            &plane,
            &scene,
            &s.values,
            (PROBE_SIZE, PROBE_SIZE),
            pixel,
        )?;
        i.technique = s.label.clone();
        inspections.push(i);
    }
    let ratios: Option<Vec<f64>> = (name == "48")
        .then(|| assets::bakers::cone::cone_ratios_of(&field, &assets::bakers::Progress::new("cone map")));
    let cone_ratio = |uv: DVec2| -> f64 {
        let Some(r) = &ratios else { return 0.0 };
        let (w, h) = (field.width, field.height);
        let i = ((uv.x.rem_euclid(1.0) * w as f64) as usize).min(w - 1);
        let j = ((uv.y.rem_euclid(1.0) * h as f64) as usize).min(h - 1);
        r[j * w + i]
    };
    let extras =
        Extras { secant: name == "46", cone_ratio: if name == "48" { Some(&cone_ratio) } else { None } };
    let plot_size = (size * 27 / 10, size * 7 / 5);
    let plot_title = inspect::title(&inspections, None);
    let plot = inspect::plot_with(&inspections, &plot_title, plot_size, &extras)?;
    let picture = marked(renderer, &setups[0], &material, &plane, &scene, x, plot_size.1)?;
    caption.push(format!(
        "Bricks, the plane at 60 degrees, pixel {},{} of {PROBE_SIZE}x{PROBE_SIZE} - {rule}.",
        pixel.0, pixel.1
    ));
    for i in &inspections {
        caption.push(format!("{}.", i.summary()));
    }
    Ok(Some(figure_panel(
        title,
        &[("the pixel (yellow cross)".into(), picture), ("its ray, as the shader traced it".into(), plot)],
        &caption,
    )))
}
