//! The dual-depth relief texture of §6.1.4.1 (Policarpo & Oliveira 2006, "Relief Mapping of
//! Non-Height-Field Surface Details"): an object seen orthographically along −Z from the
//! front and from the back, each view's depth in a channel. A point of the relief at depth
//! d is inside the object iff front(u, v) ≤ d ≤ back(u, v), so a ray may pass behind the
//! front layer, through the object's holes and past its outline.
//!
//! From a model: the mesh is rasterised on the CPU (every triangle, both facings) into an
//! N × N grid that holds the nearest and the farthest surface along Z at each texel centre.
//! The object's x–y bounding box, squared and widened by `margin` on every side, fills the
//! tile; depth 0 is the object's nearest point (largest z), 1 its farthest. A texel that
//! no triangle covers holds front = 1, back = 0: an empty interval, so no ray is ever inside
//! there, and bilinear filtering shrinks the interval smoothly to nothing at the outline.
//!
//! From a height map: the height field is the one-layer case, front = 1 − h over a solid
//! floor (back = 1).

use image::{Rgba, RgbaImage};

use super::{Baked, Baker, ParamSpec, Progress, TexelFormat};
use crate::assets::{HeightMap, Mesh};

pub struct DualDepth;

const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "size",
        default: 512.0,
        min: 16.0,
        max: 2048.0,
        doc: "texels along each side (from a model)",
    },
    ParamSpec {
        name: "margin",
        default: 0.05,
        min: 0.0,
        max: 0.4,
        doc: "empty border around the object, as a fraction of its size (from a model)",
    },
];

/// Where the model lies in the tile: what a technique needs to draw it to scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Framing {
    /// The model's extent along Z over the tile's width in model units: the relief's
    /// `depth_scale` that shows the object in its true proportions.
    pub depth_scale: f32,
    /// The tile's width in model units.
    pub tile: f32,
}

/// How `mesh` is framed in the tile with `margin`.
pub fn framing(mesh: &Mesh, margin: f32) -> Framing {
    let (lo, hi) = mesh.bounds();
    let extent = (hi - lo).truncate().max_element().max(1e-6);
    let tile = extent * (1.0 + 2.0 * margin);
    Framing { depth_scale: (hi.z - lo.z) / tile, tile }
}

/// The front and back depth of `mesh` on an `n` × `n` grid (top row first), each in [0, 1];
/// None where no triangle covers the texel centre.
pub fn layers(mesh: &Mesh, n: u32, margin: f32) -> Vec<Option<(f32, f32)>> {
    let (lo, hi) = mesh.bounds();
    let f = framing(mesh, margin);
    let centre = (lo + hi) * 0.5;
    let (x0, y_top) = (centre.x - f.tile * 0.5, centre.y + f.tile * 0.5);
    let depth_range = (hi.z - lo.z).max(1e-6);
    let nf = n as f32;
    // Model → texel units (x right, y down), and depth.
    let project =
        |p: [f32; 3]| ((p[0] - x0) / f.tile * nf, (y_top - p[1]) / f.tile * nf, (hi.z - p[2]) / depth_range);
    let mut out: Vec<Option<(f32, f32)>> = vec![None; (n * n) as usize];
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| project(mesh.positions[t[k] as usize]));
        let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        if area.abs() < 1e-12 {
            continue; // seen edge-on: covers no texel centre
        }
        let min_x = a.0.min(b.0).min(c.0).floor().max(0.0) as u32;
        let max_x = (a.0.max(b.0).max(c.0).ceil() as i64).clamp(0, n as i64) as u32;
        let min_y = a.1.min(b.1).min(c.1).floor().max(0.0) as u32;
        let max_y = (a.1.max(b.1).max(c.1).ceil() as i64).clamp(0, n as i64) as u32;
        for y in min_y..max_y {
            for x in min_x..max_x {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                // Barycentric weights; a centre on an edge counts (both facings are drawn,
                // so a closed mesh has no cracks).
                let w0 = ((b.0 - px) * (c.1 - py) - (b.1 - py) * (c.0 - px)) / area;
                let w1 = ((c.0 - px) * (a.1 - py) - (c.1 - py) * (a.0 - px)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < -1e-6 || w1 < -1e-6 || w2 < -1e-6 {
                    continue;
                }
                let d = (w0 * a.2 + w1 * b.2 + w2 * c.2).clamp(0.0, 1.0);
                let cell = &mut out[(y * n + x) as usize];
                *cell = Some(match *cell {
                    None => (d, d),
                    Some((front, back)) => (front.min(d), back.max(d)),
                });
            }
        }
    }
    out
}

/// What single-layer relief mapping can make of the object: its front layer as a height
/// field (h = 1 − front where the object is, 0 — the floor, depth 1 — elsewhere), on an
/// `n` × `n` grid, as a material of one colour. Fig. 44's left half.
pub fn front_material(mesh: &Mesh, n: u32, margin: f32, colour: [u8; 3]) -> crate::assets::Material {
    let l = layers(mesh, n, margin);
    let data = l.iter().map(|c| c.map(|(front, _)| 1.0 - front).unwrap_or(0.0)).collect();
    let height = HeightMap { width: n, height: n, data };
    let color = RgbaImage::from_pixel(n, n, Rgba([colour[0], colour[1], colour[2], 255]));
    let name = format!("{} front layer", mesh.name);
    crate::assets::Material::from_maps(&name, std::path::Path::new(&name), color, height)
}

/// A depth in [0, 1] as 16 bits, high byte then low byte. The decoding,
/// `hi · 65280/65535 + lo · 255/65535` of the texels (bytes / 255), is linear in them, so
/// bilinear filtering of the two channels filters the 16-bit depth exactly.
pub fn split(v: f32) -> [u8; 2] {
    let q = (v.clamp(0.0, 1.0) * 65535.0).round() as u32;
    [(q >> 8) as u8, (q & 0xff) as u8]
}

/// The depth two texel bytes hold (see [`split`]).
pub fn join(hi: u8, lo: u8) -> f32 {
    (hi as u32 * 256 + lo as u32) as f32 / 65535.0
}

/// The layers as texels: R, G = front depth (16 bits), B, A = back depth; an uncovered
/// texel is front 1, back 0.
fn encode(n: u32, layers: &[Option<(f32, f32)>]) -> RgbaImage {
    RgbaImage::from_fn(n, n, |x, y| {
        let (front, back) = layers[(y * n + x) as usize].unwrap_or((1.0, 0.0));
        let ([r, g], [b, a]) = (split(front), split(back));
        Rgba([r, g, b, a])
    })
}

impl Baker for DualDepth {
    fn name(&self) -> &'static str {
        "dual_depth"
    }
    fn summary(&self) -> &'static str {
        "front and back depth of an object, orthographic along -Z (§6.1.4.1, Policarpo & Oliveira 2006)"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8: R, G = front depth, B, A = back depth, each 16 bits (high byte, low byte: depth = \
         (256·hi + lo)/65535; 0 = the object's nearest point, 1 its farthest); empty texels front 1, back 0 \
         (no depth is inside)"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    fn cached_on_disk(&self) -> bool {
        false
    }
    fn bake(&self, height: &HeightMap, _params: &[f32], progress: &Progress) -> Baked {
        progress.start(1);
        let image = RgbaImage::from_fn(height.width, height.height, |x, y| {
            let [r, g] = split(1.0 - height.data[(y * height.width + x) as usize]);
            Rgba([r, g, 255, 255])
        });
        progress.advance(1);
        Baked::Rgba8(image)
    }
    fn reads_models(&self) -> bool {
        true
    }
    fn bake_model(&self, mesh: &Mesh, params: &[f32], progress: &Progress) -> Option<Baked> {
        let (n, margin) = (params[0].round() as u32, params[1]);
        progress.start(1);
        let image = encode(n, &layers(mesh, n, margin));
        progress.advance(1);
        Some(Baked::Rgba8(image))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_has_the_depths_of_a_sphere_and_nothing_outside_its_outline() {
        let sphere = crate::assets::resolve_model("sphere").unwrap();
        let n = 64;
        let margin = 0.1;
        let l = layers(&sphere, n, margin);
        let f = framing(&sphere, margin);
        // The sphere's radius in texels: half its extent over the tile.
        let (lo, hi) = sphere.bounds();
        let r = (hi.x - lo.x) * 0.5 / f.tile * n as f32;
        let c = n as f32 * 0.5;
        for y in 0..n {
            for x in 0..n {
                let (dx, dy) = (x as f32 + 0.5 - c, y as f32 + 0.5 - c);
                let rho = (dx * dx + dy * dy).sqrt() / r;
                let cell = l[(y * n + x) as usize];
                if rho < 0.9 {
                    // A unit sphere in depth units: front = (1 - sqrt(1 - rho²)) / 2.
                    let (front, back) = cell.expect("inside the outline");
                    let expected = (1.0 - (1.0 - rho * rho).sqrt()) * 0.5;
                    assert!((front - expected).abs() < 0.03, "({x},{y}) front {front} vs {expected}");
                    assert!((back - (1.0 - expected)).abs() < 0.03, "({x},{y}) back {back}");
                } else if rho > 1.1 {
                    assert!(cell.is_none(), "({x},{y}) is outside the outline");
                }
            }
        }
        assert!((f.depth_scale - 1.0 / 1.2).abs() < 0.02, "{f:?}");
    }

    #[test]
    fn the_sixteen_bit_split_round_trips_and_filters_linearly() {
        for k in 0..=1000 {
            let v = k as f32 / 1000.0;
            let [hi, lo] = split(v);
            assert!((join(hi, lo) - v).abs() <= 0.5 / 65535.0 + 1e-7, "{v}");
        }
        // The decoding is linear in the two texels: the mean of two encodings decodes to
        // the mean of the depths (what bilinear filtering computes).
        let (a, b) = (split(0.3), split(0.7001));
        let texel = |x: u8| x as f32 / 255.0;
        let decode = |hi: f32, lo: f32| hi * 65280.0 / 65535.0 + lo * 255.0 / 65535.0;
        let mean = decode((texel(a[0]) + texel(b[0])) / 2.0, (texel(a[1]) + texel(b[1])) / 2.0);
        assert!((mean - (join(a[0], a[1]) + join(b[0], b[1])) / 2.0).abs() < 1e-6);
    }

    #[test]
    fn the_torus_face_on_has_a_hole_through_it_and_a_ring_around_it() {
        // The built-in torus lies in the x-z plane; stand it up to face the front (+Z).
        let mut torus = crate::assets::resolve_model("torus").unwrap();
        for p in &mut torus.positions {
            *p = [p[0], -p[2], p[1]];
        }
        let n = 64;
        let l = layers(&torus, n, 0.05);
        let at = |x: u32, y: u32| l[(y * n + x) as usize];
        assert!(at(n / 2, n / 2).is_none(), "the hole");
        let (lo, hi) = torus.bounds();
        let f = framing(&torus, 0.05);
        // On the ring's middle circle the tube is seen through its full thickness: the two
        // depths are the tube's front and back, symmetric about the middle.
        let ring = ((hi.x - lo.x) * 0.5 - (hi.z - lo.z) * 0.5) / f.tile * n as f32;
        let (front, back) = at(n / 2 + ring.round() as u32, n / 2).expect("the ring");
        assert!(front < 0.1 && back > 0.9, "front {front}, back {back}");
        for (front, back) in l.iter().flatten() {
            assert!(front <= back && *front >= 0.0 && *back <= 1.0);
        }
    }
}
