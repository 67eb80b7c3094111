//! The `cone` baker: a conservative cone map for cone step mapping (thesis §6.4.1,
//! J. Dummer, "Cone Step Mapping: An Iterative Ray-Heightfield Intersection Algorithm",
//! 2006).
//!
//! Over each texel's centre, at the relief's depth there, stands the widest upward-opening
//! cone that no part of the height field enters: a ray inside it cannot meet the surface
//! before it reaches the apex's depth, so a tracer may step to the cone's edge. The ratio
//! `c` is horizontal (texture units) over vertical (depth units, 0 = top, 1 = bottom).
//!
//! **The field is the bilinear one the tracers sample**, not just the texel centres: between
//! four texel centres the depth is the bilinear patch, whose shallowest point is its
//! shallowest corner. So, for the apex p at depth d_p and each cell C (the square between
//! four texel centres) that reaches shallower than d_p:
//! - a cell away from p bounds `c ≤ dist(p, C) / (d_p − min depth of C)`;
//! - one of the four cells around p (distance 0) bounds `c ≤ 1 / L`, L the largest
//!   gradient of its patch (at a corner: the gradient of a bilinear patch is affine), since
//!   inside it the depth cannot fall faster than L along any line from p.
//!
//! c(p) is the least of the bounds, capped at 1 (45°, as Dummer's map), and stored as
//! `sqrt(c)` rounded *down* to 8 bits, so the cone read back is never wider than the one
//! computed. Distances wrap, as the materials tile.
//!
//! Three implementations give the same map: [`cone_map_brute_force`] tries every cell for
//! every texel (Θ(N⁴), the reference for tests); [`cone_ratios_by_search`] searches a
//! min-depth pyramid depth first ([`super::cells`]); [`cone_ratios_by_distance`] runs one
//! pair of distance transforms per depth level (`cone_distance.rs`), or one per level on a
//! square field. [`cone_ratios`] picks the one transform per level on square fields, the
//! pair on other terraced ones and the search otherwise.

use image::RgbaImage;

pub use super::cells::MAX_RATIO;
use super::cells::{min_by_search, min_over_all_cells, stored, Cells, Conservative};
use super::{Baked, Baker, ParamSpec, Progress, TexelFormat};
use crate::assets::{DepthField, HeightMap};

/// `map = "cone"`.
pub struct Cone;

impl Baker for Cone {
    fn name(&self) -> &'static str {
        "cone"
    }
    fn summary(&self) -> &'static str {
        "conservative cone map for cone step mapping (Sec. 6.4.1, Dummer 2006), exact for the bilinear field"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8: R = depth 1 - h (as the normal map's alpha), G = sqrt(cone ratio) rounded down, B = 0, A = 255"
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[]
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    fn bake(&self, height: &HeightMap, _params: &[f32], progress: &Progress) -> Baked {
        let d = DepthField::from_height(height);
        Baked::Rgba8(encode(&d, &cone_ratios_of(&d, progress)))
    }
}

/// Cone ratios, every cell for every texel: the reference.
pub fn cone_map_brute_force(height: &HeightMap) -> Vec<f64> {
    let d = DepthField::from_height(height);
    min_over_all_cells(&d, &Cells::new(&d), &Conservative, &Progress::quiet())
}

/// Fields with at most this many depth levels are baked by distance transforms where the
/// one-transform path does not apply (fields that are not square).
pub const DISTANCE_LEVELS: usize = 48;

/// The fast cone ratios, the same stored map as [`cone_map_brute_force`] in every case: on
/// a square field of 3 × 3 to 32768², one distance transform per depth level
/// ([`cone_distance::cone_ratios_square`](super::cone_distance::cone_ratios_square): its
/// time depends on the size and the number of levels, not the shape, and its worst case
/// on smooth fields is a quarter of the search's); on other terraced fields (at most
/// [`DISTANCE_LEVELS`]) a pair of restricted transforms per level; else the pyramid search.
pub fn cone_ratios(height: &HeightMap, progress: &Progress) -> Vec<f64> {
    cone_ratios_of(&DepthField::from_height(height), progress)
}

/// [`cone_ratios`] of a depth field already made (the baker encodes the map from it too).
pub fn cone_ratios_of(d: &DepthField, progress: &Progress) -> Vec<f64> {
    if d.width == d.height && (3..=super::cone_distance::SQUARE_MAX).contains(&d.width) {
        return super::cone_distance::cone_ratios_square(d, progress);
    }
    let cells = Cells::new(d);
    if super::cone_distance::level_count(d) <= DISTANCE_LEVELS {
        super::cone_distance::cone_ratios_by_distance(d, &cells, progress)
    } else {
        min_by_search(d, &cells, &Conservative, progress)
    }
}

/// Cone ratios by one distance transform per depth level, on a square field of 3 × 3 to
/// 32768² (`cone_distance.rs`): stored as the brute force's bytes (each the least ratio
/// stored as its byte), in time that depends on the size and the number of levels, not the
/// shape.
pub fn cone_ratios_by_level(height: &HeightMap, progress: &Progress) -> Vec<f64> {
    let d = DepthField::from_height(height);
    super::cone_distance::cone_ratios_square(&d, progress)
}

/// Cone ratios by distance transforms (`cone_distance.rs`): the brute force's, bit for bit.
pub fn cone_ratios_by_distance(height: &HeightMap, progress: &Progress) -> Vec<f64> {
    let d = DepthField::from_height(height);
    super::cone_distance::cone_ratios_by_distance(&d, &Cells::new(&d), progress)
}

/// Cone ratios by the pyramid search of [`super::cells`] (what `relaxed_cone` uses): per
/// texel a ratio stored as the same byte as the brute force's.
pub fn cone_ratios_by_search(height: &HeightMap, progress: &Progress) -> Vec<f64> {
    let d = DepthField::from_height(height);
    min_by_search(&d, &Cells::new(&d), &Conservative, progress)
}

/// The RGBA8 cone map: depth in R, sqrt(ratio) rounded down in G (image rows top first).
pub fn encode(d: &DepthField, ratios: &[f64]) -> RgbaImage {
    let (w, h) = (d.width as u32, d.height as u32);
    RgbaImage::from_fn(w, h, |x, row| {
        let k = (h - 1 - row) as usize * d.width + x as usize;
        let depth = (d.data[k] * 255.0).round() as u8;
        let cone = stored(ratios[k]);
        image::Rgba([depth, cone, 0, 255])
    })
}

/// The ratio a tracer reads back from the stored byte: (g / 255)².
pub fn decode_ratio(g: u8) -> f64 {
    (g as f64 / 255.0).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::bakers::cells::samples::{assert_same_bytes, assert_same_map, field, inputs};
    use std::f64::consts::TAU;

    #[test]
    fn the_fast_baker_equals_the_brute_force_one() {
        for (name, h) in inputs() {
            let brute = cone_map_brute_force(&h);
            // The distance transforms give the brute force's ratios exactly; the search the
            // same stored bytes.
            assert_eq!(cone_ratios_by_distance(&h, &Progress::quiet()), brute, "{name}");
            assert_same_map(&cone_ratios_by_search(&h, &Progress::quiet()), &brute, name);
            let fast = cone_ratios(&h, &Progress::quiet());
            assert_same_bytes(&fast, &brute, name);
            if h.width == h.height && h.width >= 3 {
                // One transform per level: the brute force's bytes.
                assert_same_bytes(&cone_ratios_by_level(&h, &Progress::quiet()), &brute, name);
            }
            let d = DepthField::from_height(&h);
            assert_eq!(encode(&d, &fast), encode(&d, &brute), "{name}");
        }
    }

    #[test]
    fn the_distance_transforms_equal_the_brute_force_on_random_fields_of_many_shapes() {
        for (k, (w, h)) in
            [(2, 2), (3, 3), (2, 7), (13, 5), (31, 17), (4, 40), (20, 20)].into_iter().enumerate()
        {
            for seed in 1..4u64 {
                let f = crate::assets::bakers::cells::samples::random(w, h, seed * 31 + k as u64);
                let brute = cone_map_brute_force(&f);
                assert_eq!(cone_ratios_by_distance(&f, &Progress::quiet()), brute, "{w}x{h} seed {seed}");
                assert_same_map(&cone_ratios_by_search(&f, &Progress::quiet()), &brute, "random");
            }
        }
    }

    #[test]
    fn one_transform_per_level_equals_the_brute_force_on_square_fields_of_every_size() {
        for n in [3u32, 4, 5, 6, 7, 8, 9, 12, 16, 17, 31, 33] {
            for seed in 1..5u64 {
                let f = crate::assets::bakers::cells::samples::random(n, n, seed * 7 + n as u64);
                let name = format!("{n}² seed {seed}");
                assert_same_bytes(
                    &cone_ratios_by_level(&f, &Progress::quiet()),
                    &cone_map_brute_force(&f),
                    &name,
                );
            }
            // Smooth and terraced, where many cells nearly tie.
            let dome =
                field(n, n, |u, v| (0.2 - (u - 0.5).powi(2) - (v - 0.5).powi(2)).max(0.0).sqrt() * 2.0);
            let steps = field(n, n, |u, v| ((u + v) * 3.0).floor() / 6.0);
            for (name, f) in [("dome", dome), ("steps", steps)] {
                let name = format!("{name} {n}²");
                assert_same_bytes(
                    &cone_ratios_by_level(&f, &Progress::quiet()),
                    &cone_map_brute_force(&f),
                    &name,
                );
            }
        }
    }

    #[test]
    fn one_transform_per_level_equals_the_brute_force_on_smooth_fields_of_many_levels() {
        // Smooth fields of 256 levels and cones reaching across much of the tile: the
        // blocks of levels, their bounds and the groups of blocks all take part (the plan
        // of two workers, as on the CI machine, whatever this one has).
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().expect("a pool of two");
        let n = 80;
        let fields = [
            (
                "hemisphere",
                field(n, n, |u, v| (0.16 - (u - 0.5).powi(2) - (v - 0.5).powi(2)).max(0.0).sqrt() / 0.4),
            ),
            ("low bumps", field(n, n, |u, v| 0.5 + 0.45 * (u * TAU).sin() * (v * TAU).sin())),
            ("waves", field(n, n, |u, v| 0.5 + 0.5 * (u * TAU * 3.0).sin() * (v * TAU * 2.0).cos())),
        ];
        for (name, f) in fields {
            let d = DepthField::from_height(&f);
            let levels = super::super::cone_distance::level_count(&d);
            assert!(levels > 100, "{name}: {levels} levels");
            let fast = pool.install(|| cone_ratios_by_level(&f, &Progress::quiet()));
            assert_same_bytes(&fast, &cone_map_brute_force(&f), name);
        }
    }

    #[test]
    fn no_point_inside_a_stored_cone_is_below_the_surface() {
        for (name, h) in inputs() {
            let d = DepthField::from_height(&h);
            let map = Cone.bake(&h, &[], &Progress::quiet()).into_rgba8();
            let mut samples = 0;
            for row in 0..d.height {
                for x in 0..d.width {
                    let j = d.height - 1 - row;
                    let c = decode_ratio(map.get_pixel(x as u32, row as u32)[1]);
                    let dp = d.data[j * d.width + x];
                    let (pu, pv) = ((x as f64 + 0.5) / d.width as f64, (j as f64 + 0.5) / d.height as f64);
                    // Points on the cone's surface (the widest it allows) at 8 depths × 16 directions.
                    for k in 1..=8 {
                        let depth = dp * (1.0 - k as f64 / 8.0);
                        let radius = c * (dp - depth);
                        for a in 0..16 {
                            let t = a as f64 * std::f64::consts::TAU / 16.0;
                            let (u, v) = (pu + radius * t.cos(), pv + radius * t.sin());
                            let surface = d.sample(glam::DVec2::new(u, v));
                            assert!(surface >= depth - 1e-9, "{name}: texel ({x}, {j}) cone {c}: at depth {depth} the surface is at {surface}");
                            samples += 1;
                        }
                    }
                }
            }
            assert!(samples > 0);
        }
    }

    #[test]
    fn a_ramp_gets_the_cone_its_slope_allows_and_the_top_the_widest() {
        // Height rises by 0.5 over the tile along u (depth falls 0.5 per texture unit): in
        // the middle of the ramp the cone is bounded by that slope, c ≤ 1/0.5 (capped at 1),
        // and by the cells a texel further on (c ≥ 1/(2·0.5) there): it stays open.
        let h = field(64, 4, |u, _| u * 0.5);
        let ratios = cone_ratios(&h, &Progress::quiet());
        let d = DepthField::from_height(&h);
        assert!(ratios.iter().all(|&c| (0.0..=MAX_RATIO).contains(&c)));
        let mid = ratios[2 * d.width + 32];
        assert!(mid > 0.25, "a gentle slope keeps the cone open: {mid}");
        // A steep rise closes it: height 0 → 1 across one texel gives c ≤ 1/64 there.
        let cliff = cone_ratios(&field(64, 4, |u, _| if u < 0.5 { 0.0 } else { 1.0 }), &Progress::quiet());
        assert!(cliff[2 * 64 + 31] <= 1.0 / 64.0 + 1e-12, "{}", cliff[2 * 64 + 31]);
        let flat = cone_ratios(&field(8, 8, |_, _| 0.5), &Progress::quiet());
        assert!(flat.iter().all(|&c| c == MAX_RATIO), "nothing rises above a flat field");
    }
}
