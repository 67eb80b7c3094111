//! The probe: what a technique's fragment shader did at one pixel, read back from the
//! shader itself on the GPU (never re-simulated on the CPU, so a change to a shader shows).
//!
//! A technique reports each height-map fetch through `RELIEFLAB_PROBE` (see
//! [`output`](super::output), "The probe"). Here the pixel is drawn once per fetch index
//! into a float target with the scissor on that one pixel, each draw keeping fetch k,
//! until a draw reports none. The pixel's `hit` output and its view ray (the technique's
//! own vertex shader with `ray.frag`) come with it, so that a plot can draw the ray, the
//! samples on it and the exact intersection along the same line.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::output::{FetchKind, OutputMode};
use super::{Prepared, RenderError, Renderer, Scene, Values};
use crate::assets::{Material, Mesh};
use crate::effect::{Effect, EffectError};
use crate::gl::framebuffer::{ColorFormat, Framebuffer};
use crate::gl::ShaderSource;

/// The most fetches one pixel may report (the largest step counts of the catalog's
/// manifests make about 600).
pub const MAX_FETCHES: u32 = 4096;

/// One height-map fetch a shader made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fetch {
    pub kind: FetchKind,
    /// Where it read, not wrapped into the tile.
    pub uv: Vec2,
    /// The ray's depth there (0 at the polygon, 1 at the deepest).
    pub ray_depth: f32,
    /// The depth it read (clamped to [0, 1]).
    pub map_depth: f32,
}

/// A pixel's view ray as the technique's shaders compute it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelRay {
    /// A: where the ray enters the relief (depth 0).
    pub entry: Vec2,
    /// The texture offset per unit of depth (−V.xy / V.z · depth_scale).
    pub step: Vec2,
    /// L, toward the light, tangent space (unit).
    pub light: Vec3,
    /// V.z: the cosine of the view angle.
    pub cos_view: f32,
}

/// Everything the probe learnt about one pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Probed {
    /// The fetches, in the order made.
    pub fetches: Vec<Fetch>,
    /// The `hit` output there: (u, v, depth, fetches), None where nothing was drawn.
    pub hit: Option<[f32; 4]>,
    /// The view ray there, None where nothing was drawn.
    pub ray: Option<PixelRay>,
}

/// Whether `effect`'s shaders report their fetches.
pub fn probed_by(effect: &Effect) -> bool {
    effect.passes.iter().any(|p| p.fragment.text.contains("RELIEFLAB_PROBE("))
}

impl Renderer {
    /// What `effect` does at `pixel` (x from the left, y from the top) of a picture `size`
    /// of `scene`: its fetches, its hit and its view ray.
    #[allow(clippy::too_many_arguments)]
    pub fn probe(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
        (x, y): (u32, u32),
    ) -> Result<Probed, RenderError> {
        if !probed_by(effect) {
            return Err(EffectError::manifest(
                &effect.source,
                format!(
                    "`{}` reports no fetches: no shader of it calls RELIEFLAB_PROBE (techniques that trace \
                     no ray through a height map, such as bump or texture mapping, have none to report)",
                    effect.id
                ),
            )
            .into());
        }
        if x >= width || y >= height {
            return Err(EffectError::manifest(
                &effect.source,
                format!("the pixel {x},{y} is outside the {width}x{height} picture"),
            )
            .into());
        }
        let pixel = (x, height - 1 - y);
        let hit_mode = self.prepare_mode(effect, material, mesh, values, OutputMode::Hit)?;
        let target = self.pixel_target((width, height))?;
        let hit = self.draw_pixel(&target, &hit_mode, scene, values, (width, height), pixel)?;
        let probe = self.prepare_mode(effect, material, mesh, values, OutputMode::Probe)?;
        let mut fetches = Vec::new();
        for k in 0..MAX_FETCHES {
            let scene = Scene { probe: k, ..*scene };
            let [u, v, ray_depth, code] =
                self.draw_pixel(&target, &probe, &scene, values, (width, height), pixel)?;
            if code < 0.0 {
                break;
            }
            let kind_value = (code / 2.0).floor().max(0.0) as u32;
            let kind = FetchKind::of_value(kind_value).unwrap_or(FetchKind::Linear);
            let map_depth = code - 2.0 * kind_value as f32;
            fetches.push(Fetch { kind, uv: Vec2::new(u, v), ray_depth, map_depth });
        }
        let ray = self.pixel_ray(effect, material, mesh, scene, values, (width, height), pixel)?;
        let hit = (hit[3] >= 0.0).then_some(hit);
        Ok(Probed { fetches, hit, ray })
    }

    /// Draws `prepared` at one pixel (x, y from the bottom) of `target` (the picture's size)
    /// with the scissor on that pixel, and reads it. (A smaller target with the viewport
    /// shifted onto it would round the pixel's position differently: the last bits of a
    /// hit would differ from the `hit` output's.)
    fn draw_pixel(
        &self,
        target: &Framebuffer,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
        (x, y): (u32, u32),
    ) -> Result<[f32; 4], RenderError> {
        target.bind();
        // SAFETY: the scissor on the bound target; turned off again below.
        unsafe {
            use glow::HasContext;
            self.gl.scissor(x as i32, y as i32, 1, 1);
            self.gl.enable(glow::SCISSOR_TEST);
        }
        let drawn = self.draw(prepared, scene, values, width, height);
        // SAFETY: as above.
        unsafe {
            use glow::HasContext;
            self.gl.disable(glow::SCISSOR_TEST);
        }
        let value = target.read_pixel_rgba32f(x, y);
        // SAFETY: unbinding.
        unsafe {
            use glow::HasContext;
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        }
        drawn?;
        Ok(value)
    }

    /// The float target [`Renderer::draw_pixel`] draws into, made once per probe.
    fn pixel_target(&self, (width, height): (u32, u32)) -> Result<Framebuffer, RenderError> {
        Ok(Framebuffer::new(&self.gl, width, height, ColorFormat::Rgba32F)?)
    }

    /// The view ray at a pixel (x, y from the bottom).
    #[allow(clippy::too_many_arguments)]
    fn pixel_ray(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        scene: &Scene,
        values: &Values,
        size: (u32, u32),
        pixel: (u32, u32),
    ) -> Result<Option<PixelRay>, RenderError> {
        let mut parts = [[0.0f32; 4]; 2];
        let target = self.pixel_target(size)?;
        for (k, light) in [false, true].into_iter().enumerate() {
            let prepared = self.prepare_ray(effect, material, mesh, values, light)?;
            parts[k] = self.draw_pixel(&target, &prepared, scene, values, size, pixel)?;
        }
        Ok(decode_ray(parts[0], parts[1]))
    }

    /// The view ray of every pixel of a picture `size` (top row first), as
    /// [`Renderer::probe`] gives it for one.
    #[allow(clippy::too_many_arguments)]
    pub fn rays(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
    ) -> Result<Vec<Option<PixelRay>>, RenderError> {
        let mut images = Vec::new();
        for light in [false, true] {
            let prepared = self.prepare_ray(effect, material, mesh, values, light)?;
            // Colour-mode programs, float values: a float target.
            images
                .push(self.draw_read(&prepared, scene, values, (width, height), ColorFormat::Rgba32F)?.data);
        }
        Ok(images[0]
            .chunks_exact(4)
            .zip(images[1].chunks_exact(4))
            .map(|(a, b)| decode_ray([a[0], a[1], a[2], a[3]], [b[0], b[1], b[2], b[3]]))
            .collect())
    }

    /// The technique's vertex shader with `ray.frag` (its view part, or with `light` its
    /// light part), prepared.
    fn prepare_ray(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        light: bool,
    ) -> Result<Prepared, RenderError> {
        let mut ray = effect.clone();
        // The pass that draws the frame (the catalog's tracers have one pass).
        ray.passes.retain(|p| p.target.is_none());
        ray.passes.truncate(1);
        let Some(pass) = ray.passes.first_mut() else {
            return Err(
                EffectError::manifest(&effect.source, "no pass draws the frame: no ray to read").into()
            );
        };
        pass.fragment = ShaderSource::new(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("src/render/ray.frag"),
            include_str!("ray.frag"),
        );
        if light {
            pass.defines.push(("RELIEFLAB_RAY_LIGHT".into(), "1".into()));
        }
        self.prepare_mode(&ray, material, mesh, values, OutputMode::Color).map_err(|e| {
            EffectError::manifest(
                &effect.source,
                format!(
                    "the view ray of `{}` cannot be read: its vertex shader must write tex_coord, \
                     view_ts and light_ts, as the catalog's tracers do ({e})",
                    effect.id
                ),
            )
            .into()
        })
    }
}

/// A pixel's ray from `ray.frag`'s two parts; None where nothing was drawn (the clear colour
/// stays there, and a light vector is a unit vector).
fn decode_ray(a: [f32; 4], b: [f32; 4]) -> Option<PixelRay> {
    let drawn = (Vec3::new(b[0], b[1], b[2]).length() - 1.0).abs() < 1e-3;
    drawn.then(|| PixelRay {
        entry: Vec2::new(a[0], a[1]),
        step: Vec2::new(a[2], a[3]),
        light: Vec3::new(b[0], b[1], b[2]),
        cos_view: b[3],
    })
}
