//! Measurement against ground truth: the thesis's Table 1 as numbers (`relieflab bench`).

pub mod truth;

use glam::{DVec2, DVec4};

use crate::render::Camera;

/// For each pixel of a `size`² picture (top row first) of the built-in plane (2 × 2 at z = 0,
/// u along +x, v along +y, facing +z) seen by `camera`: the texture coordinate where the
/// pixel centre's line of sight enters the relief and its texture offset per unit of
/// depth, as the shaders compute them; `None` where the line misses the plane.
pub fn rays_on_plane(camera: &Camera, size: u32, depth_scale: f32) -> Vec<Option<(DVec2, DVec2)>> {
    let inverse = (camera.projection(1.0) * camera.view()).as_dmat4().inverse();
    let eye = camera.eye().as_dvec3();
    let n = size as f64;
    let mut rays = Vec::with_capacity((size * size) as usize);
    for row in 0..size {
        for col in 0..size {
            let ndc = DVec4::new(2.0 * (col as f64 + 0.5) / n - 1.0, 1.0 - 2.0 * (row as f64 + 0.5) / n, 1.0, 1.0);
            let far = inverse * ndc;
            let dir = (far.truncate() / far.w - eye).normalize();
            if dir.z >= 0.0 || eye.z <= 0.0 {
                rays.push(None);
                continue;
            }
            let p = eye + dir * (-eye.z / dir.z);
            if p.x.abs() > 1.0 || p.y.abs() > 1.0 {
                rays.push(None);
                continue;
            }
            let a = DVec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0);
            // Into the surface: −V.xy / V.z with V = −dir toward the eye.
            let r = DVec2::new(dir.x, dir.y) / -dir.z * depth_scale as f64;
            rays.push(Some((a, r)));
        }
    }
    rays
}
