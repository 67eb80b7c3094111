//! Relief texture mapping's pre-warped textures in a prepared effect: set up once, warped
//! again (with [`prewarp::Relief`]) whenever the eye or the depth scale moves.

use image::RgbaImage;

use super::*;
use crate::assets::{Material, Mesh};
use crate::effect::{Effect, EffectError, Param, WarpLayer};
use crate::gl::texture::TexelData;

/// The inputs of relief texture mapping's pre-warp (`prewarp`) and the textures it fills.
pub(super) struct PreWarpState {
    pub(super) relief: prewarp::Relief,
    /// The material's normal map.
    pub(super) normal: RgbaImage,
    pub(super) depth_scale: Param,
    /// The depth scale `normal` was baked with.
    pub(super) baked_at: f32,
    /// (pass, texture index, layer) of each pre-warped texture.
    pub(super) slots: Vec<(usize, usize, WarpLayer)>,
    /// The eye (object space) and depth scale of the last warp.
    pub(super) last: std::cell::Cell<Option<[f32; 4]>>,
}

impl Renderer {
    /// What relief texture mapping warps: the material at its height map's size, and the
    /// polygon it lies on.
    pub(super) fn prewarp_state(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        depth_scale: &Param,
    ) -> Result<PreWarpState, RenderError> {
        let relief = prewarp::Relief::new(mesh, material)
            .map_err(|m| EffectError::manifest(&effect.source, m.to_string()))?;
        let ds = param(effect, values, depth_scale);
        let normal = self.normal_image(material, ds);
        Ok(PreWarpState {
            relief,
            normal,
            depth_scale: depth_scale.clone(),
            baked_at: ds,
            slots: Vec::new(),
            last: std::cell::Cell::new(None),
        })
    }

    /// Warps the material again for `scene`'s eye when it (or the depth scale) moved since
    /// the last warp, and uploads the results.
    pub(super) fn update_prewarp(
        &self,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
    ) -> Result<(), RenderError> {
        let Some(state) = &prepared.prewarp else { return Ok(()) };
        let eye = scene.world.inverse().transform_point3(scene.camera.eye());
        let ds = param(&prepared.effect, values, &state.depth_scale);
        let key = [eye.x, eye.y, eye.z, ds];
        if state.last.get() == Some(key) {
            return Ok(());
        }
        let warped = state.relief.warp(&[&state.relief.color, &state.normal], eye, ds);
        for &(p, t, layer) in &state.slots {
            let texture = &prepared.passes[p].textures[t].2;
            match layer {
                WarpLayer::Color => texture.update(TexelData::Rgba8(warped.images[0].as_raw()))?,
                WarpLayer::Normal => texture.update(TexelData::Rgba8(warped.images[1].as_raw()))?,
                WarpLayer::Source => texture.update(TexelData::Rgba32F(&warped.source))?,
            }
        }
        state.last.set(Some(key));
        Ok(())
    }
}
