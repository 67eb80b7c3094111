//! The original relief texture mapping (thesis §6.1.1; M. M. Oliveira, G. Bishop,
//! D. McAllister, "Relief Texture Mapping", SIGGRAPH 2000): for the current camera, the
//! relief texture — colour plus a displacement per texel — is *pre-warped* on the CPU so
//! that ordinary texture mapping of the result onto the polygon shows the relief with its
//! parallax. The warp is a 3D image warp factored as pre-warp ∘ texture mapping
//! (§6.1.1.4, "plane-plus-parallax").
//!
//! **The source camera** (eq. 6.1.1.4.1) is parallel: a texel (u_s, v_s) with displacement
//! `displ` is the point ẋ = Ċ_s + a·u_s + b·v_s + f·displ, where Ċ_s is the polygon's
//! corner at (u, v) = (0, 0), a and b its edges along u and v (object space), and f the
//! direction and length of a unit of displacement. relieflab's reliefs go *down* from the
//! polygon (depth 1 lies `depth_scale` texture units below it, §6.1.2), so here
//! displ = depth = 1 − h and f = −N · depth_scale · |a|.
//!
//! **The pre-warp** (§6.1.1.4): a texel moves to where the ray from the eye Ċ_t through its
//! point ẋ meets the polygon, which works out to the thesis's
//!
//! ```text
//!     u_i = (u_s + k1·displ) / (1 + k3·displ),   v_i = (v_s + k2·displ) / (1 + k3·displ)
//! ```
//!
//! with, for n = a × b and c = Ċ_s − Ċ_t: k3 = (f·n)/(c·n) and (k1, k2) the coordinates
//! along a and b of g = f − k3·c (g·n = 0, so g lies in the polygon's plane). See
//! [`Constants::new`].
//!
//! **Reconstruction** (§6.1.1.5, Fig. 36) is two 1D passes — every row, then every column of
//! the result — each moving texels along its line and filling the whole pixels between two
//! consecutive ones by linear interpolation (the thesis's pseudocode). **Visibility** comes
//! from the *occlusion-compatible order* (McMillan): along a line, the texels are taken from
//! the far end toward the epipole (e_u = k1/k3, e_v = k2/k3: where a displacement without
//! bound would go), so that of two texels landing on one pixel the one nearer the epipole,
//! which is the one nearer the eye, is written last. Pixels no texel reaches stay empty
//! (alpha 0): the shader discards them.

use glam::Vec3;
use image::RgbaImage;

use crate::assets::{Material, Mesh};

/// The model relief texture mapping was asked to pre-warp for is not one flat polygon.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("relief texture mapping pre-warps the texture of one flat polygon with affine texture coordinates; model `{model}` is not one (use the plane)")]
pub struct NotPlanar {
    pub model: String,
}

/// What relief texture mapping warps, set up once for a material on a polygon: the
/// material's colour at its height map's size, the displacement `1 − h` of each texel, the
/// polygon. The renderer, the figures and the bench all warp through it.
#[derive(Debug, Clone)]
pub struct Relief {
    pub quad: Quad,
    pub width: u32,
    pub height: u32,
    /// The material's colour, resized to the height map's size when it differs.
    pub color: RgbaImage,
    /// depth = 1 − h per texel, h clamped to [0, 1].
    pub displ: Vec<f32>,
}

impl Relief {
    /// `material` on `mesh`, which must be one flat polygon ([`Quad::of`]).
    pub fn new(mesh: &Mesh, material: &Material) -> Result<Relief, NotPlanar> {
        let quad = Quad::of(mesh)?;
        let h = &material.height;
        let color = if material.color.dimensions() == (h.width, h.height) {
            material.color.clone()
        } else {
            image::imageops::resize(&material.color, h.width, h.height, image::imageops::FilterType::Triangle)
        };
        let displ = h.data.iter().map(|v| 1.0 - v.clamp(0.0, 1.0)).collect();
        Ok(Relief { quad, width: h.width, height: h.height, color, displ })
    }

    /// The pre-warp's constants for `eye` (object space) and `depth_scale`: a unit of
    /// displacement moves a point `depth_scale` texture units down (the tracers'
    /// convention), |a| object units per texture unit along u.
    pub fn constants(&self, eye: Vec3, depth_scale: f32) -> Constants {
        let f = -self.quad.normal() * depth_scale * self.quad.a.length();
        Constants::new(&self.quad, f, eye)
    }

    /// `layers` (each at the height map's size: the colour, a normal map) pre-warped for
    /// `eye` and `depth_scale`.
    pub fn warp(&self, layers: &[&RgbaImage], eye: Vec3, depth_scale: f32) -> Warped {
        prewarp(layers, &self.displ, self.width, self.height, self.constants(eye, depth_scale))
    }
}

/// A planar polygon with affine texture coordinates: p(u, v) = origin + a·u + b·v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quad {
    pub origin: Vec3,
    pub a: Vec3,
    pub b: Vec3,
}

impl Quad {
    /// The plane of `mesh`'s texture coordinates, from its first triangle; an error unless
    /// every vertex lies on it (relief texture mapping pre-warps for one planar polygon).
    pub fn of(mesh: &Mesh) -> Result<Quad, NotPlanar> {
        let planar_error = || NotPlanar { model: mesh.name.clone() };
        let t = mesh.indices.get(..3).ok_or_else(planar_error)?;
        let [p0, p1, p2] = [0, 1, 2].map(|k| Vec3::from(mesh.positions[t[k] as usize]));
        let [t0, t1, t2] = [0, 1, 2].map(|k| glam::Vec2::from(mesh.uvs[t[k] as usize]));
        // Solve [p1 - p0, p2 - p0] = [a b] [t1 - t0, t2 - t0].
        let (d1, d2) = (t1 - t0, t2 - t0);
        let det = d1.x * d2.y - d1.y * d2.x;
        if det.abs() < 1e-12 {
            return Err(planar_error());
        }
        let (e1, e2) = (p1 - p0, p2 - p0);
        let a = (e1 * d2.y - e2 * d1.y) / det;
        let b = (e2 * d1.x - e1 * d2.x) / det;
        let origin = p0 - a * t0.x - b * t0.y;
        let quad = Quad { origin, a, b };
        let scale = a.length().max(b.length());
        let fits = mesh
            .positions
            .iter()
            .zip(&mesh.uvs)
            .all(|(p, uv)| (quad.at(uv[0], uv[1]) - Vec3::from(*p)).length() <= 1e-4 * scale.max(1e-6));
        if !fits || a.cross(b).length() < 1e-12 {
            return Err(planar_error());
        }
        Ok(quad)
    }

    pub fn at(&self, u: f32, v: f32) -> Vec3 {
        self.origin + self.a * u + self.b * v
    }

    pub fn normal(&self) -> Vec3 {
        self.a.cross(self.b).normalize()
    }
}

/// The pre-warp's constants for one eye (§6.1.1.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constants {
    pub k1: f32,
    pub k2: f32,
    pub k3: f32,
}

impl Constants {
    /// For the polygon `quad`, a displacement of 1 moving a point by `f`, and the eye at
    /// `eye` (object space).
    ///
    /// **From the thesis's coefficients (§6.1.1.4).** Its projection of a source texel into
    /// the target camera is u_t = (A·u_s + B·v_s + D + C'·displ) / (I·u_s + J·v_s + L +
    /// K'·displ) (and v_t with E, F, G', H), with A = a_s·(b_t × c_t), C' = f_s·(b_t × c_t),
    /// F = b_s·(c_t × a_t), G' = f_s·(c_t × a_t), K' = f_s·(a_t × b_t), L = (Ċ_s − Ċ_t)·(a_t
    /// × b_t), … The pre-warp only needs the camera's centre, so take the target's image
    /// plane to be the polygon itself: a_t = a, b_t = b, c_t = c = Ċ_s − Ċ_t. Then every
    /// coefficient with a repeated vector vanishes (B = D = E = H = I = J = 0: a triple product
    /// with two equal factors), and u_t = (A·u_s + C'·displ) / (L + K'·displ). Texture mapping
    /// is the same with displ = 0: A·u_i / L. Equating the two (the thesis's next step),
    ///
    /// ```text
    ///     u_i = (u_s + (C'/A)·displ) / (1 + (K'/L)·displ),   v_i = (v_s + (G'/F)·displ) / (1 + (K'/L)·displ)
    /// ```
    ///
    /// so k1 = C'/A = f·(b × c) / a·(b × c), k2 = G'/F = f·(c × a) / b·(c × a), k3 = K'/L =
    /// f·n / c·n with n = a × b. Below, the same k3, and (k1, k2) as the coordinates of
    /// g = f − k3·c along a and b: g·(b × c) = f·(b × c) because c·(b × c) = 0, so it is the
    /// same number (the test `the_constants_are_the_thesis_ratios` checks it).
    pub fn new(quad: &Quad, f: Vec3, eye: Vec3) -> Constants {
        let n = quad.a.cross(quad.b);
        let c = quad.origin - eye;
        let k3 = f.dot(n) / c.dot(n);
        let g = f - c * k3;
        // g in the basis (a, b) of the plane: solve the 2×2 Gram system.
        let (aa, ab, bb) = (quad.a.dot(quad.a), quad.a.dot(quad.b), quad.b.dot(quad.b));
        let (ga, gb) = (g.dot(quad.a), g.dot(quad.b));
        let det = aa * bb - ab * ab;
        Constants { k1: (ga * bb - gb * ab) / det, k2: (gb * aa - ga * ab) / det, k3 }
    }

    /// Where texel (u_s, v_s) with displacement `displ` goes: the thesis's (u_i, v_i).
    pub fn warp(&self, u: f32, v: f32, displ: f32) -> (f32, f32) {
        let w = 1.0 + self.k3 * displ;
        ((u + self.k1 * displ) / w, (v + self.k2 * displ) / w)
    }
}

/// What a pre-warped texel carries: the channels of every image warped together (colour,
/// normal, …), then the source's (u_s, v_s, displ), which the `hit` output reports.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Texel<const N: usize> {
    values: [f32; N],
    /// The target coordinate along the other axis (v_i in the horizontal pass).
    other: f32,
}

fn lerp<const N: usize>(a: &Texel<N>, b: &Texel<N>, t: f32) -> Texel<N> {
    let mut values = [0.0; N];
    for (k, v) in values.iter_mut().enumerate() {
        *v = a.values[k] + (b.values[k] - a.values[k]) * t;
    }
    Texel { values, other: a.other + (b.other - a.other) * t }
}

/// One line of a 1D pass: `input[k]` = (position along the line in pixels, texel), None
/// where the line has no texel; returns the line resampled at whole pixels 0..len. The
/// texels are taken from both ends toward `epipole` (pixels; ±∞ when k3 = 0), or away
/// from it when `toward` is false (an eye behind the polygon).
fn resample_line<const N: usize>(
    input: &[Option<(f32, Texel<N>)>],
    len: usize,
    epipole: f32,
    toward: bool,
) -> Vec<Option<Texel<N>>> {
    let mut out: Vec<Option<Texel<N>>> = vec![None; len];
    // The texels whose source position is before the epipole, in increasing order, and
    // those after it, in decreasing order: each run ends nearest the epipole.
    let cut = (0..input.len()).find(|&k| (k as f32) >= epipole).unwrap_or(input.len());
    let mut runs: Vec<Vec<usize>> = vec![(0..cut).collect(), (cut..input.len()).rev().collect()];
    if !toward {
        for r in &mut runs {
            r.reverse();
        }
        runs.reverse();
    }
    for run in runs {
        let mut prev: Option<(f32, Texel<N>)> = None;
        for k in run {
            let Some((x, texel)) = input[k] else {
                prev = None; // a gap in the source: nothing is stretched over it
                continue;
            };
            if let Some((px, ptexel)) = prev {
                // The whole pixels between the previous texel and this one, in the run's
                // direction: a run toward larger positions fills (px, x], toward smaller [x, px).
                let (lo, hi) = if x >= px {
                    (px.floor() as i64 + 1, x.floor() as i64)
                } else {
                    (x.ceil() as i64, px.ceil() as i64 - 1)
                };
                for p in lo.max(0)..=hi.min(len as i64 - 1) {
                    let t = if (x - px).abs() < 1e-9 { 1.0 } else { (p as f32 - px) / (x - px) };
                    out[p as usize] = Some(lerp(&ptexel, &texel, t.clamp(0.0, 1.0)));
                }
            } else if x >= 0.0 && x <= (len - 1) as f32 && (x - x.round()).abs() < 1e-4 {
                out[x.round() as usize] = Some(texel); // a texel exactly on a pixel
            }
            prev = Some((x, texel));
        }
    }
    out
}

/// The three images of Fig. 37 a)–c) for one set of constants: the source, after the
/// horizontal pass, after the vertical pass (the pre-warped texture), each as RGBA8 of the
/// first warped image; and the pre-warped layers.
pub struct Warped {
    pub width: u32,
    pub height: u32,
    /// Per image given, its pre-warped texels (RGBA8, top row first, alpha 0 where empty).
    pub images: Vec<RgbaImage>,
    /// The source (u_s, v_s, displ, 1) each pre-warped pixel shows (−1 where empty), RGBA32F.
    pub source: Vec<f32>,
    /// The first image after the horizontal pass alone (Fig. 37 b).
    pub horizontal: RgbaImage,
}

/// Pre-warps `images` (all the size of `displ`, top row first) with displacement `displ`
/// (row-major, top row first, in [0, 1]) for constants `k`.
pub fn prewarp(images: &[&RgbaImage], displ: &[f32], width: u32, height: u32, k: Constants) -> Warped {
    const CHANNELS: usize = 16; // up to 3 images × RGBA, then u_s, v_s, displ, coverage
    assert!(images.len() <= 3, "at most three images are warped together");
    let (w, h) = (width as usize, height as usize);
    // Texture coordinates ↔ pixels: column x = u·W − ½, row y = (1 − v)·H − ½ (top row first).
    let to_x = |u: f32| u * width as f32 - 0.5;
    let to_y = |v: f32| (1.0 - v) * height as f32 - 0.5;
    let (e_x, e_y, toward) = if k.k3.abs() > 1e-9 {
        (to_x(k.k1 / k.k3), to_y(k.k2 / k.k3), k.k3 > 0.0)
    } else {
        // No perspective: the epipole at infinity along (k1, k2).
        let far = 1e9;
        (if k.k1 >= 0.0 { far } else { -far }, if k.k2 >= 0.0 { -far } else { far }, true)
    };
    let texel = |x: usize, y: usize| -> Texel<CHANNELS> {
        let mut values = [0.0; CHANNELS];
        for (i, img) in images.iter().enumerate() {
            let p = img.get_pixel(x as u32, y as u32).0;
            for c in 0..4 {
                values[i * 4 + c] = p[c] as f32 / 255.0;
            }
        }
        let (u, v) = ((x as f32 + 0.5) / width as f32, 1.0 - (y as f32 + 0.5) / height as f32);
        values[12] = u;
        values[13] = v;
        values[14] = displ[y * w + x];
        values[15] = 1.0;
        Texel { values, other: 0.0 }
    };
    // Horizontal pass: each row's texels move to their u_i, carrying v_i.
    let mut middle: Vec<Option<Texel<CHANNELS>>> = vec![None; w * h];
    for y in 0..h {
        let line: Vec<Option<(f32, Texel<CHANNELS>)>> = (0..w)
            .map(|x| {
                let mut t = texel(x, y);
                let (ui, vi) = k.warp(t.values[12], t.values[13], t.values[14]);
                t.other = to_y(vi);
                Some((to_x(ui), t))
            })
            .collect();
        for (x, t) in resample_line(&line, w, e_x, toward).into_iter().enumerate() {
            middle[y * w + x] = t;
        }
    }
    let horizontal = RgbaImage::from_fn(width, height, |x, y| pixel(&middle[y as usize * w + x as usize]));
    // Vertical pass: each column's texels move to their v_i (carried as `other`).
    let mut done: Vec<Option<Texel<CHANNELS>>> = vec![None; w * h];
    for x in 0..w {
        let line: Vec<Option<(f32, Texel<CHANNELS>)>> =
            (0..h).map(|y| middle[y * w + x].map(|t| (t.other, t))).collect();
        for (y, t) in resample_line(&line, h, e_y, toward).into_iter().enumerate() {
            done[y * w + x] = t;
        }
    }
    let images = (0..images.len())
        .map(|i| {
            RgbaImage::from_fn(width, height, |x, y| match &done[y as usize * w + x as usize] {
                Some(t) => {
                    let c = |k: usize| (t.values[i * 4 + k].clamp(0.0, 1.0) * 255.0).round() as u8;
                    image::Rgba([c(0), c(1), c(2), if t.values[15] > 0.5 { 255 } else { 0 }])
                }
                None => image::Rgba([0, 0, 0, 0]),
            })
        })
        .collect();
    let source = done
        .iter()
        .flat_map(|t| match t {
            Some(t) => [t.values[12], t.values[13], t.values[14], 1.0],
            None => [-1.0; 4],
        })
        .collect();
    Warped { width, height, images, source, horizontal }
}

/// The first image's colour of a pass's texel (the figure's middle stage).
fn pixel<const N: usize>(t: &Option<Texel<N>>) -> image::Rgba<u8> {
    match t {
        Some(t) => {
            let c = |k: usize| (t.values[k].clamp(0.0, 1.0) * 255.0).round() as u8;
            image::Rgba([c(0), c(1), c(2), 255])
        }
        None => image::Rgba([0, 0, 0, 0]),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_constants_are_the_thesis_ratios() {
        use super::*;
        // A tilted, sheared polygon and an eye off to one side.
        let quad = Quad {
            origin: Vec3::new(-1.0, -0.5, 0.2),
            a: Vec3::new(2.0, 0.1, 0.0),
            b: Vec3::new(0.3, 1.8, 0.4),
        };
        let f = -quad.a.cross(quad.b).normalize() * 0.15;
        let eye = Vec3::new(0.7, -2.0, 3.0);
        let k = Constants::new(&quad, f, eye);
        let (a, b, c) = (quad.a, quad.b, quad.origin - eye);
        let k1 = f.dot(b.cross(c)) / a.dot(b.cross(c));
        let k2 = f.dot(c.cross(a)) / b.dot(c.cross(a));
        let k3 = f.dot(a.cross(b)) / c.dot(a.cross(b));
        for (mine, thesis) in [(k.k1, k1), (k.k2, k2), (k.k3, k3)] {
            assert!((mine - thesis).abs() < 1e-5 * thesis.abs().max(1.0), "{k:?} vs ({k1}, {k2}, {k3})");
        }
    }

    use super::*;

    fn plane() -> Mesh {
        crate::assets::resolve_model("plane").unwrap()
    }

    #[test]
    fn the_plane_is_a_quad_and_the_sphere_is_not() {
        let q = Quad::of(&plane()).unwrap();
        // The 2×2 plane facing +Z, uv 0..1.
        assert!((q.a.length() - 2.0).abs() < 1e-5 && (q.b.length() - 2.0).abs() < 1e-5, "{q:?}");
        assert!((q.normal() - Vec3::Z).length() < 1e-5);
        let sphere = crate::assets::resolve_model("sphere").unwrap();
        assert_eq!(Quad::of(&sphere), Err(NotPlanar { model: sphere.name.clone() }));
    }

    #[test]
    fn a_warped_texel_lands_where_the_eye_ray_through_its_point_meets_the_polygon() {
        let q = Quad::of(&plane()).unwrap();
        let f = -q.normal() * 0.3;
        for eye in [Vec3::new(0.4, -1.0, 2.5), Vec3::new(-2.0, 1.5, 1.0), Vec3::new(0.0, 0.0, 5.0)] {
            let k = Constants::new(&q, f, eye);
            for (u, v, d) in [(0.2, 0.7, 0.5), (0.9, 0.1, 1.0), (0.5, 0.5, 0.0)] {
                let x = q.at(u, v) + f * d;
                // The ray eye → x, met with the plane z = 0.
                let t = eye.z / (eye.z - x.z);
                let hit = eye + (x - eye) * t;
                let (ui, vi) = k.warp(u, v, d);
                let expected = q.at(ui, vi);
                assert!((hit - expected).length() < 1e-4, "eye {eye}, ({u}, {v}, {d}): {hit} vs {expected}");
            }
        }
    }

    #[test]
    fn zero_displacement_is_the_identity() {
        let img = RgbaImage::from_fn(16, 8, |x, y| image::Rgba([(x * 15) as u8, (y * 30) as u8, 7, 255]));
        let q = Quad::of(&plane()).unwrap();
        let k = Constants::new(&q, -q.normal() * 0.2, Vec3::new(1.0, 2.0, 3.0));
        let w = prewarp(&[&img], &[0.0; 16 * 8], 16, 8, k);
        assert_eq!(w.images[0], img);
        assert_eq!(w.horizontal, img);
    }

    #[test]
    fn the_occlusion_compatible_order_keeps_the_texel_nearer_the_eye() {
        // One row: a raised block (displ 0) right of a deep floor (displ 1), the eye to the
        // right above the block. Deep texels contract toward the epipole (right), so some
        // floor texels land under the block's: the block, nearer the eye, must win.
        let (w, h) = (32u32, 1u32);
        let img = RgbaImage::from_fn(w, h, |x, _| {
            image::Rgba(if x >= 16 { [255, 0, 0, 255] } else { [0, 0, 255, 255] })
        });
        let displ: Vec<f32> = (0..w).map(|x| if x >= 16 { 0.0 } else { 1.0 }).collect();
        let q = Quad::of(&plane()).unwrap();
        let eye = q.at(1.5, 0.5) + q.normal() * 1.5;
        let k = Constants::new(&q, -q.normal() * 0.5, eye);
        let warped = prewarp(&[&img], &displ, w, h, k);
        let row: Vec<[u8; 4]> = (0..w).map(|x| warped.images[0].get_pixel(x, 0).0).collect();
        // The block (red) keeps every one of its pixels; the floor (blue) is squeezed left of it.
        for (x, p) in row.iter().enumerate().skip(16) {
            assert_eq!(p[..3], [255, 0, 0], "pixel {x} belongs to the block");
        }
        assert!(row[..16].iter().any(|p| p[..3] == [0, 0, 255]), "some floor shows");
    }
}
