//! The `relaxed_cone` baker: a relaxed cone map for relaxed cone stepping (thesis §6.4.1 and
//! its reference \[9\]: F. Policarpo, M. M. Oliveira, "Relaxed Cone Stepping for Relief
//! Mapping", GPU Gems 3 ch. 18, 2007), built as R. Bán, G. Valasek et al. ("Robust Cone Step
//! Mapping", EGSR 2024) show it must be for the bilinear field.
//!
//! **Definition.** A relaxed cone may enter the surface, but a viewing ray inside it may
//! cross the surface only once: once below, it must not come out again before leaving the
//! cone. A tracer standing on the cone's axis above the apex steps to the cone's edge and
//! knows it crossed at most once, so a binary search between its last two positions finds
//! the hit. A ray comes out of the solid at a surface point y only where the surface falls
//! away from the axis (its depth grows along the ray's horizontal direction, f(y) =
//! ∇D(y)·(y − p) > 0); nearly horizontal rays from just above y's depth reach every such y
//! shallower than the apex. So the relaxed ratio of texel p is the least of
//! `|y − p| / (d_p − D(y))` over the points y where the surface falls away from p and lies
//! above the apex — the conservative cone's minimum, over the falling part of the field only.
//!
//! **Where the original goes wrong.** GPU Gems 3's preprocessor considers only the rays from
//! the top of the apex's column through each texel centre, and finds where they come out by
//! stepping a fixed number of times: flatter rays from lower on the axis come out sooner,
//! and steps skip thin walls, so its cones can be too wide (a test finds rays that enter the
//! surface and come out again inside them).
//!
//! **Per cell**, exactly and conservatively: over a bilinear patch f is bilinear too, so a
//! cell holds a falling point only if f > 0 at one of its corners; a falling cell bounds the
//! cone by the least of `distance / (d_p − shallowest corner)` over those of its 8 × 8
//! sub-squares that have a falling corner (f and D are bilinear, their extremes on a square
//! lie at its corners). For a cell around the apex, on every line from p the patch is a
//! quadratic D(t) = d_p + a·t + b·t²; falling and shallower at once needs b > 0 and gives a
//! ratio above 2/|a| ≥ 2/|∇D(p)|, the bound used there. The result is never wider than the
//! exact relaxed cone. Every copy of a cell within one texture unit of p counts (farther
//! ones allow a ratio above 1): unlike the conservative bound, the falling test depends on
//! which side of p a copy lies.

use super::cells::{
    gap, min_by_search, min_over_all_cells, Apex, CellBound, Cells, Member, Patch, Strip, MAX_RATIO,
};
use super::cone::encode;
use super::{Baked, Baker, ParamSpec, Progress, TexelFormat};
use crate::assets::{DepthField, HeightMap};

/// `map = "relaxed_cone"`.
pub struct RelaxedCone;

impl Baker for RelaxedCone {
    fn name(&self) -> &'static str {
        "relaxed_cone"
    }
    fn summary(&self) -> &'static str {
        "relaxed cone map for relaxed cone stepping (Sec. 6.4.1, GPU Gems 3 ch. 18), corrected for the bilinear field (Ban et al. 2024)"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8: R = depth 1 - h (as the normal map's alpha), G = sqrt(relaxed cone ratio) rounded down, B = 0, A = 255"
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[]
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    /// 2: the falling test in exact 255ths (cones at ties of f = 0 are wider).
    fn version(&self) -> u32 {
        2
    }
    fn bake(&self, height: &HeightMap, _params: &[f32], progress: &Progress) -> Baked {
        let d = DepthField::from_height(height);
        Baked::Rgba8(encode(&d, &relaxed_cone_ratios_of(&d, progress)))
    }
}

/// Sub-squares per cell side for the falling test.
const SPLIT: usize = 8;

/// The sub-squares' grid lines, k / SPLIT (exact: SPLIT is a power of two), looked up rather
/// than converted in the search below (11.06 → 10.86 G instructions on the 512² egg crate).
const GRID: [f64; SPLIT + 1] = {
    let mut grid = [0.0; SPLIT + 1];
    let mut k = 0;
    while k <= SPLIT {
        grid[k] = k as f64 / SPLIT as f64;
        k += 1;
    }
    grid
};

/// The relaxed bound of [the module](self).
pub struct Relaxed;

/// Quadrant subsets: a cell can fall away from p toward (sx, sy) only if one of its corner
/// gradients points that way along x or y (f = ∇D·(y − p) > 0 needs sx·∂D/∂x > 0 or
/// sy·∂D/∂y > 0).
const QUADRANTS: [(i8, i8); 4] = [(1, 1), (-1, 1), (1, -1), (-1, -1)];

fn may_fall(cells: &Cells, k: usize, sx: i8, sy: i8) -> bool {
    (0..4).any(|c| {
        let (gx, gy) = cells.gradient_bytes(k, c);
        sx as i32 * gx > 0 || sy as i32 * gy > 0
    })
}

impl CellBound for Relaxed {
    fn bound(&self, cells: &Cells, p: Apex, a: i64, b: i64, best: f64) -> f64 {
        let k = cells.index(p.i, p.j, a, b);
        let dp = p.depth;
        let cell_min = cells.min(k);
        if cell_min >= dp {
            return MAX_RATIO;
        }
        let (gx, gy) = (gap(a as f64, a as f64 + 1.0), gap(b as f64, b as f64 + 1.0));
        let apex_cell = gx == 0.0 && gy == 0.0;
        // The cell's own bound first, squared (no root): most cells the search reaches
        // cannot narrow the cone below `best`, and this needs no corner of the cell.
        let (w, h) = (cells.width as f64, cells.height as f64);
        let bar = best.min(MAX_RATIO);
        let limit = bar * (dp - cell_min) * (w * h);
        if !apex_cell && cells.scaled_distance_squared(gx, gy) >= limit * limit * (1.0 + 1e-9) {
            return MAX_RATIO;
        }
        let corner_depths = cells.corners(k);
        let patch = Patch::of(corner_depths);
        // p in the cell's local coordinates (texels): the cell is [0, 1]², p at (px, py).
        let (px, py) = (-a as f64, -b as f64);
        // f in 255ths of depth, from the corners' bytes: exact on the sub-squares' grid of
        // 1/SPLIT (whole numbers times eighths), so its sign is the true one — the one the
        // pyramid's slopes, held in whole 255ths, bound.
        let (ia, ib, ic) = cells.patch_bytes(k);
        let (ia, ib, ic) = (ia as f64, ib as f64, ic as f64);
        let f = |x: f64, y: f64| (ia + ic * y) * (x - px) + (ib + ic * x) * (y - py);
        const CORNERS: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
        let corner_f = CORNERS.map(|(x, y)| f(x, y));
        if corner_f.iter().all(|&f| f <= 0.0) {
            return MAX_RATIO;
        }
        if apex_cell {
            // p is the corner (px, py) of this cell.
            let g = cells.slope(patch.gradient(px, py));
            return if g > 0.0 { (2.0 / g).min(MAX_RATIO) } else { MAX_RATIO };
        }
        let coarse = (cells.distance(gx, gy) / (dp - cell_min)).min(MAX_RATIO);
        if coarse >= best {
            return MAX_RATIO; // cannot narrow the cone below `best`
        }
        let depth = |x: f64, y: f64| patch.depth(x, y);
        // Before the sub-squares, a bound that takes distance, depth and the falling test
        // together. A sub-square S narrows the cone only if dist(S) < bar · (dp − D(z)), z its
        // shallowest corner. Along the unit vector u from p to the cell's centre (texture
        // units), dist(S) ≥ u · (z − p) − δ, δ the most u · y varies over a sub-square; so S
        // does not where g(z) = u · (z − p) + bar · (D(z) − dp) ≥ δ. And S counts only if one
        // of its corners falls (f > 0), so f(z) > −V, V the most f varies across a
        // sub-square. Both g and F = f + V are bilinear in y, and so is g − δ − λ · F for any
        // λ: where that is not negative at the cell's four corners it is nowhere negative on
        // the cell, and then wherever F > 0, g ≥ δ + λ · F ≥ δ — no sub-square narrows the
        // cone. Such a λ ≥ 0 exists where the four corners' constraints g_k − δ ≥ λ · F_k
        // leave one (λ = 0: g ≥ δ on the whole cell, the test alone as it was before the
        // falling part was taken in). Far from p, where the search spends its time refuting
        // cells within a stored step of the answer, u · (z − p) is within a hair of the
        // distance, and this refutes most of them with four corners in place of the search
        // below: the cells whose shallow part does not fall (at a crest) as well as those
        // too far or too deep (on the 1024² diagonal wave, two thirds of the searches that
        // found nothing).
        let (ux, uy) = ((0.5 - px) / w, (0.5 - py) / h);
        let length = (ux * ux + uy * uy).sqrt();
        let (ux, uy) = (ux / length, uy / length);
        let delta = (ux.abs() / w + uy.abs() / h) / SPLIT as f64;
        // f = k1·x + k2·y + k3·xy + const; across a sub-square (sides 1/SPLIT) it varies by at
        // most V (exact: whole numbers times 64ths, as f).
        let (k1, k2, k3) = (ia - ic * py, ib - ic * px, 2.0 * ic);
        let step = 1.0 / SPLIT as f64;
        let most = |k: f64| k.abs().max((k + k3).abs());
        let v = step * (most(k1) + most(k2)) + k3.abs() * step * step;
        let (mut lo, mut hi, mut held) = (0.0f64, f64::INFINITY, true);
        for ((&(x, y), t), f) in CORNERS.iter().zip(corner_depths).zip(corner_f) {
            // g − δ with a margin far above its rounding, and F.
            let e = ux * (x - px) / w + uy * (y - py) / h + bar * (t - dp) - delta - 1e-12;
            let big_f = f + v;
            if big_f > 0.0 {
                hi = hi.min(e / big_f);
            } else if big_f < 0.0 {
                lo = lo.max(e / big_f);
            } else {
                held &= e >= 0.0;
            }
        }
        if held && lo <= hi {
            return MAX_RATIO;
        }
        // The SPLIT × SPLIT sub-squares, coarse to fine: a square whose distance over the rise
        // of its shallowest corner is not below `least` holds no sub-square that is (the
        // patch's extremes on a square lie at its corners), so it is skipped whole. Only
        // sub-squares below `best` matter (above it this returns MAX_RATIO).
        let mut least = bar;
        // Squares as (x, y, side) in units of `step`, in bytes (so that the stack is set up
        // without a call to memset).
        let mut stack = [(0u8, 0u8, 0u8); 4 * SPLIT.ilog2() as usize + 1];
        let mut len = 1;
        stack[0] = (0, 0, SPLIT as u8);
        while len > 0 {
            len -= 1;
            let (x0, y0, side) = stack[len];
            let (x0, y0, side) = (x0 as usize, y0 as usize, side as usize);
            let (x1, y1) = (x0 + side, y0 + side);
            let (gx0, gx1, gy0, gy1) = (GRID[x0], GRID[x1], GRID[y0], GRID[y1]);
            let corners = [(gx0, gy0), (gx1, gy0), (gx0, gy1), (gx1, gy1)];
            let shallowest = corners.iter().map(|&(x, y)| depth(x, y)).fold(f64::INFINITY, f64::min);
            if shallowest >= dp {
                continue;
            }
            let (gx, gy) =
                (gap(corners[0].0 - px, corners[3].0 - px), gap(corners[0].1 - py, corners[3].1 - py));
            // Squared first: the root only for a sub-square that may come below `least`.
            let square = cells.scaled_distance_squared(gx, gy);
            let limit = least * (dp - shallowest) * (w * h);
            if square >= limit * limit * (1.0 + 1e-9) {
                continue;
            }
            if side > 1 {
                // f is bilinear too (2C·xy plus linear terms), so where it is not positive at
                // a square's four corners it is nowhere positive on it: no sub-square inside
                // can fall away from p.
                if corners.iter().all(|&(x, y)| f(x, y) <= 0.0) {
                    continue;
                }
                // The quarter nearest p last, so it is searched first and `least` falls soon.
                let half = side / 2;
                let near = |o: usize, p: f64| if p < (o + half) as f64 * step { 0 } else { half };
                let (nx, ny) = (near(x0, px), near(y0, py));
                let (fx, fy) = (half - nx, half - ny);
                for (dx, dy) in [(fx, fy), (fx, ny), (nx, fy), (nx, ny)] {
                    stack[len] = ((x0 + dx) as u8, (y0 + dy) as u8, half as u8);
                    len += 1;
                }
            } else if corners.iter().any(|&(x, y)| f(x, y) > 0.0) {
                least = least.min(cells.distance(gx, gy) / (dp - shallowest));
            }
        }
        if least >= best {
            return MAX_RATIO;
        }
        // Never below the cell's own bound (sub-square depths may round a hair lower).
        least.max(coarse).min(MAX_RATIO)
    }

    /// Every copy of a cell within one texture unit: the falling test depends on the side a
    /// copy lies on, so the nearest copy alone is not enough (beyond one unit, ratio ≥ 1).
    fn window(&self, n: usize) -> std::ops::Range<i64> {
        -(n as i64)..n as i64
    }

    fn subset(&self, sx: i8, sy: i8) -> usize {
        1 + QUADRANTS.iter().position(|&q| q == (sx, sy)).unwrap_or(0)
    }

    fn falls_only(&self) -> bool {
        true
    }

    /// The sub-squares: away from the apex the bound is the least over the falling ones
    /// (or the cell's own bound, above that least).
    fn square_side(&self) -> Option<f64> {
        Some(1.0 / SPLIT as f64)
    }

    /// The shallowest corner of the sub-squares that have a corner where the surface may
    /// fall away from some texel for which the cell lies on `strip`, and how far into the
    /// cell the nearest of them begins. On a strip f is linear in the cell's offset along
    /// it, which runs over a half-line, so a corner may fall where the gradient along the
    /// strip points away from the texel, or is zero and the term across it is positive, or
    /// points toward it and loses to that term at the nearest offset. Every texel's falling
    /// sub-squares are among these, so their distance over the rise of this depth never
    /// exceeds the bound.
    fn strip_depth(&self, cells: &Cells, k: usize, strip: Strip) -> (f64, f64) {
        let (ia, ib, ic) = cells.patch_bytes(k);
        let (ia, ib, ic) = (ia as f64, ib as f64, ic as f64);
        let patch = Patch::of(cells.corners(k));
        // In the strip's axes, u along it and v across (x and y for a row), the gradient
        // along is g(v) = ga + C·v and the term across e(u, v) = (gc + C·u)(v + across).
        let (ga, gc) = if strip.rows { (ia, ib) } else { (ib, ia) };
        let xy = |u: f64, v: f64| if strip.rows { (u, v) } else { (v, u) };
        let depth = |u: f64, v: f64| {
            let (x, y) = xy(u, v);
            patch.depth(x, y)
        };
        let across = strip.across as f64;
        // The offset along runs over u + REACH.. (ahead) or ..= u − REACH − 1 (behind).
        let reach = Strip::REACH as f64;
        let (sign, reach) = if strip.ahead { (1.0, reach) } else { (-1.0, -reach - 1.0) };
        let step = 1.0 / SPLIT as f64;
        // The grid points of a line across v that may fall, as bits.
        let line = |v: f64| -> u16 {
            let g = ga + ic * v;
            if sign * g > 0.0 {
                return (1 << (SPLIT + 1)) - 1; // along the strip, away from the texel
            }
            // g (u + reach) + (gc + C u)(v + across), linear in u; exact, as the bound's f
            // (whole numbers times 64ths).
            let (c0, c1) = (g * reach + gc * (v + across), g + ic * (v + across));
            let mut bits = 0;
            for i in 0..=SPLIT {
                bits |= ((c0 + c1 * (i as f64 * step) > 0.0) as u16) << i;
            }
            bits
        };
        let (first, last) = (line(0.0), line(1.0));
        if (first | last) & (1 | 1 << SPLIT) == 0 {
            // f ≤ 0 at the cell's corners for every such texel, so on the whole cell.
            return (1.0, 0.0);
        }
        // Each row of sub-squares between lines j and j + 1: the sub-squares with a corner
        // that may fall, their corners, and the least depth there — depth is linear along
        // a line, so at the first or the last of them.
        let mut lines = [0u16; SPLIT + 1];
        lines[0] = first;
        lines[SPLIT] = last;
        for (j, bits) in lines.iter_mut().enumerate().take(SPLIT).skip(1) {
            *bits = line(j as f64 * step);
        }
        let (mut shallowest, mut nearest) = (1.0f64, SPLIT as u32);
        for j in 0..SPLIT {
            let either = lines[j] | lines[j + 1];
            if either == 0 {
                continue;
            }
            let squares = (either | either >> 1) & ((1 << SPLIT) - 1);
            let points = squares | squares << 1;
            let (first, last) = (points.trailing_zeros(), 15 - points.leading_zeros());
            // Sub-squares the offset along lies beyond: those before the first (ahead) or
            // after the last (behind).
            nearest = nearest.min(if strip.ahead { first } else { SPLIT as u32 - last });
            let (lo, hi) = (first as f64 * step, last as f64 * step);
            let (v0, v1) = (j as f64 * step, (j + 1) as f64 * step);
            shallowest =
                shallowest.min(depth(lo, v0)).min(depth(hi, v0)).min(depth(lo, v1)).min(depth(hi, v1));
        }
        (shallowest, nearest as f64 * step)
    }

    fn subsets(&self) -> Vec<Member<'_>> {
        QUADRANTS
            .iter()
            .map(|&(sx, sy)| Box::new(move |cells: &Cells, k: usize| may_fall(cells, k, sx, sy)) as Box<_>)
            .collect()
    }
}

/// Relaxed ratios, every cell for every texel: the reference.
pub fn relaxed_cone_brute_force(height: &HeightMap) -> Vec<f64> {
    let d = DepthField::from_height(height);
    min_over_all_cells(&d, &Cells::new(&d), &Relaxed, &Progress::quiet())
}

/// Relaxed ratios by the pyramid search: the same values as [`relaxed_cone_brute_force`].
pub fn relaxed_cone_ratios(height: &HeightMap, progress: &Progress) -> Vec<f64> {
    relaxed_cone_ratios_of(&DepthField::from_height(height), progress)
}

/// [`relaxed_cone_ratios`] of a depth field already made (the baker encodes the map from it
/// too).
pub fn relaxed_cone_ratios_of(d: &DepthField, progress: &Progress) -> Vec<f64> {
    min_by_search(d, &Cells::new(d), &Relaxed, progress)
}

/// GPU Gems 3's relaxed cone preprocessor (ch. 18, Listing 18-1), restated on the CPU for
/// comparison: for each texel shallower than the apex, the ray from the top of the apex's
/// column through it is stepped on (`steps` per unit depth) until it leaves the solid, and
/// the cone may reach no farther than that exit. Kept to show where it goes wrong.
pub fn relaxed_cone_original(height: &HeightMap, steps: usize) -> Vec<f64> {
    let d = DepthField::from_height(height);
    let (w, h) = (d.width, d.height);
    let centre =
        |i: usize, j: usize| glam::DVec2::new((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64);
    let mut out = vec![MAX_RATIO; w * h];
    for pj in 0..h {
        for pi in 0..w {
            let dp = d.data[pj * w + pi];
            let p = centre(pi, pj);
            let mut best = MAX_RATIO;
            for j in 0..h {
                for i in 0..w {
                    let dd = d.data[j * w + i];
                    if dd >= dp {
                        continue;
                    }
                    // Nearest copy on the torus.
                    let mut q = centre(i, j);
                    q.x -= ((q.x - p.x) + 0.5).floor();
                    q.y -= ((q.y - p.y) + 0.5).floor();
                    // Ray from (p, depth 0) through (q, dd), on from q to depth 1 in `steps`.
                    let step_z = (1.0 - dd) / steps as f64;
                    let step_uv = (q - p) / dd.max(1e-9) * step_z;
                    let (mut uv, mut z) = (q + step_uv, dd + step_z);
                    for _ in 1..steps {
                        if d.sample(uv) > z {
                            break; // out of the solid
                        }
                        uv += step_uv;
                        z += step_z;
                    }
                    if z < dp {
                        best = best.min((uv - p).length() / (dp - z));
                    }
                }
            }
            out[pj * w + pi] = best;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::bakers::cells::samples::{assert_same_map, field, inputs, random, strip_fields};
    use crate::assets::bakers::cells::stored;
    use crate::assets::bakers::cone::{cone_ratios, decode_ratio};
    use glam::DVec2;

    #[test]
    fn the_fast_baker_equals_the_brute_force_one() {
        for (name, h) in inputs() {
            assert_same_map(
                &relaxed_cone_ratios(&h, &Progress::quiet()),
                &relaxed_cone_brute_force(&h),
                name,
            );
        }
    }

    #[test]
    fn the_fast_baker_equals_the_brute_force_one_on_smooth_fields_of_odd_sizes() {
        // Smooth fields are where the search skips whole blocks by their slopes, and odd,
        // non-square sizes are where its blocks are cut short at the tile's edge and seen
        // in several copies.
        let tau = std::f64::consts::TAU;
        let waves = field(20, 13, |u, v| 0.5 + 0.4 * (u * 2.0 * tau).sin() * (v * tau).cos());
        let dome = field(17, 17, |u, v| (0.2 - (u - 0.4).powi(2) - (v - 0.6).powi(2)).max(0.0).sqrt() * 2.0);
        let ramp = field(13, 7, |u, _| u);
        for (name, h) in [("waves 20×13", waves), ("dome 17²", dome), ("ramp 13×7", ramp)] {
            assert_same_map(
                &relaxed_cone_ratios(&h, &Progress::quiet()),
                &relaxed_cone_brute_force(&h),
                name,
            );
        }
    }

    #[test]
    fn the_fast_baker_equals_the_brute_force_one_across_bands_and_part_tiles() {
        // The search goes by bands of 32 rows and tiles of 4 × 4 texels, one descent per
        // tile where its texels' bounds agree (smooth fields) and split down to single
        // texels where they do not (noise): fields taller than two bands whose sides are no
        // multiples of 4.
        let waves = field(10, 70, |u, v| 0.5 + 0.4 * (u * 6.3).sin() * (v * 12.6).cos());
        for (name, h) in [("waves 10×70", waves), ("random 7×45", random(7, 45, 11))] {
            assert_same_map(
                &relaxed_cone_ratios(&h, &Progress::quiet()),
                &relaxed_cone_brute_force(&h),
                name,
            );
        }
    }

    #[test]
    fn a_strip_cell_never_bounds_a_cone_below_its_strip_part() {
        // What the search refutes strip cells by: for every texel and every cell lying on
        // one of its strips, the cell's bound is at least the distance to where its part
        // that may fall begins along the strip (and to the cell across it) over the rise of
        // that part's depth.
        for (name, h) in strip_fields() {
            let d = DepthField::from_height(&h);
            let cells = Cells::new(&d);
            let w = d.width as f64;
            let mut tested = 0;
            each_texel_and_cell(&d, |apex, a, b| {
                let Some(strip) = Strip::of(a, b) else { return };
                let k = cells.index(apex.i, apex.j, a, b);
                let (depth, beyond) = Relaxed.strip_depth(&cells, k, Strip::ALL[strip]);
                let (ga, gb) = (a.max(-a - 1).max(0) as f64, b.max(-b - 1).max(0) as f64);
                let (ga, gb) = if strip < 8 { (ga + beyond, gb) } else { (ga, gb + beyond) };
                let rise = apex.depth - depth;
                let least = if rise > 0.0 {
                    ((ga * ga + gb * gb).sqrt() / w / rise).min(MAX_RATIO)
                } else {
                    MAX_RATIO
                };
                let bound = Relaxed.bound(&cells, apex, a, b, MAX_RATIO);
                let (i, j) = (apex.i, apex.j);
                assert!(
                    bound >= least * (1.0 - 1e-12),
                    "{name}: texel ({i}, {j}), cell ({a}, {b}): {bound} below {least}"
                );
                tested += (bound < MAX_RATIO) as usize;
            });
            assert!(tested > 100, "{name}: only {tested} strip cells bound a cone");
        }
    }

    /// Every texel of `d` with every offset (a, b) of a cell copy its search sees (the
    /// relaxed window: a texture unit each way).
    fn each_texel_and_cell(d: &DepthField, mut visit: impl FnMut(Apex, i64, i64)) {
        let (n, m) = (d.width as i64, d.height as i64);
        for j in 0..d.height {
            for i in 0..d.width {
                let apex = Apex { i, j, depth: d.data[j * d.width + i] };
                for b in -m..m {
                    for a in -n..n {
                        visit(apex, a, b);
                    }
                }
            }
        }
    }

    /// [`Relaxed::bound`] by its definition, every sub-square tried and nothing refuted
    /// early: over the sub-squares shallower than the apex with a corner that falls away from
    /// it, the least distance over the rise of the shallowest corner, never below the cell's
    /// own bound; `MAX_RATIO` where there is none. (Not for the cells around the apex.)
    fn bound_by_definition(cells: &Cells, p: Apex, a: i64, b: i64) -> f64 {
        let k = cells.index(p.i, p.j, a, b);
        let (dp, cell_min) = (p.depth, cells.min(k));
        if cell_min >= dp {
            return MAX_RATIO;
        }
        let patch = Patch::of(cells.corners(k));
        let (ia, ib, ic) = cells.patch_bytes(k);
        let (ia, ib, ic) = (ia as f64, ib as f64, ic as f64);
        let (px, py) = (-a as f64, -b as f64);
        let f = |x: f64, y: f64| (ia + ic * y) * (x - px) + (ib + ic * x) * (y - py);
        let coarse =
            cells.distance(gap(a as f64, a as f64 + 1.0), gap(b as f64, b as f64 + 1.0)) / (dp - cell_min);
        let mut least = f64::INFINITY;
        for j in 0..SPLIT {
            for i in 0..SPLIT {
                let (x0, x1, y0, y1) = (GRID[i], GRID[i + 1], GRID[j], GRID[j + 1]);
                let corners = [(x0, y0), (x1, y0), (x0, y1), (x1, y1)];
                let shallowest =
                    corners.iter().map(|&(x, y)| patch.depth(x, y)).fold(f64::INFINITY, f64::min);
                if shallowest < dp && corners.iter().any(|&(x, y)| f(x, y) > 0.0) {
                    let distance = cells.distance(gap(x0 - px, x1 - px), gap(y0 - py, y1 - py));
                    least = least.min(distance / (dp - shallowest));
                }
            }
        }
        if least.is_finite() {
            least.max(coarse).min(MAX_RATIO)
        } else {
            MAX_RATIO
        }
    }

    #[test]
    fn a_cell_is_refuted_only_where_none_of_its_sub_squares_bounds_the_cone() {
        // The bound's early tests (the cell's own distance and depth, its falling corners,
        // the distance-and-depth test over its part that may fall) must never drop a cell
        // whose sub-squares bound the cone below `best`: for every texel and every copy of
        // every cell (but those around the texel), asked with no bar, and just above and
        // just below its bound, it gives its definition's value where that is below `best`
        // and MAX_RATIO where not. (The brute force asks the same bound, so it cannot catch
        // this.)
        let tau = std::f64::consts::TAU;
        let mut fields = strip_fields();
        fields.push(("diagonal wave 32²", field(32, 32, |u, v| 0.5 + 0.45 * (tau * (u + v)).sin())));
        fields.push((
            "crossed waves 28²",
            field(28, 28, |u, v| 0.5 + 0.25 * ((tau * u).sin() + (2.0 * tau * v).cos())),
        ));
        for (name, h) in fields {
            let d = DepthField::from_height(&h);
            let cells = Cells::new(&d);
            let mut bounding = 0;
            each_texel_and_cell(&d, |apex, a, b| {
                if (-1..=0).contains(&a) && (-1..=0).contains(&b) {
                    return;
                }
                let exact = bound_by_definition(&cells, apex, a, b);
                let bars: &[f64] = if exact < MAX_RATIO {
                    &[MAX_RATIO, exact * (1.0 + 1e-6), exact * (1.0 - 1e-6)]
                } else {
                    &[MAX_RATIO]
                };
                for &best in bars {
                    let got = Relaxed.bound(&cells, apex, a, b, best);
                    let want = if exact < best { exact } else { MAX_RATIO };
                    let (i, j) = (apex.i, apex.j);
                    assert!(
                        (got - want).abs() <= 1e-12 * want,
                        "{name}: texel ({i}, {j}), cell ({a}, {b}), best {best}: {got}, by definition {want}"
                    );
                }
                bounding += (exact < MAX_RATIO) as usize;
            });
            assert!(bounding > 1000, "{name}: only {bounding} cells bound a cone");
        }
    }

    #[test]
    fn relaxed_cones_are_never_narrower_than_conservative_ones() {
        for (name, h) in inputs() {
            let (relaxed, conservative) =
                (relaxed_cone_ratios(&h, &Progress::quiet()), cone_ratios(&h, &Progress::quiet()));
            assert!(relaxed.iter().zip(&conservative).all(|(r, c)| stored(*r) >= stored(*c)), "{name}");
        }
        // …and on a relief with slopes facing the apex they are wider.
        let h = field(32, 32, |u, v| ((u * 12.6).sin() * (v * 12.6).sin()) * 0.5 + 0.5);
        let (relaxed, conservative) =
            (relaxed_cone_ratios(&h, &Progress::quiet()), cone_ratios(&h, &Progress::quiet()));
        let wider = relaxed.iter().zip(&conservative).filter(|(r, c)| stored(**r) > stored(**c)).count();
        assert!(wider * 2 > relaxed.len(), "only {wider} of {} cones are wider", relaxed.len());
    }

    /// Rays inside each texel's stored cone (read back from the 8-bit map as a tracer reads
    /// it) that leave the solid after entering it: a crossing out of the surface, which a
    /// relaxed cone forbids. Rays start on the cone's axis at five depths above the apex,
    /// in 16 directions at 5 slopes, and are marched finely through the exact bilinear field.
    fn rays_that_come_out(h: &HeightMap, ratios: &[f64]) -> Vec<String> {
        let d = DepthField::from_height(h);
        let map = encode(&d, ratios);
        let mut bad = Vec::new();
        for j in 0..d.height {
            for i in 0..d.width {
                let c = decode_ratio(map.get_pixel(i as u32, (d.height - 1 - j) as u32)[1]);
                let dp = d.data[j * d.width + i];
                let p = DVec2::new((i as f64 + 0.5) / d.width as f64, (j as f64 + 0.5) / d.height as f64);
                for z0 in [0.0, 0.25, 0.5, 0.75, 0.95].map(|f| f * dp) {
                    for k in 0..16 {
                        let e = DVec2::from_angle(k as f64 * std::f64::consts::TAU / 16.0);
                        for s in [0.05, 0.3, 1.0, 3.0, 10.0] {
                            // Inside the cone while t ≤ c (dp − z0 − s t).
                            let t_max = c * (dp - z0) / (1.0 + c * s);
                            let (mut below, n) = (false, 400);
                            for m in 0..=n {
                                let t = t_max * m as f64 / n as f64;
                                let gap = (z0 + s * t) - d.sample(p + e * t);
                                if gap > 1e-9 {
                                    below = true;
                                } else if below && gap < -1e-9 {
                                    bad.push(format!("texel ({i}, {j}) cone {c}: ray from depth {z0:.3} toward {k}/16 at slope {s} comes out at t = {t:.4}"));
                                    break;
                                }
                            }
                        }
                    }
                }
            }
        }
        bad
    }

    #[test]
    fn no_ray_inside_a_relaxed_cone_comes_out_of_the_surface() {
        for (name, h) in inputs() {
            let bad = rays_that_come_out(&h, &relaxed_cone_ratios(&h, &Progress::quiet()));
            assert!(bad.is_empty(), "{name}: {} rays, first: {}", bad.len(), bad[0]);
        }
    }

    #[test]
    fn the_original_preprocessor_makes_cones_that_rays_come_out_of() {
        // Bán et al. 2024: GPU Gems 3's relaxed cones are not always relaxed cones on the
        // bilinear field. With its 64-step search, random reliefs show rays entering and
        // leaving the surface inside them; the cones built here have none (test above).
        let h = random(16, 16, 7);
        let original = relaxed_cone_original(&h, 64);
        let bad = rays_that_come_out(&h, &original);
        assert!(!bad.is_empty(), "the original cones held on this field");
        let ours = relaxed_cone_ratios(&h, &Progress::quiet());
        let wider = original.iter().zip(&ours).filter(|(o, r)| stored(**o) > stored(**r)).count();
        assert!(wider > 0, "the original cones are nowhere wider than the corrected ones");
    }
}
