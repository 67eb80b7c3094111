//! The `max_mip` baker: the maximum mipmap the hierarchical tracers walk (`glsl/max_mip/`,
//! `glsl/qdm/`) — A. Tevs, I. Ihrke, H.-P. Seidel, "Maximum Mipmaps for Fast, Accurate, and
//! Scalable Dynamic Height Field Rendering", I3D 2008; M. Drobot, "Quadtree Displacement
//! Mapping with Height Blending", GPU Pro 2010. Not in the thesis: §6.4's search for the
//! intersection carried forward, with a map that takes milliseconds to build, not a cone bake.
//!
//! **What a node holds.** The tracers sample the bilinear field (GL_LINEAR), so the unit is
//! the *cell*: the square between four texel centres, (i, j) to (i + 1, j + 1), wrapped. A
//! bilinear patch's extremes lie at its corners, so a cell's shallowest point is its
//! shallowest corner; a node of level k covers 2^k × 2^k cells (fewer at the tile's right
//! and top edges) and holds the least depth ("the maximum height") of its cells. A ray
//! above that depth cannot meet anything in the node.
//!
//! **The atlas** (one RGBA8 image, so that GLSL 1.10 can read it with `texture2D` and
//! `GL_NEAREST` at texel centres; texture rows bottom-up, as uploaded):
//! - level 0 at texels (i, j), i < W, j < H: the cell's four corner depths
//!   (R, G, B, A) = (t00, t10, t01, t11), the bytes of the relief texture's alpha — the
//!   tracer intersects the patch exactly from them, and takes their least as the node;
//! - level k ≥ 1 at (W + x, Y_k + y), x < ⌈W/2^k⌉, y < ⌈H/2^k⌉, the least depths of the
//!   node's four children (R, G, B, A: the level k − 1 nodes (2x, 2y), (2x + 1, 2y),
//!   (2x, 2y + 1), (2x + 1, 2y + 1)), with Y_k = Σ_{l=1}^{k−1} max(P_h / 2^l, 1), P_h the
//!   power of two ≥ H. The node's own least depth is the least of the four; one read
//!   brings a 2 × 2 block of the level below, so a tracer steps from child to child of a
//!   node it has read without reading again (Tevs et al. read one node per step);
//! - the top row (texture row AH − 1, read at v = 0.99999): texel 0 holds W and H as
//!   16-bit numbers (R·256 + G, B·256 + A), so the shader derives the whole layout.
//!
//! Levels go up to K = log2 of the power of two ≥ max(W, H), one node per tile.

use image::{Rgba, RgbaImage};

use super::{Baked, Baker, ParamSpec, Progress, TexelFormat};
use crate::assets::{DepthField, HeightMap};

/// `map = "max_mip"`.
pub struct MaxMip;

impl Baker for MaxMip {
    fn name(&self) -> &'static str {
        "max_mip"
    }
    fn summary(&self) -> &'static str {
        "maximum mipmap of the bilinear field for hierarchical tracing (Tevs et al. 2008, Drobot 2010; beyond the thesis)"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8 atlas: level 0 = each cell's corner depths (t00, t10, t01, t11); level k = the least depths of its four children (level k - 1 nodes 2x+i, 2y+j as R, G, B, A); top row: W, H as 16-bit numbers"
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[]
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    fn cached_on_disk(&self) -> bool {
        false // milliseconds: as quick to bake as to read back
    }
    fn bake(&self, height: &HeightMap, _params: &[f32], progress: &Progress) -> Baked {
        Baked::Rgba8(atlas(&Levels::new(height), progress))
    }
}

/// The depth bytes of a height map (rows bottom-up): the tracers' field, as
/// [`DepthField::from_height`] quantises it.
fn depth_bytes(height: &HeightMap) -> Vec<u8> {
    DepthField::from_height(height).data.iter().map(|&d| (d * 255.0).round() as u8).collect()
}

/// The hierarchy: level 0's corners and every level's least depth per node.
pub struct Levels {
    pub width: usize,
    pub height: usize,
    /// Per cell (row-major, bottom row first): its corner bytes t00, t10, t01, t11.
    pub corners: Vec<[u8; 4]>,
    /// Per level: (nodes across, nodes up, least depth per node); level 0 first.
    pub mins: Vec<(usize, usize, Vec<u8>)>,
}

impl Levels {
    pub fn new(height: &HeightMap) -> Levels {
        let (w, h) = (height.width as usize, height.height as usize);
        let d = depth_bytes(height);
        let at = |i: usize, j: usize| d[(j % h) * w + (i % w)];
        let corners: Vec<[u8; 4]> = (0..w * h)
            .map(|k| {
                let (i, j) = (k % w, k / w);
                [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)]
            })
            .collect();
        let base: Vec<u8> = corners.iter().map(|c| c[0].min(c[1]).min(c[2]).min(c[3])).collect();
        let mut mins = vec![(w, h, base)];
        let top = top_level(w, h);
        for _ in 1..=top {
            let (pw, ph, prev) = mins.last().unwrap();
            let (nw, nh) = (pw.div_ceil(2), ph.div_ceil(2));
            let mut next = vec![u8::MAX; nw * nh];
            for y in 0..*ph {
                for x in 0..*pw {
                    let k = (y / 2) * nw + x / 2;
                    next[k] = next[k].min(prev[y * pw + x]);
                }
            }
            mins.push((nw, nh, next));
        }
        Levels { width: w, height: h, corners, mins }
    }

    /// What the atlas holds for node (x, y) of `level` ≥ 1: the least depths of its four
    /// children, the nodes (2x, 2y), (2x + 1, 2y), (2x, 2y + 1), (2x + 1, 2y + 1) of the
    /// level below, as R, G, B, A; a child past the tile's edge (a side that is no power of
    /// two) as 255, the deepest depth, which no ray inside the tile reads.
    pub fn children(&self, level: usize, x: usize, y: usize) -> [u8; 4] {
        let (cw, ch, below) = &self.mins[level - 1];
        [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(dx, dy)| {
            let (i, j) = (2 * x + dx, 2 * y + dy);
            if i < *cw && j < *ch {
                below[j * cw + i]
            } else {
                u8::MAX
            }
        })
    }
}

/// K: the level whose one node covers the whole tile.
pub fn top_level(w: usize, h: usize) -> usize {
    w.max(h).next_power_of_two().trailing_zeros() as usize
}

/// Y_k of the module's layout: where level k ≥ 1 starts, in texture rows.
pub fn level_row(h: usize, k: usize) -> usize {
    let ph = h.next_power_of_two();
    (1..k).map(|l| (ph >> l).max(1)).sum()
}

/// The atlas's size (AW, AH), the metadata row included.
pub fn atlas_size(w: usize, h: usize) -> (usize, usize) {
    let top = top_level(w, h);
    let aw = w + (w.next_power_of_two() >> 1).max(1);
    let ah = h.max(level_row(h, top + 1)) + 1;
    (aw, ah)
}

/// The atlas image (rows top first, as PNGs and the upload take it).
fn atlas(levels: &Levels, progress: &Progress) -> RgbaImage {
    let (w, h) = (levels.width, levels.height);
    let (aw, ah) = atlas_size(w, h);
    progress.start(levels.mins.len() as u64);
    let mut img = RgbaImage::from_pixel(aw as u32, ah as u32, Rgba([255, 255, 255, 255]));
    // Texture row j is image row AH − 1 − j.
    let mut put = |x: usize, j: usize, p: [u8; 4]| img.put_pixel(x as u32, (ah - 1 - j) as u32, Rgba(p));
    for (k, c) in levels.corners.iter().enumerate() {
        put(k % w, k / w, *c);
    }
    progress.advance(1);
    for (level, &(nw, nh, _)) in levels.mins.iter().enumerate().skip(1) {
        let row = level_row(h, level);
        for y in 0..nh {
            for x in 0..nw {
                put(w + x, row + y, levels.children(level, x, y));
            }
        }
        progress.advance(1);
    }
    put(0, ah - 1, [(w >> 8) as u8, (w & 255) as u8, (h >> 8) as u8, (h & 255) as u8]);
    img
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::bakers::cells::samples::{inputs, random};

    /// Reads the atlas back as the shader does: the size from the top row, then the node.
    fn node(img: &RgbaImage, level: usize, x: usize, y: usize) -> [u8; 4] {
        let ah = img.height() as usize;
        let meta = img.get_pixel(0, 0).0;
        let (w, h) =
            (((meta[0] as usize) << 8) | meta[1] as usize, ((meta[2] as usize) << 8) | meta[3] as usize);
        assert_eq!(atlas_size(w, h), (img.width() as usize, ah));
        let (tx, ty) = if level == 0 { (x, y) } else { (w + x, level_row(h, level) + y) };
        img.get_pixel(tx as u32, (ah - 1 - ty) as u32).0
    }

    #[test]
    fn every_node_holds_its_childrens_least_depths_and_its_own_is_its_cells_least_corner() {
        let mut fields = inputs();
        fields.push(("random 37×5", random(37, 5, 3)));
        fields.push(("random 64²", random(64, 64, 11)));
        for (name, hm) in fields {
            let img = MaxMip.bake(&hm, &[], &Progress::quiet()).into_rgba8();
            let d = depth_bytes(&hm);
            let (w, h) = (hm.width as usize, hm.height as usize);
            let depth = |i: usize, j: usize| d[(j % h) * w + i % w];
            for level in 0..=top_level(w, h) {
                let s = 1usize << level;
                for y in 0..h.div_ceil(s) {
                    for x in 0..w.div_ceil(s) {
                        // Brute force: every corner of every cell of the node.
                        let mut least = u8::MAX;
                        for j in y * s..((y + 1) * s).min(h) {
                            for i in x * s..((x + 1) * s).min(w) {
                                for (a, b) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                                    least = least.min(depth(i + a, j + b));
                                }
                            }
                        }
                        let got = node(&img, level, x, y);
                        if level == 0 {
                            assert_eq!(
                                got,
                                [depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1)],
                                "{name}"
                            );
                        } else {
                            let own = got.iter().copied().min().unwrap();
                            assert_eq!(own, least, "{name}: level {level} node ({x}, {y})");
                            // Each channel: the child's least depth, read as the shader
                            // reads that child (its corners' least at level 0).
                            for (c, (dx, dy)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                                let (cx, cy) = (2 * x + dx, 2 * y + dy);
                                let below = 1usize << (level - 1);
                                let expected = if cx * below < w && cy * below < h {
                                    node(&img, level - 1, cx, cy).into_iter().min().unwrap()
                                } else {
                                    u8::MAX
                                };
                                assert_eq!(
                                    got[c], expected,
                                    "{name}: level {level} node ({x}, {y}) child {c}"
                                );
                            }
                        }
                    }
                }
            }
            // The top level is one node: the shallowest point of the whole tile.
            let top = node(&img, top_level(w, h), 0, 0).into_iter().min().unwrap();
            assert_eq!(top, *d.iter().min().unwrap(), "{name}");
        }
    }

    #[test]
    fn the_levels_do_not_overlap_in_the_atlas() {
        for (w, h) in [(1, 1), (2, 2), (3, 5), (5, 3), (7, 1), (256, 256), (300, 17), (1024, 512)] {
            let (aw, ah) = atlas_size(w, h);
            let mut used = vec![false; aw * ah];
            let mut mark = |x: usize, y: usize| {
                assert!(x < aw && y < ah - 1, "{w}×{h}: ({x}, {y}) outside {aw}×{ah}");
                assert!(!used[y * aw + x], "{w}×{h}: ({x}, {y}) used twice");
                used[y * aw + x] = true;
            };
            for j in 0..h {
                for i in 0..w {
                    mark(i, j);
                }
            }
            for level in 1..=top_level(w, h) {
                let s = 1usize << level;
                for y in 0..h.div_ceil(s) {
                    for x in 0..w.div_ceil(s) {
                        mark(w + x, level_row(h, level) + y);
                    }
                }
            }
        }
    }
}
