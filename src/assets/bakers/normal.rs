//! The `normal` baker: the thesis's relief texture (§4.1, §5.1).
//!
//! **Normal map, eq. 4.1.1**: the normal at texel (i, j) is the cross product of the two
//! forward differences `h(i,j)→h(i+1,j)` and `h(i,j)→h(i,j+1)`. With the surface point
//! `P(i,j) = (i/W, j/H, s·h(i,j))` — `s` is the relief depth in texture units, the same
//! `depth_scale` the parallax and relief shaders use — the two vectors are
//! `(1/W, 0, s·Δh_u)` and `(0, 1/H, s·Δh_v)`, and their cross product is parallel to
//! `(−s·W·Δh_u, −s·H·Δh_v, 1)`. Here `j` counts texture rows upward (+v, the binormal), so
//! `j+1` is the image row above; both neighbours wrap, as the materials tile.
//!
//! **Packing, eq. 4.1.2**: `R = (x+1)/2`, `G = (y+1)/2`, `B = (z+1)/2`.
//!
//! **Alpha, §5.1**: the depth of the texel, `1 − h` (0 at the top surface, 1 at the
//! deepest point), so one RGBA texture carries both the normals and the depth, as the
//! thesis's relief texture does.

use glam::Vec3;
use image::RgbaImage;

use super::{Baked, Baker, ParamSpec, Progress, TexelFormat};
use crate::assets::HeightMap;

/// `map = "normal"`: RGB = the normal of eq. 4.1.1 packed by eq. 4.1.2, A = depth `1 − h`.
pub struct Normal;

impl Baker for Normal {
    fn name(&self) -> &'static str {
        "normal"
    }
    fn summary(&self) -> &'static str {
        "the relief texture: normal map from the height field (eq. 4.1.1-4.1.2), depth in alpha (Sec. 5.1)"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8: RGB = (n + 1) / 2 per component (eq. 4.1.2), A = depth 1 - h"
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[ParamSpec {
            name: "depth_scale",
            default: 0.06,
            min: 0.0,
            max: 10.0,
            doc: "relief depth in texture units, the techniques' depth_scale (eq. 4.1.1)",
        }]
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    /// Forward differences over the field: as quick as reading a cache entry back.
    fn cached_on_disk(&self) -> bool {
        false
    }
    fn bake(&self, height: &HeightMap, params: &[f32], _progress: &Progress) -> Baked {
        Baked::Rgba8(normal_depth_map(height, params[0]))
    }
}

/// Eq. 4.1.1 at column `i`, image row `row`.
pub fn normal_at(height: &HeightMap, i: u32, row: u32, depth_scale: f32) -> Vec3 {
    let (i, row) = (i as i64, row as i64);
    let h = height.at_wrapped(i, row);
    let du = height.at_wrapped(i + 1, row) - h; // h(i+1, j) − h(i, j)
    let dv = height.at_wrapped(i, row - 1) - h; // h(i, j+1) − h(i, j): one row up
    let a = Vec3::new(1.0 / height.width as f32, 0.0, depth_scale * du);
    let b = Vec3::new(0.0, 1.0 / height.height as f32, depth_scale * dv);
    a.cross(b).normalize()
}

/// Eq. 4.1.2: a unit vector in [−1, 1]³ to bytes in [0, 255].
///
/// ```
/// use relieflab::assets::bakers::normal::pack;
/// // The flat normal (0, 0, 1) is the familiar normal-map blue.
/// assert_eq!(pack(glam::Vec3::Z), [128, 128, 255]);
/// assert_eq!(pack(glam::Vec3::NEG_X), [0, 128, 128]);
/// ```
pub fn pack(n: Vec3) -> [u8; 3] {
    [n.x, n.y, n.z].map(|c| (((c + 1.0) / 2.0).clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// The inverse of [`pack`], as the shaders do it: `n = 2·rgb − 1`.
pub fn unpack(rgb: [u8; 3]) -> Vec3 {
    Vec3::from(rgb.map(|c| c as f32 / 255.0 * 2.0 - 1.0))
}

/// The normal map of `height` with the depth in alpha (RGBA8, top row first).
pub fn normal_depth_map(height: &HeightMap, depth_scale: f32) -> RgbaImage {
    RgbaImage::from_fn(height.width, height.height, |i, row| {
        let [r, g, b] = pack(normal_at(height, i, row, depth_scale));
        let depth = 1.0 - height.at_wrapped(i as i64, row as i64);
        image::Rgba([r, g, b, (depth.clamp(0.0, 1.0) * 255.0).round() as u8])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> HeightMap {
        let data = (0..h).flat_map(|row| (0..w).map(move |i| (i, row))).map(|(i, row)| f(i, row)).collect();
        HeightMap { width: w, height: h, data }
    }

    #[test]
    fn flat_map_packs_to_half_half_one() {
        let m = normal_depth_map(&map(8, 8, |_, _| 0.25), 0.1);
        for p in m.pixels() {
            // (0, 0, 1) → ((0+1)/2, (0+1)/2, (1+1)/2) = (0.5, 0.5, 1.0) → 127.5 rounds to 128.
            assert_eq!(p.0, [128, 128, 255, 191], "depth 1 − 0.25 = 0.75 → 191");
        }
    }

    #[test]
    fn ramp_along_u_tilts_the_normal_against_u() {
        // h = i/16 rises by 1/16 per texel; s = 0.1, W = 16:
        // (−s·W·Δh, 0, 1) = (−0.1·16·(1/16), 0, 1) = (−0.1, 0, 1) → /√1.01
        let m = map(16, 16, |i, _| i as f32 / 16.0);
        let n = normal_at(&m, 5, 7, 0.1);
        let expect = Vec3::new(-0.1, 0.0, 1.0) / 1.01f32.sqrt();
        assert!((n - expect).length() < 1e-5, "{n} vs {expect}");
        // Packed: R = (1 − 0.099504)/2 · 255 = 114.81 → 115, G = 127.5 → 128, B = 254.38 → 254.
        assert_eq!(pack(n), [115, 128, 254]);
    }

    #[test]
    fn ramp_up_the_image_is_a_ramp_along_v() {
        // Height grows toward the top image row, i.e. along +v: the normal tips toward −v.
        let m = map(16, 16, |_, row| (15 - row) as f32 / 16.0);
        let n = normal_at(&m, 3, 8, 0.1);
        let expect = Vec3::new(0.0, -0.1, 1.0) / 1.01f32.sqrt();
        assert!((n - expect).length() < 1e-5, "{n} vs {expect}");
    }

    #[test]
    fn unpack_inverts_pack_within_a_byte() {
        let n = Vec3::new(0.3, -0.5, 0.81).normalize();
        assert!((unpack(pack(n)) - n).abs().max_element() <= 1.0 / 255.0);
    }
}
