//! Ground truth for the ray tracers: the exact first intersection of a view ray with the
//! height field **as the GPU samples it**, on the CPU, independent of every shader.
//!
//! The field is the depth the shaders read: the alpha channel of the baked relief texture
//! (8-bit, `1 − h`), filtered as OpenGL filters `GL_LINEAR` with `GL_REPEAT`: texel (i, j)
//! has its centre at ((i + ½)/W, (j + ½)/H), j counting rows up from v = 0 (the texture is
//! uploaded bottom row first), and between four texel centres the depth is the bilinear
//! patch `D = t00 + (t10 − t00)·fx + (t01 − t00)·fy + (t00 − t10 − t01 + t11)·fx·fy`.
//!
//! A ray enters the relief at texture coordinate `a` (depth 0) and moves `r` in the texture
//! per unit of depth (`r = −V.xy / V.z · depth_scale`, as in the shaders). It hits at the
//! smallest d in [0, 1] with `d ≥ D(a + r·d)`. Inside one texel cell fx and fy are linear
//! in d, so `d − D(a + r·d)` is a quadratic in d and its first root is found exactly; the
//! cells are walked in the order the ray crosses them (a 2D DDA), so the cost is the number
//! of cells crossed, not a step count. Arithmetic is in f64.

use glam::{DVec2, Vec2};

pub use crate::assets::DepthField;

/// A hit: texture coordinate (not wrapped into the tile) and depth in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub uv: DVec2,
    pub depth: f64,
}

impl DepthField {
    /// The first intersection of the ray entering at `a` (depth 0) and moving `r` per unit
    /// of depth with the bilinear field. Always some: at depth 1 the ray is at the bottom.
    pub fn first_hit(&self, a: DVec2, r: DVec2) -> Hit {
        let (w, h) = (self.width as f64, self.height as f64);
        // Texel space: x = u·W − ½, y = v·H − ½; per unit depth the ray moves (qx, qy).
        let (x0, y0) = (a.x * w - 0.5, a.y * h - 0.5);
        let (qx, qy) = (r.x * w, r.y * h);
        let (mut i, mut j) = (x0.floor() as i64, y0.floor() as i64);
        let step_i: i64 = if qx > 0.0 { 1 } else { -1 };
        let step_j: i64 = if qy > 0.0 { 1 } else { -1 };
        // Depth at which the ray crosses the next vertical / horizontal cell boundary.
        let crossing = |p0: f64, q: f64, cell: i64| -> f64 {
            if q > 0.0 {
                (cell as f64 + 1.0 - p0) / q
            } else if q < 0.0 {
                (cell as f64 - p0) / q
            } else {
                f64::INFINITY
            }
        };
        let mut d0 = 0.0f64;
        // At most every cell the segment touches, plus slack for rounding.
        let max_cells = (qx.abs() + qy.abs()).ceil() as usize + 4;
        for _ in 0..max_cells {
            let (cx, cy) = (crossing(x0, qx, i), crossing(y0, qy, j));
            let d1 = cx.min(cy).min(1.0).max(d0);
            if let Some(d) = self.root_in_cell(i, j, x0, y0, qx, qy, d0, d1) {
                return Hit { uv: a + r * d, depth: d };
            }
            if d1 >= 1.0 {
                break;
            }
            if cx <= cy {
                i += step_i;
            }
            if cy <= cx {
                j += step_j;
            }
            d0 = d1;
        }
        // Rounding can leave the last cell a hair short of depth 1: the bottom is a hit.
        Hit { uv: a + r, depth: 1.0 }
    }

    /// The smallest d in [d0, d1] where `d − D(d) ≥ 0` inside cell (i, j), if any.
    #[allow(clippy::too_many_arguments)]
    fn root_in_cell(
        &self,
        i: i64,
        j: i64,
        x0: f64,
        y0: f64,
        qx: f64,
        qy: f64,
        d0: f64,
        d1: f64,
    ) -> Option<f64> {
        let (t00, t10, t01, t11) =
            (self.texel(i, j), self.texel(i + 1, j), self.texel(i, j + 1), self.texel(i + 1, j + 1));
        let (a1, b1, c1) = (t10 - t00, t01 - t00, t00 - t10 - t01 + t11);
        let (px, py) = (x0 - i as f64, y0 - j as f64); // fx = px + qx·d, fy = py + qy·d
                                                       // D(d) = k0 + k1·d + k2·d²
        let k0 = t00 + a1 * px + b1 * py + c1 * px * py;
        let k1 = a1 * qx + b1 * qy + c1 * (px * qy + py * qx);
        let k2 = c1 * qx * qy;
        // f(d) = d − D(d) = −k2·d² + (1 − k1)·d − k0
        let f = |d: f64| d - (k0 + k1 * d + k2 * d * d);
        if f(d0) >= 0.0 {
            return Some(d0);
        }
        let (qa, qb, qc) = (-k2, 1.0 - k1, -k0);
        let mut roots = [f64::NAN; 2];
        if qa.abs() < 1e-14 {
            if qb.abs() > 1e-300 {
                roots[0] = -qc / qb;
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                // The numerically stable pair of roots.
                let s = disc.sqrt();
                let t = -0.5 * (qb + qb.signum() * s);
                roots = [t / qa, if t != 0.0 { qc / t } else { f64::NAN }];
            }
        }
        roots
            .into_iter()
            .filter(|d| d.is_finite() && *d >= d0 && *d <= d1)
            .min_by(f64::total_cmp)
            .or_else(|| (f(d1) >= 0.0).then_some(d1))
    }
}

/// The first d in [0, 1] where `g(d) ≥ 0`, for a continuous `g` with `g(0) < 0`: the first
/// sign change on a scan of `steps` samples, then bisected to f64 precision. A reference for
/// tests against analytic fields (it can miss a crossing narrower than a scan step).
pub fn first_crossing(g: impl Fn(f64) -> f64, steps: u32) -> f64 {
    let Some(k) = (1..=steps).find(|&k| g(k as f64 / steps as f64) >= 0.0) else {
        return 1.0;
    };
    let (mut lo, mut hi) = ((k - 1) as f64 / steps as f64, k as f64 / steps as f64);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if g(m) >= 0.0 {
            hi = m
        } else {
            lo = m
        }
    }
    hi
}

/// What a shader computes as the ray's texture offset per unit of depth from the
/// tangent-space vector toward the eye (`−V.xy / V.z · depth_scale`).
pub fn ray_step(view_ts: glam::Vec3, depth_scale: f32) -> Vec2 {
    let v = view_ts.normalize();
    -Vec2::new(v.x, v.y) / v.z * depth_scale
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    #[test]
    fn a_constant_depth_is_hit_at_that_depth() {
        let field = DepthField::from_fn(16, 16, |_, _| 0.3);
        let hit = field.first_hit(DVec2::new(0.2, 0.7), DVec2::new(0.05, -0.02));
        assert!((hit.depth - 0.3).abs() < EPS, "{hit:?}");
        assert!((hit.uv - DVec2::new(0.2 + 0.05 * 0.3, 0.7 - 0.02 * 0.3)).length() < EPS);
        // Straight down: the same.
        assert!((field.first_hit(DVec2::new(0.5, 0.5), DVec2::ZERO).depth - 0.3).abs() < EPS);
    }

    #[test]
    fn a_linear_ramp_is_hit_where_the_line_meets_it() {
        // D(u) = u exactly in the interior (bilinear reproduces a linear function), away
        // from the wrap at u = 0/1. Ray from u0 = 0.2, r = (0.5, 0): d = 0.2 + 0.5·d → d = 0.4.
        let field = DepthField::from_fn(64, 8, |u, _| u);
        let hit = field.first_hit(DVec2::new(0.2, 0.5), DVec2::new(0.5, 0.0));
        assert!((hit.depth - 0.4).abs() < EPS, "{hit:?}");
        assert!((hit.uv.x - 0.4).abs() < EPS);
        // Toward decreasing depth it meets it sooner: d = 0.6 − 0.5·d → d = 0.4 as well.
        let back = field.first_hit(DVec2::new(0.6, 0.5), DVec2::new(-0.5, 0.0));
        assert!((back.depth - 0.4).abs() < EPS, "{back:?}");
    }

    #[test]
    fn a_step_is_hit_on_its_wall_or_its_floor() {
        // Depth 0.8 for u < 0.5, 0.1 beyond (a raised plateau on the right), 256 texels wide:
        // the step is the bilinear ramp between the texel centres on either side of u = 0.5.
        let n = 256usize;
        let field = DepthField::from_fn(n, 4, |u, _| if u < 0.5 { 0.8 } else { 0.1 });
        // A steep ray toward the plateau from u = 0.3: it reaches the wall, whose ramp runs
        // from depth 0.8 at u = 0.5 − ½/n to 0.1 at 0.5 + ½/n, below depth 0.8.
        let r = DVec2::new(1.0, 0.0);
        let hit = field.first_hit(DVec2::new(0.3, 0.5), r);
        let (ul, ur) = (0.5 - 0.5 / n as f64, 0.5 + 0.5 / n as f64);
        // On the ramp: D(u) = 0.8 − 0.7·(u − ul)/(ur − ul), and u = 0.3 + d.
        let expect = {
            let slope = 0.7 / (ur - ul);
            // d = 0.8 − slope·(0.3 + d − ul) → d = (0.8 − slope·(0.3 − ul)) / (1 + slope)
            (0.8 - slope * (0.3 - ul)) / (1.0 + slope)
        };
        assert!((hit.depth - expect).abs() < 1e-9, "{hit:?} vs {expect}");
        assert!(hit.uv.x > ul && hit.uv.x < ur);
        // A shallow ray lands on the floor before it gets there.
        let floor = field.first_hit(DVec2::new(0.1, 0.5), DVec2::new(0.2, 0.0));
        assert!((floor.depth - 0.8).abs() < EPS, "{floor:?}");
    }

    #[test]
    fn a_hemisphere_is_hit_where_the_sphere_is() {
        // A hemisphere of radius R in the middle of the tile (depth 1 − sqrt(R² − r²)/R,
        // 0 on top, 1 around it): on a fine grid the exact hit of the bilinear field must
        // converge to the analytic sphere's, found here by scanning and bisection.
        let n = 1024;
        let (cx, cy, radius) = (0.5, 0.5, 0.25);
        let depth = |u: f64, v: f64| {
            let r2 = (u - cx).powi(2) + (v - cy).powi(2);
            if r2 < radius * radius {
                1.0 - (radius * radius - r2).sqrt() / radius
            } else {
                1.0
            }
        };
        let field = DepthField::from_fn(n, n, depth);
        // Straight down onto the top: depth 0 at the centre.
        assert!(field.first_hit(DVec2::new(0.5, 0.5), DVec2::ZERO).depth < 1e-3);
        // An oblique ray: solve the analytic hit by bisection on the exact function.
        let (a, r) = (DVec2::new(0.3, 0.5), DVec2::new(0.3, 0.05));
        let g = |d: f64| d - depth(a.x + r.x * d, a.y + r.y * d);
        let hi = first_crossing(g, 10_000);
        let hit = field.first_hit(a, r);
        assert!((hit.depth - hi).abs() < 2e-3, "{} vs analytic {hi}", hit.depth);
    }

    #[test]
    fn the_walk_matches_a_fine_scan_on_a_rough_field() {
        // Against brute force: sample the bilinear field at a million points along the ray.
        let field = DepthField::from_fn(32, 32, |u, v| {
            (0.5 + 0.4 * (13.0 * u).sin() * (7.0 * v).cos()).clamp(0.0, 1.0)
        });
        for (a, r) in [
            (DVec2::new(0.1, 0.2), DVec2::new(0.7, 0.3)),
            (DVec2::new(0.9, 0.9), DVec2::new(-1.3, -0.2)),
            (DVec2::new(0.5, 0.1), DVec2::new(0.0, 2.5)),
        ] {
            let hit = field.first_hit(a, r);
            let steps = 1_000_000;
            let scan =
                (0..=steps).map(|k| k as f64 / steps as f64).find(|&d| d >= field.sample(a + r * d)).unwrap();
            assert!((hit.depth - scan).abs() <= 2.0 / steps as f64, "{} vs scan {scan}", hit.depth);
        }
    }
}
