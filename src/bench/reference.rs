//! The ground truth of a picture: the exact hits of every pixel (`crate::truth`), shaded on
//! the GPU with the same Phong model, and each technique's hit errors against them.

use std::path::Path;

use anyhow::Result;
use image::RgbaImage;

use crate::assets::{Material, Mesh};
use crate::effect::{Effect, Semantic, TextureBinding, TextureSource, Variable, VariableKind};
use crate::gl::{Filter, SamplerState, ShaderSource, Wrap};
use crate::render::{FloatImage, Renderer, Scene, Values, NO_HIT};
use crate::truth::{DepthField, Hit};

use super::*;

/// The ground truth of one picture: per pixel the exact hit and whether light reaches it,
/// and the picture shaded there.
pub(super) struct Reference {
    pub(super) hits: Vec<Option<Hit>>,
    pub(super) color: RgbaImage,
}

/// The exact hits of a picture of the plane and the ground-truth colour image: shaded on
/// the GPU by `src/bench/reference.frag` at those hits, with bump mapping's vertex shader,
/// textures and lighting, the normal map filtered as the tracers filter it.
pub(super) fn reference(
    renderer: &mut Renderer,
    bump: &Effect,
    material: &Material,
    plane: &Mesh,
    scene: &Scene,
    size: u32,
    depth_scale: f32,
) -> Result<Reference> {
    let field = DepthField::from_height(&material.height);
    let rays = rays_on_plane(&scene.camera, size, depth_scale);
    let light = (scene.world.inverse() * scene.light.extend(1.0)).truncate().as_dvec3();
    let mut hits = Vec::with_capacity(rays.len());
    let mut texels = Vec::with_capacity(rays.len() * 4);
    for ray in &rays {
        let Some((a, r)) = *ray else {
            hits.push(None);
            texels.extend([NO_HIT; 4]);
            continue;
        };
        let hit = field.first_hit(a, r);
        // Light reaches the hit when the light's ray, entering the relief above it, meets
        // the surface first at the hit itself (the shaders take L at the polygon point).
        let polygon = glam::DVec3::new(2.0 * a.x - 1.0, 2.0 * a.y - 1.0, 0.0);
        let l = (light - polygon).normalize();
        let lit = if l.z <= 0.0 {
            0.0
        } else {
            let down = DVec2::new(l.x, l.y) / -l.z * depth_scale as f64;
            let first = field.first_hit(hit.uv - down * hit.depth, down);
            if first.depth < hit.depth - 1e-4 {
                0.0
            } else {
                1.0
            }
        };
        hits.push(Some(hit));
        texels.extend([hit.uv.x as f32, hit.uv.y as f32, lit, 1.0]);
    }
    let effect = reference_effect(bump, size, texels);
    let color = renderer.render_image(&effect, material, plane, scene, &Values::new(), (size, size))?;
    Ok(Reference { hits, color })
}

/// Bump mapping's effect with the ground-truth fragment shader and the hit map.
pub(super) fn reference_effect(bump: &Effect, size: u32, texels: Vec<f32>) -> Effect {
    let mut effect = bump.clone();
    effect.id = "ground truth".into();
    let pass = &mut effect.passes[0];
    pass.fragment = ShaderSource::new(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("src/bench/reference.frag"),
        include_str!("reference.frag"),
    );
    let linear = SamplerState { filter: Filter::Linear, wrap: Wrap::Repeat, anisotropy: 1.0 };
    for t in pass.textures.iter_mut().filter(|t| t.uniform == "normal_map") {
        t.sampler = linear;
    }
    let unit = pass.textures.len() as u32;
    pass.textures.push(TextureBinding {
        uniform: "hit_map".into(),
        unit,
        source: TextureSource::Floats { width: size, height: size, data: std::sync::Arc::new(texels) },
        sampler: SamplerState { filter: Filter::Nearest, wrap: Wrap::Clamp, anisotropy: 1.0 },
    });
    effect.variables.push(Variable {
        name: "viewport".into(),
        kind: VariableKind::Predefined(Semantic::ViewportDimensions),
    });
    effect
}

/// Hit errors in texels where both the technique and the truth hit, and their picture.
pub(super) fn hit_errors(hit: &FloatImage, truth: &[Option<Hit>], texels: f64) -> (HitError, FloatImage) {
    let mut picture = FloatImage { width: hit.width, height: hit.height, data: vec![NO_HIT; hit.data.len()] };
    let mut errors = Vec::new();
    for (k, (p, t)) in hit.pixels().zip(truth).enumerate() {
        let Some(t) = t else { continue };
        if p[0] == NO_HIT {
            continue;
        }
        let e = (DVec2::new(p[0] as f64, p[1] as f64) - t.uv).length() * texels;
        errors.push(e);
        picture.data[k * 4] = e as f32;
    }
    errors.sort_by(f64::total_cmp);
    let n = errors.len().max(1) as f64;
    let stats = HitError {
        mean: errors.iter().sum::<f64>() / n,
        p95: errors.get(errors.len() * 95 / 100).copied().unwrap_or(0.0),
        over_one: errors.iter().filter(|&&e| e > 1.0).count() as f64 / n,
    };
    (stats, picture)
}

/// Mean and maximum of the fetch counts (alpha of the hit output) over drawn pixels.
pub(super) fn fetch_stats(hit: &FloatImage) -> (f64, f64) {
    let counts: Vec<f64> = hit.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[3] as f64).collect();
    let n = counts.len().max(1) as f64;
    (counts.iter().sum::<f64>() / n, counts.iter().copied().fold(0.0, f64::max))
}
