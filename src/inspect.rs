//! `relieflab inspect`: one pixel's ray as a cross-section, from the shader itself. The
//! inspection is the core's (the browser draws it with egui); the plot (plotters) native.
//!
//! The probe ([`crate::render::probe`]) gives every height-map fetch the technique made at
//! the pixel, its hit and the pixel's view ray; here they are set against the exact
//! ground truth ([`crate::truth`]): the bilinear depth profile along the ray's footprint
//! and the true first intersection. The plot is the thesis's cross-section (Figs. 22–23,
//! 38–41, 46, 48): x the distance along the footprint in texels, y the depth (the polygon
//! at the top, depth 1 at the bottom), the view ray from the polygon to depth 1, each
//! fetch a numbered marker coloured by its kind, the technique's hit and the exact one.

#[cfg(feature = "native")]
use anyhow::Context;
use anyhow::Result;
use glam::{DVec2, Vec2};
#[cfg(feature = "native")]
use image::RgbaImage;

use crate::assets::{Material, Mesh};
use crate::effect::Effect;
use crate::render::probe::Probed;
use crate::render::{FetchKind, Renderer, Scene, Values};
use crate::truth::{DepthField, Hit};

/// One technique's ray at one pixel, with its ground truth.
#[derive(Debug, Clone)]
pub struct Inspection {
    /// The technique's id (a label).
    pub technique: String,
    pub pixel: (u32, u32),
    pub probed: Probed,
    /// The exact first intersection along the pixel's ray (None where nothing was drawn).
    pub truth: Option<Hit>,
    /// The field the truth and the profile are computed on (the material's height map).
    pub field: DepthField,
    /// Whether the technique traces that field (dual-depth relief traces a model's layers
    /// instead: no truth, no profile).
    pub traces_material: bool,
    /// The technique's `depth_scale` (its ray's slope), for the light ray.
    pub depth_scale: f32,
}

/// Probes `effect` at `pixel` (from the top-left) of a picture `size` of `scene`.
#[allow(clippy::too_many_arguments)]
pub fn inspect(
    renderer: &mut Renderer,
    effect: &Effect,
    material: &Material,
    mesh: &Mesh,
    scene: &Scene,
    values: &Values,
    size: (u32, u32),
    pixel: (u32, u32),
) -> Result<Inspection> {
    let probed = renderer.probe(effect, material, mesh, scene, values, size, pixel)?;
    let field = DepthField::from_height(&material.height);
    let traces_material = !effect
        .passes
        .iter()
        .flat_map(|p| &p.textures)
        .any(|t| matches!(t.source, crate::effect::TextureSource::Baked { model: Some(_), .. }));
    let truth = probed
        .ray
        .filter(|_| traces_material)
        .map(|r| field.first_hit(r.entry.as_dvec2(), r.step.as_dvec2()));
    let depth_scale = values
        .get("depth_scale")
        .map(|v| v.as_f32())
        .or_else(|| effect.editable().find(|(n, _)| *n == "depth_scale").map(|(_, e)| e.default.as_f32()))
        .unwrap_or(0.0);
    Ok(Inspection { technique: effect.id.clone(), pixel, probed, truth, field, traces_material, depth_scale })
}

/// What a cross-section of `inspections` shows — what happened, not the whole footprint:
/// along it (texels) from before the polygon's entry to past the last sample and both hits
/// (a grazing ray runs far beyond where the search stopped), and down to a little below the
/// deepest of them. Returns ((x0, x1), the depth at the bottom).
pub fn extent(inspections: &[Inspection], footprint: &Footprint) -> ((f64, f64), f64) {
    let xs = inspections.iter().flat_map(|i| {
        let fetches = i.probed.fetches.iter().map(|f| footprint.along(f.uv.as_dvec2()));
        fetches
            .chain(i.truth.map(|t| footprint.along(t.uv)))
            .chain(i.hit().map(|(uv, _)| footprint.along(uv.as_dvec2())))
    });
    let (lo, hi) = xs.fold((0.0f64, 1.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
    let pad = (hi - lo) * 0.12 + 0.5;
    let deepest = inspections
        .iter()
        .flat_map(|i| {
            let fetches = i.probed.fetches.iter().flat_map(|f| [f.ray_depth as f64, f.map_depth as f64]);
            fetches.chain(i.truth.map(|t| t.depth)).chain(i.hit().map(|(_, d)| d as f64))
        })
        .fold(0.0f64, f64::max);
    ((lo - pad, hi + pad), (deepest + 0.15).min(1.0) + 0.08)
}

/// The pixel's ray on the texture, measured in texels along it from its entry A: the
/// cross-section's x axis, on the plot and in the browser's inspector alike.
#[derive(Debug, Clone, Copy)]
pub struct Footprint {
    entry: DVec2,
    dir: DVec2,
    texels: DVec2,
    /// How far the ray goes from depth 0 to depth 1, in texels.
    pub length: f64,
}

impl Footprint {
    /// Where `uv` lies along the footprint (its projection on the ray's direction), in texels.
    pub fn along(&self, uv: DVec2) -> f64 {
        ((uv - self.entry) * self.texels).dot(self.dir)
    }

    /// The texture coordinate `x` texels along the footprint.
    pub fn uv_at(&self, x: f64) -> DVec2 {
        self.entry + self.dir * x / self.texels
    }
}

impl Inspection {
    /// The footprint of the pixel's ray, where something was drawn.
    pub fn footprint(&self) -> Option<Footprint> {
        let ray = self.probed.ray?;
        let texels = self.texels();
        let foot = ray.step.as_dvec2() * texels;
        let length = foot.length();
        let dir = if length > 1e-12 { foot / length } else { DVec2::X };
        Some(Footprint { entry: ray.entry.as_dvec2(), dir, texels, length })
    }

    /// The texture's size in texels (u, v).
    fn texels(&self) -> DVec2 {
        DVec2::new(self.field.width as f64, self.field.height as f64)
    }

    /// The technique's hit: (u, v) and depth, as the `hit` output gives them.
    pub fn hit(&self) -> Option<(Vec2, f32)> {
        self.probed.hit.map(|h| (Vec2::new(h[0], h[1]), h[2]))
    }

    /// How far the technique's hit is from the exact one, in texels.
    pub fn hit_error(&self) -> Option<f64> {
        let ((uv, _), truth) = (self.hit()?, self.truth?);
        Some(((uv.as_dvec2() - truth.uv) * self.texels()).length())
    }

    /// How many fetches of each kind, in the order of [`FetchKind::ALL`] (kinds made only).
    pub fn counts(&self) -> Vec<(FetchKind, usize)> {
        FetchKind::ALL
            .iter()
            .map(|&k| (k, self.probed.fetches.iter().filter(|f| f.kind == k).count()))
            .filter(|(_, n)| *n > 0)
            .collect()
    }

    /// The counts by kind in words: "11 linear, 5 binary".
    fn kinds_text(&self) -> String {
        self.counts().iter().map(|(k, c)| format!("{c} {}", k.name())).collect::<Vec<_>>().join(", ")
    }

    /// The counts in words: "16 fetches: 11 linear, 5 binary".
    pub fn counts_text(&self) -> String {
        format!("{} fetches: {}", self.probed.fetches.len(), self.kinds_text())
    }

    /// One line: the counts and the hit error.
    pub fn summary(&self) -> String {
        let n = self.probed.fetches.len();
        let kinds = self.kinds_text();
        let error = match (self.hit_error(), self.traces_material) {
            (Some(e), _) => format!("hit {e:.2} texels from the exact one"),
            (None, false) => "it traces a model's layers, not the material: no exact hit to meet".into(),
            (None, true) => "no hit (nothing drawn there)".into(),
        };
        format!(
            "{} at pixel {},{}: {n} fetches{}; {error}",
            self.technique,
            self.pixel.0,
            self.pixel.1,
            if kinds.is_empty() { String::new() } else { format!(" ({kinds})") }
        )
    }

    /// The CSV: `index,kind,u,v,ray_depth,map_depth`, one row per fetch in the order made,
    /// then the technique's hit and the exact one (their map depth read from the field).
    pub fn csv(&self) -> String {
        let mut out = String::from("index,kind,u,v,ray_depth,map_depth\n");
        for (k, f) in self.probed.fetches.iter().enumerate() {
            out += &format!("{k},{},{},{},{},{}\n", f.kind.name(), f.uv.x, f.uv.y, f.ray_depth, f.map_depth);
        }
        let n = self.probed.fetches.len();
        if let Some((uv, depth)) = self.hit() {
            let map = self.field.sample(uv.as_dvec2());
            out += &format!("{n},hit,{},{},{depth},{map}\n", uv.x, uv.y);
        }
        if let Some(t) = self.truth {
            let map = self.field.sample(t.uv);
            out += &format!("{},truth,{},{},{},{map}\n", n + 1, t.uv.x, t.uv.y, t.depth);
        }
        out
    }
}

/// A plot's title: one technique's name and counts, or the techniques by letter ("A: relief
/// vs B: pom"); at `pixel` when given.
pub fn title(inspections: &[Inspection], pixel: Option<(u32, u32)>) -> String {
    let at = pixel.map_or(String::new(), |(x, y)| format!(" at pixel {x},{y}"));
    match inspections {
        [one] => format!("{}{at}: {}", one.technique, one.counts_text()),
        many => {
            let names: Vec<String> = many
                .iter()
                .enumerate()
                .map(|(k, i)| format!("{}: {}", crate::picture::letter(k), i.technique))
                .collect();
            format!("{}{at}", names.join(" vs "))
        }
    }
}

/// The colour of a fetch kind on the plot (and in the figures).
pub fn kind_colour(kind: FetchKind) -> (u8, u8, u8) {
    match kind {
        FetchKind::Linear => (31, 119, 180),
        FetchKind::Binary => (214, 39, 40),
        FetchKind::Secant => (148, 103, 189),
        FetchKind::Cone => (44, 160, 44),
        FetchKind::Shadow => (230, 145, 0),
    }
}

/// What a plot may draw besides the fetches (the thesis's figures use them).
#[cfg(feature = "native")]
#[derive(Default)]
pub struct Extras<'a> {
    /// The segment of the profile between the last two view-ray fetches, as POM's secant
    /// sees it (Fig. 46).
    pub secant: bool,
    /// The cone ratio at a texture coordinate: each cone fetch's cone drawn (Fig. 48).
    pub cone_ratio: Option<&'a dyn Fn(DVec2) -> f64>,
}

#[cfg(feature = "native")]
/// The cross-section of one or more techniques' rays at one pixel (the first one's ray and
/// profile; the others' fetches beside its own, another marker each), `size` pixels.
pub fn plot(inspections: &[Inspection], title: &str, size: (u32, u32)) -> Result<RgbaImage> {
    plot_with(inspections, title, size, &Extras::default())
}

/// [`plot`] with [`Extras`].
#[cfg(feature = "native")]
pub fn plot_with(
    inspections: &[Inspection],
    title: &str,
    (w, h): (u32, u32),
    extras: &Extras,
) -> Result<RgbaImage> {
    use crate::render::probe::Fetch;
    use plotters::prelude::*;
    let first = inspections.first().context("nothing to plot")?;
    let ray = first.probed.ray.context("nothing was drawn at that pixel: no ray to plot")?;
    crate::picture::register_plot_font();
    let texels = first.texels();
    let footprint = first.footprint().context("nothing was drawn at that pixel: no ray to plot")?;
    let length = footprint.length;
    let along = |uv: DVec2| footprint.along(uv);
    let fail = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot draw the plot: {e}");
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let ((x0, x1), depth) = extent(inspections, &footprint);
        let y_bottom = -depth;
        let (plot, legend) = root.split_horizontally(w.saturating_sub(190));
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y_bottom..0.04)
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("along the ray's footprint (texels)")
            .y_desc("depth (0 = the polygon)")
            .y_label_formatter(&|v| format!("{:.1}", -v + 0.0))
            .light_line_style(RGBColor(238, 238, 238))
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(|e| fail(&e))?;
        // The relief: the exact bilinear depth along the footprint, solid below.
        let samples = 600;
        let profile: Vec<(f64, f64)> = (0..=samples)
            .map(|k| {
                let x = x0 + (x1 - x0) * k as f64 / samples as f64;
                let uv = footprint.uv_at(x);
                (x, -first.field.sample(uv))
            })
            .collect();
        let ground = RGBColor(196, 170, 128);
        if first.traces_material {
            chart
                .draw_series(
                    AreaSeries::new(profile.iter().copied(), -1.08, ground.mix(0.45)).border_style(ground),
                )
                .map_err(|e| fail(&e))?;
        }
        // The view ray, from the polygon (depth 0) to depth 1.
        let view = RGBColor(40, 40, 40);
        // As far as the plot goes: the depth where the ray leaves it on the right or bottom.
        let end = (x1 / length.max(1e-9)).min(-y_bottom).min(1.0);
        chart
            .draw_series(LineSeries::new([(0.0, 0.0), (length * end, -end)], view.stroke_width(2)))
            .map_err(|e| fail(&e))?;
        // The light's ray, down to the hit, when the technique traced one.
        if let (Some((hit_uv, hit_depth)), true) =
            (first.hit(), first.probed.fetches.iter().any(|f| f.kind == FetchKind::Shadow))
        {
            let l = ray.light.as_dvec3();
            let down = -DVec2::new(l.x, l.y) / l.z.max(0.05) * first.depth_scale as f64;
            let hit_uv = hit_uv.as_dvec2();
            let start = hit_uv - down * hit_depth as f64;
            let (r, g, b) = kind_colour(FetchKind::Shadow);
            chart
                .draw_series(LineSeries::new(
                    [(along(start), 0.0), (along(hit_uv), -(hit_depth as f64))],
                    RGBColor(r, g, b).stroke_width(2),
                ))
                .map_err(|e| fail(&e))?;
        }
        // The first technique's cones, each from its apex on the surface up to the polygon.
        if let Some(ratio) = extras.cone_ratio {
            let (r, g, b) = kind_colour(FetchKind::Cone);
            for f in first.probed.fetches.iter().filter(|f| f.kind == FetchKind::Cone) {
                let apex = (along(f.uv.as_dvec2()), -(f.map_depth as f64));
                let half = ratio(f.uv.as_dvec2()) * texels.x * f.map_depth as f64;
                for side in [-1.0, 1.0] {
                    chart
                        .draw_series(LineSeries::new(
                            [apex, (apex.0 + side * half, 0.0)],
                            RGBColor(r, g, b).mix(0.55).stroke_width(1),
                        ))
                        .map_err(|e| fail(&e))?;
                }
            }
        }
        // POM's secant: the profile as the last two samples see it, a straight segment.
        if extras.secant {
            let view: Vec<&Fetch> =
                first.probed.fetches.iter().filter(|f| f.kind != FetchKind::Shadow).collect();
            if let [.., a, b] = view[..] {
                let (r, g, bl) = kind_colour(FetchKind::Secant);
                chart
                    .draw_series(LineSeries::new(
                        [
                            (along(a.uv.as_dvec2()), -(a.map_depth as f64)),
                            (along(b.uv.as_dvec2()), -(b.map_depth as f64)),
                        ],
                        RGBColor(r, g, bl).stroke_width(3),
                    ))
                    .map_err(|e| fail(&e))?;
            }
        }
        let many = inspections.len() > 1;
        for (k, inspection) in inspections.iter().enumerate() {
            let fetches: &[Fetch] = &inspection.probed.fetches;
            // Numbers on the first 40 (a long search would be unreadable): every fetch keeps
            // its marker.
            let label_every = (fetches.len() / 40).max(1);
            for (n, f) in fetches.iter().enumerate() {
                let (r, g, b) = kind_colour(f.kind);
                let colour = RGBColor(r, g, b);
                let p = (along(f.uv.as_dvec2()), -(f.ray_depth as f64));
                let read = (p.0, -(f.map_depth as f64));
                chart
                    .draw_series(LineSeries::new([p, read], colour.mix(0.35).stroke_width(1)))
                    .map_err(|e| fail(&e))?;
                let label = if n % label_every == 0 {
                    if many {
                        format!("{}{}", crate::picture::letter(k), n + 1)
                    } else {
                        format!("{}", n + 1)
                    }
                } else {
                    String::new()
                };
                // One marker shape per technique: dots, triangles, squares, crosses.
                match k {
                    0 => chart.draw_series(std::iter::once(Circle::new(p, 5, colour.filled()))),
                    1 => chart.draw_series(std::iter::once(TriangleMarker::new(p, 6, colour.filled()))),
                    2 => chart.draw_series(std::iter::once(
                        EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], colour.filled()),
                    )),
                    _ => chart.draw_series(std::iter::once(Cross::new(p, 5, colour.stroke_width(2)))),
                }
                .map_err(|e| fail(&e))?;
                if !label.is_empty() {
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at(p)
                                + Text::new(label, (6, -18), ("sans-serif", 14).into_font().color(&colour)),
                        ))
                        .map_err(|e| fail(&e))?;
                }
            }
            // The technique's hit: a black diamond (a square turned).
            if let Some((uv, depth)) = inspection.hit() {
                let p = (along(uv.as_dvec2()), -(depth as f64));
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(p)
                            + Polygon::new(vec![(0, -8), (8, 0), (0, 8), (-8, 0)], BLACK.filled()),
                    ))
                    .map_err(|e| fail(&e))?;
            }
        }
        // The exact hit: a green cross.
        if let Some(t) = first.truth {
            let p = (along(t.uv), -t.depth);
            let green = RGBColor(0, 140, 60);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(p)
                        + PathElement::new(vec![(-9, -9), (9, 9)], green.stroke_width(3))
                        + PathElement::new(vec![(-9, 9), (9, -9)], green.stroke_width(3)),
                ))
                .map_err(|e| fail(&e))?;
        }
        // The legend beside the plot, never over it.
        let mut y = 70;
        let mut entry_line = |text: &str, draw: &dyn Fn(i32) -> Result<()>| -> Result<()> {
            draw(y)?;
            legend
                .draw(&Text::new(text.to_owned(), (34, y - 9), ("sans-serif", 16).into_font().color(&BLACK)))
                .map_err(|e| fail(&e))?;
            y += 28;
            Ok(())
        };
        let kinds: Vec<FetchKind> = FetchKind::ALL
            .into_iter()
            .filter(|k| inspections.iter().any(|i| i.probed.fetches.iter().any(|f| f.kind == *k)))
            .collect();
        for kind in kinds {
            let (r, g, b) = kind_colour(kind);
            entry_line(&format!("{} fetch", kind.name()), &|y| {
                legend.draw(&Circle::new((16, y), 6, RGBColor(r, g, b).filled())).map_err(|e| fail(&e))
            })?;
        }
        entry_line("its hit", &|y| {
            legend
                .draw(&Polygon::new(vec![(16, y - 8), (24, y), (16, y + 8), (8, y)], BLACK.filled()))
                .map_err(|e| fail(&e))
        })?;
        entry_line("exact hit", &|y| {
            let green = RGBColor(0, 140, 60);
            legend
                .draw(&PathElement::new(vec![(8, y - 8), (24, y + 8)], green.stroke_width(3)))
                .map_err(|e| fail(&e))?;
            legend
                .draw(&PathElement::new(vec![(8, y + 8), (24, y - 8)], green.stroke_width(3)))
                .map_err(|e| fail(&e))
        })?;
        if extras.secant {
            let (r, g, b) = kind_colour(FetchKind::Secant);
            entry_line("secant", &|y| {
                legend
                    .draw(&PathElement::new(vec![(4, y), (28, y)], RGBColor(r, g, b).stroke_width(3)))
                    .map_err(|e| fail(&e))
            })?;
        }
        if extras.cone_ratio.is_some() {
            let (r, g, b) = kind_colour(FetchKind::Cone);
            entry_line("its cone", &|y| {
                legend
                    .draw(&PathElement::new(
                        vec![(6, y + 8), (16, y - 8), (26, y + 8)],
                        RGBColor(r, g, b).stroke_width(1),
                    ))
                    .map_err(|e| fail(&e))
            })?;
        }
        entry_line("view ray", &|y| {
            legend.draw(&PathElement::new(vec![(4, y), (28, y)], view.stroke_width(2))).map_err(|e| fail(&e))
        })?;
        entry_line("relief (exact)", &|y| {
            legend
                .draw(&Rectangle::new([(6, y - 7), (26, y + 7)], ground.mix(0.6).filled()))
                .map_err(|e| fail(&e))
        })?;
        // Which marker is whose: the names are in the title.
        if many {
            for k in 0..inspections.len() {
                let marker = ["dots", "triangles", "squares", "crosses"][k.min(3)];
                entry_line(&format!("{}: {marker}", crate::picture::letter(k)), &|_| Ok(()))?;
            }
        }
        root.present().map_err(|e| fail(&e))?;
    }
    let rgb = image::RgbImage::from_raw(w, h, buffer).context("plot buffer")?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}
