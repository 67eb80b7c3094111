//! Draws an [`Effect`] on a mesh with a camera and a light into a target.
//!
//! The renderer resolves each pass's textures (material maps, baked maps, files), fills
//! predefined variables from the scene, artist-editable ones from their defaults or the
//! caller's overrides, binds uniforms by exact name and attributes by stream name.

pub mod camera;
pub mod case;
mod frame;
pub mod live;
pub mod output;
pub mod prewarp;
mod prewarped;
pub mod probe;
mod states;
mod textures;

use frame::*;
use prewarped::*;
use states::*;
pub use textures::TEXTURE_CACHE;
use textures::*;

use std::collections::HashMap;
use std::rc::Rc;

use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;
use image::RgbaImage;

pub use camera::{Camera, View, DEFAULT_LIGHT};
pub use case::Case;
pub use output::{FetchKind, OutputMode, NO_HIT};

use crate::assets::{bakers, AssetError, Material, Mesh};
use crate::effect::{Effect, EffectError, Param, TextureSource, Value, VariableKind, WarpLayer};
use crate::gl::texture::TexelData;
use crate::gl::{ColorFormat, Framebuffer, Gl, GlError, GpuMesh, Program, Texture};

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Effect(#[from] EffectError),
    #[error(transparent)]
    Asset(#[from] AssetError),
    #[error(transparent)]
    Gl(#[from] GlError),
}

/// Everything about a frame that is not the effect: camera, light, time, model transform.
#[derive(Debug, Clone, Copy)]
pub struct Scene {
    pub camera: Camera,
    /// World-space light position (semantic `LightPosition`).
    pub light: Vec3,
    /// Seconds (semantic `Time0_X`, which wraps it at RenderMonkey's 120 s cycle).
    pub time: f32,
    pub world: Mat4,
    /// Seconds since the previous frame (semantics `TimeElapsed`, `FPS`): a nominal 1/60
    /// offscreen, so that renders repeat; the viewer's measured frame time.
    pub frame_time: f32,
    /// The mouse over the picture (the `Mouse…` semantics); nothing pressed, at the
    /// origin, offscreen.
    pub mouse: Mouse,
    /// The fetch the `probe` output mode reports (the harness's uniform
    /// `relieflab_probe_index`).
    pub probe: u32,
}

/// The mouse as RenderMonkey's predefined variables see it: pixels from the picture's
/// top-left corner and the left, middle and right buttons.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Mouse {
    pub x: f32,
    pub y: f32,
    pub buttons: [bool; 3],
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            camera: Camera::default(),
            light: DEFAULT_LIGHT,
            time: 0.0,
            world: Mat4::IDENTITY,
            frame_time: 1.0 / 60.0,
            mouse: Mouse::default(),
            probe: 0,
        }
    }
}

impl Scene {
    /// Whether any triangle of `mesh` can land in the picture: false when every
    /// triangle lies wholly outside one plane of the view frustum (or its coordinates
    /// overflow on the way to clip space). Conservative: true may still draw nothing.
    pub fn sees(&self, mesh: &Mesh, aspect: f32) -> bool {
        let m = self.camera.projection(aspect) * self.camera.view() * self.world;
        let clip: Vec<Vec4> = mesh.positions.iter().map(|p| m * Vec3::from(*p).extend(1.0)).collect();
        let outside = |c: &Vec4| -> u8 {
            if !c.is_finite() {
                return 0x7f;
            }
            let planes = [c.x < -c.w, c.x > c.w, c.y < -c.w, c.y > c.w, c.z < -c.w, c.z > c.w, c.w <= 0.0];
            planes.iter().enumerate().fold(0, |bits, (k, &out)| bits | ((out as u8) << k))
        };
        mesh.indices.chunks_exact(3).any(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| outside(&clip[t[k] as usize]));
            a & b & c == 0 && a != 0x7f && b != 0x7f && c != 0x7f
        })
    }
}

/// One object of a frame: an effect on a mesh with its material, variable overrides and
/// model transform. Frames of several layers show relief and real geometry together.
pub struct Layer<'a> {
    pub effect: &'a Effect,
    pub material: &'a Material,
    pub mesh: &'a Mesh,
    pub values: &'a Values,
    pub world: Mat4,
}

/// A frame read back as floats (`hit` and `steps` modes), top row first, RGBA.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatImage {
    pub width: u32,
    pub height: u32,
    pub data: Vec<f32>,
}

impl FloatImage {
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 4] {
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [self.data[i], self.data[i + 1], self.data[i + 2], self.data[i + 3]]
    }

    pub fn pixels(&self) -> impl Iterator<Item = [f32; 4]> + '_ {
        self.data.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]])
    }
}

/// The smallest colour texture relief texture mapping pre-warps.
pub const MIN_PREWARP_SIDE: u32 = 8;

/// Overrides of artist-editable variables, by name.
pub type Values = HashMap<String, Value>;

/// A pass made ready to draw: its program and its textures by unit.
struct ReadyPass {
    program: Program,
    textures: Vec<(String, u32, Rc<Texture>)>,
    /// The render target it draws into (an index into `Prepared::targets`).
    target: Option<usize>,
    /// It samples the target it draws into: the target's contents are copied aside first.
    feedback: bool,
    /// The pass's own model (`Pass::model`), else the scene's.
    mesh: Option<Rc<GpuMesh>>,
    /// The extent of the model it draws (the `Model…` semantics).
    bounds: Bounds,
}

/// An effect compiled (in one output mode) and checked against a mesh, with its textures
/// uploaded. It owns the effect it was prepared from, so a draw cannot pair a program with
/// another effect's variables.
pub struct Prepared {
    effect: Effect,
    passes: Vec<ReadyPass>,
    mesh: Rc<GpuMesh>,
    mode: OutputMode,
    /// For an effect that subdivides its model: the model and the count it was cut with.
    subdivided: Option<(Rc<Mesh>, u32)>,
    /// For an effect with pre-warped maps: what they are warped from, warped again in each
    /// draw whose eye differs from the last.
    prewarp: Option<PreWarpState>,
    /// The effect's render targets with their clear colours, in `Effect::targets` order.
    targets: Vec<(crate::gl::framebuffer::TextureTarget, [f32; 4])>,
}

impl Prepared {
    /// The effect this was prepared from.
    pub fn effect(&self) -> &Effect {
        &self.effect
    }

    /// The output mode its programs were compiled in.
    pub fn mode(&self) -> OutputMode {
        self.mode
    }
}

/// How many uploaded meshes the renderer keeps for re-prepares.
const MESH_CACHE: usize = 8;

/// Owns the GL handle and caches textures (material maps and bakes) between frames.
pub struct Renderer {
    gl: Gl,
    /// Keyed by what the texels are and how they are sampled: OpenGL 2 keeps the sampler
    /// state in the texture object, so two samplings of one image are two textures.
    /// Past [`TEXTURE_CACHE`] entries the least recently used goes (a prepared effect keeps
    /// its own textures alive). The third part of the key is the texels' revision: the
    /// material's hash, or a file's size and modification time, so a changed file is read
    /// again.
    textures: lru::LruCache<CacheKey, Rc<Texture>>,
    /// Baked maps on disk, shared by every run.
    bake_cache: bakers::cache::BakeCache,
    /// Meshes uploaded lately, by a hash of their streams: a re-prepare (a reload, another
    /// technique, a debug view) on the same mesh uploads nothing; past [`MESH_CACHE`] the
    /// least recently used goes.
    meshes: lru::LruCache<blake3::Hash, Rc<GpuMesh>>,
}

impl Renderer {
    pub fn new(gl: Gl) -> Renderer {
        Renderer {
            gl,
            textures: lru::LruCache::new(TEXTURE_CACHE.try_into().expect("not zero")),
            bake_cache: bakers::cache::BakeCache::user(),
            meshes: lru::LruCache::new(MESH_CACHE.try_into().expect("not zero")),
        }
    }

    pub fn gl(&self) -> &Gl {
        &self.gl
    }

    /// Compiles every pass and checks its interface against the manifest and the streams
    /// every mesh provides, without a mesh or textures: what `relieflab list` reports.
    pub fn check(&self, effect: &Effect) -> Result<(), RenderError> {
        for pass in &effect.passes {
            let program = build(&self.gl, pass, OutputMode::Color)?;
            effect.check_interface(
                pass,
                &program.uniforms,
                &program.attributes,
                &crate::assets::mesh::STREAMS,
            )?;
            for binding in &pass.textures {
                if let TextureSource::Baked { baker, params, model } = &binding.source {
                    let (baker, _) = baker_values(effect, &Values::new(), baker, params)?;
                    check_model(effect, baker, model.as_deref())?;
                }
            }
        }
        Ok(())
    }

    /// Compiles every pass, checks its interface against the manifest and the mesh, and
    /// uploads the textures it binds (baking them first where the manifest says so).
    pub fn prepare(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
    ) -> Result<Prepared, RenderError> {
        self.prepare_mode(effect, material, mesh, values, OutputMode::Color)
    }

    /// [`Renderer::prepare`] for an output mode (`RELIEFLAB_OUTPUT` defined to its value).
    pub fn prepare_mode(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        mode: OutputMode,
    ) -> Result<Prepared, RenderError> {
        if !mode.drawn_by(effect) {
            return Err(EffectError::manifest(
                &effect.source,
                format!(
                    "`{}` has only the colour output: no shader of it tests `{}` (as `#if defined({})`), \
                     so it cannot draw the `{}` output",
                    effect.id,
                    OutputMode::DEFINE,
                    mode.define(),
                    mode.name()
                ),
            )
            .into());
        }
        let (gpu_mesh, subdivided) = match &effect.subdivide {
            Some(p) => {
                let n = subdivision(effect, values, p, mesh.triangle_count());
                (self.gpu_mesh(&mesh.subdivided(n))?, Some((Rc::new(mesh.clone()), n)))
            }
            None => (self.gpu_mesh(mesh)?, None),
        };
        let streams = gpu_mesh.stream_names();
        let mut passes = Vec::new();
        let mut prewarp: Option<PreWarpState> = None;
        // A target some pass samples while drawing into it keeps a copy of its previous
        // contents for that pass to read.
        let samples_itself = |t: &crate::effect::RenderTarget| {
            effect.passes.iter().any(|p| {
                p.target.as_deref() == Some(t.name.as_str())
                    && p.textures
                        .iter()
                        .any(|b| matches!(&b.source, TextureSource::Target(n) if *n == t.name))
            })
        };
        let targets = effect
            .targets
            .iter()
            .map(|t| {
                crate::gl::framebuffer::TextureTarget::with_history(
                    &self.gl,
                    t.width,
                    t.height,
                    t.float,
                    samples_itself(t),
                )
                .map(|f| (f, t.clear_color))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let target_index = |name: &str| effect.targets.iter().position(|t| t.name == name);
        let scene_bounds = Bounds::of(mesh);
        for (p, pass) in effect.passes.iter().enumerate() {
            let program = build(&self.gl, pass, mode)?;
            // A pass with a model of its own draws it (uploaded once, like the scene's).
            let (own_mesh, bounds) = match &pass.model {
                Some(name) => {
                    let m = crate::assets::resolve_model_in(name, &effect.dir())?;
                    (Some(self.gpu_mesh(&m)?), Bounds::of(&m))
                }
                None => (None, scene_bounds),
            };
            let own_streams = own_mesh.as_ref().map(|m| m.stream_names());
            effect.check_interface(
                pass,
                &program.uniforms,
                &program.attributes,
                own_streams.as_ref().unwrap_or(&streams),
            )?;
            let mut textures = Vec::new();
            for (t, binding) in pass.textures.iter().enumerate() {
                let texture = match &binding.source {
                    TextureSource::PreWarp { layer, depth_scale } => {
                        // The pre-warp moves texels one by one: a texture of a few
                        // texels leaves only holes, which the shader discards.
                        let (cw, ch) = material.color.dimensions();
                        if cw.min(ch) < MIN_PREWARP_SIDE {
                            return Err(EffectError::manifest(
                                    &effect.source,
                                    format!(
                                        "relief texture mapping pre-warps the colour texture texel by texel; \
                                         material `{}` is {cw}×{ch}, too few texels for a pre-warped map \
                                         (at least {MIN_PREWARP_SIDE}×{MIN_PREWARP_SIDE}) — the polygon would \
                                         show only holes",
                                        material.name
                                    ),
                                )
                                .into());
                        }
                        let state = match &mut prewarp {
                            Some(state) => state,
                            None => prewarp.insert(self.prewarp_state(
                                effect,
                                material,
                                mesh,
                                values,
                                depth_scale,
                            )?),
                        };
                        state.slots.push((p, t, *layer));
                        let (w, h) = (state.relief.width, state.relief.height);
                        // Filled by the first draw; until then the unwarped texels.
                        let texture = match layer {
                            WarpLayer::Color => Texture::new(
                                &self.gl,
                                w,
                                h,
                                TexelData::Rgba8(state.relief.color.as_raw()),
                                binding.sampler,
                            ),
                            WarpLayer::Normal => Texture::new(
                                &self.gl,
                                w,
                                h,
                                TexelData::Rgba8(state.normal.as_raw()),
                                binding.sampler,
                            ),
                            WarpLayer::Source => Texture::new(
                                &self.gl,
                                w,
                                h,
                                TexelData::Rgba32F(&vec![-1.0; (w * h * 4) as usize]),
                                binding.sampler,
                            ),
                        };
                        Rc::new(
                            texture.map_err(|e| {
                                AssetError::file(&material.dir.join("height.png"), e.to_string())
                            })?,
                        )
                    }
                    TextureSource::Target(name) => {
                        let k = target_index(name).expect("the manifest checked the target");
                        match &targets[k].0.previous {
                            // The pass draws into it: it reads the copy of before.
                            Some(previous) if pass.target.as_deref() == Some(name.as_str()) => {
                                previous.clone()
                            }
                            _ => targets[k].0.texture.clone(),
                        }
                    }
                    source => self.texture(effect, values, material, source, binding.sampler)?,
                };
                textures.push((binding.uniform.clone(), binding.unit, texture));
            }
            let feedback = pass.textures.iter().any(|b| {
                matches!(&b.source, TextureSource::Target(n) if pass.target.as_deref() == Some(n.as_str()))
            });
            passes.push(ReadyPass {
                program,
                textures,
                feedback,
                target: pass.target.as_deref().and_then(target_index),
                mesh: own_mesh,
                bounds,
            });
        }
        Ok(Prepared { effect: effect.clone(), passes, mesh: gpu_mesh, mode, subdivided, prewarp, targets })
    }

    /// The mesh uploaded, or found among the last few uploads.
    fn gpu_mesh(&mut self, mesh: &Mesh) -> Result<Rc<GpuMesh>, RenderError> {
        let streams = mesh.streams();
        let mut hasher = blake3::Hasher::new();
        for (name, components, data) in &streams {
            hasher.update(name.as_bytes());
            hasher.update(&(*components as u64).to_le_bytes());
            for v in *data {
                hasher.update(&v.to_bits().to_le_bytes());
            }
        }
        for i in &mesh.indices {
            hasher.update(&i.to_le_bytes());
        }
        let key = hasher.finalize();
        if let Some(gpu) = self.meshes.get(&key) {
            return Ok(gpu.clone());
        }
        let gpu = Rc::new(GpuMesh::new(&self.gl, &streams, &mesh.indices)?);
        self.meshes.put(key, gpu.clone());
        Ok(gpu)
    }

    /// How many meshes are uploaded and kept (at most 8).
    pub fn cached_meshes(&self) -> usize {
        self.meshes.len()
    }

    /// Clears the bound target of `width` × `height` and draws `prepared` into it.
    pub fn draw(
        &self,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        // Float targets start as "nothing drawn", the others as the background.
        let clear = if prepared.mode.is_float() { [NO_HIT; 4] } else { prepared.effect.background() };
        // SAFETY: clearing the bound target.
        unsafe {
            self.gl.clear_color(clear[0], clear[1], clear[2], clear[3]);
            self.gl.stencil_mask(0xff);
            self.gl.clear_stencil(0);
            self.gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
        }
        self.draw_over(prepared, scene, values, width, height)
    }

    /// Draws `prepared` into the bound target without clearing it (a later layer of a
    /// frame); `scene.world` places the mesh.
    pub fn draw_over(
        &self,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        self.update_prewarp(prepared, scene, values)?;
        let gl = &self.gl;
        let effect = &prepared.effect;
        let frame = Frame::new(scene, width, height);
        // SAFETY: state changes and draws on objects owned by `prepared`.
        unsafe {
            for (k, (pass, ready)) in effect.passes.iter().zip(&prepared.passes).enumerate() {
                let draw_pass = |frame: &Frame| -> Result<(), RenderError> {
                    let frame = &frame.for_pass(k, ready.bounds);
                    apply_states(gl, &pass.states);
                    ready.program.bind();
                    for (uniform, unit, texture) in &ready.textures {
                        texture.bind(*unit);
                        if let Some(loc) = ready.program.uniform_location(uniform) {
                            gl.uniform_1_i32(Some(&loc), *unit as i32);
                        }
                    }
                    for u in &ready.program.uniforms {
                        if u.name == output::PROBE_INDEX {
                            if let Some(loc) = ready.program.uniform_location(&u.name) {
                                gl.uniform_1_f32(Some(&loc), scene.probe as f32);
                            }
                            continue;
                        }
                        let Some(var) = effect.variable(&u.name) else {
                            // Legacy state (ftransform, gl_ModelViewMatrix, gl_LightSource[0], ...
                            // rewritten as rl_ uniforms by gl::legacy): from the scene.
                            if let (Some(data), Some(loc)) =
                                (frame.legacy(&u.name, effect), ready.program.uniform_location(&u.name))
                            {
                                set_uniform(gl, &loc, u.gl_type, &data);
                            }
                            continue;
                        };
                        let Some(loc) = ready.program.uniform_location(&u.name) else {
                            continue;
                        };
                        let data: Vec<f32> = match &var.kind {
                            VariableKind::Editable(e) => {
                                values.get(&u.name).unwrap_or(&e.default).components()
                            }
                            VariableKind::Predefined(s) => frame.semantic(*s),
                            VariableKind::Array { values: Some(v), .. } => {
                                set_uniform_array(gl, &loc, u.gl_type, v);
                                continue;
                            }
                            // An array without values keeps the shader's initialiser.
                            VariableKind::Array { values: None, .. } => continue,
                        };
                        set_uniform(gl, &loc, u.gl_type, &data);
                    }
                    // The interface was checked in `prepare`, so every attribute has a stream;
                    // an error here is the driver's, and is passed on.
                    let mesh = ready.mesh.as_ref().unwrap_or(&prepared.mesh);
                    if let Err(e) = mesh.draw(&ready.program, &pass.streams) {
                        gl.use_program(None);
                        return Err(GlError::Resource(format!("drawing the mesh: {e}")).into());
                    }
                    Ok(())
                };
                // A pass with a render target draws into it (cleared, at its size, the
                // camera's aspect its own); later passes sample its texture.
                match ready.target.and_then(|k| Some((prepared.targets.get(k)?, &effect.targets[k]))) {
                    Some(((target, clear), spec)) => {
                        if spec.viewport {
                            let [sx, sy] = spec.viewport_scale;
                            let scaled = |n: u32, k: f32| ((n as f32 * k).round() as u32).max(1);
                            target.fit(scaled(width, sx), scaled(height, sy));
                        }
                        let frame = Frame::new(scene, target.width(), target.height());
                        if ready.feedback {
                            target.keep_previous();
                        }
                        use crate::effect::TargetClear;
                        let colour = matches!(pass.target_clear, TargetClear::All | TargetClear::Color);
                        let depth = matches!(pass.target_clear, TargetClear::All | TargetClear::Depth);
                        target.draw_into(colour.then_some(*clear), depth, || draw_pass(&frame))?;
                    }
                    None => draw_pass(&frame)?,
                }
            }
            gl.use_program(None);
        }
        Ok(())
    }

    /// Renders one frame offscreen and reads it back (top row first).
    pub fn render_image(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        scene: &Scene,
        values: &Values,
        size: (u32, u32),
    ) -> Result<RgbaImage, RenderError> {
        let layer = Layer { effect, material, mesh, values, world: scene.world };
        self.render_layers(&[layer], scene, size)
    }

    /// Renders the layers in order into one frame (one depth buffer), read back as RGBA8.
    pub fn render_layers(
        &mut self,
        layers: &[Layer],
        scene: &Scene,
        (width, height): (u32, u32),
    ) -> Result<RgbaImage, RenderError> {
        let target = self.render_target(layers, scene, (width, height), OutputMode::Color)?;
        let pixels = target.read_rgba8();
        Ok(RgbaImage::from_raw(width, height, pixels).expect("size matches"))
    }

    /// Renders one frame in `hit` or `steps` mode into an RGBA32F target and reads it back.
    #[allow(clippy::too_many_arguments)]
    pub fn render_float(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
        mode: OutputMode,
    ) -> Result<FloatImage, RenderError> {
        let layer = Layer { effect, material, mesh, values, world: scene.world };
        let target = self.render_target(&[layer], scene, (width, height), mode)?;
        Ok(FloatImage { width, height, data: target.read_rgba32f() })
    }

    /// Draws an already prepared effect into a target of its own and reads it back as
    /// floats (RGBA32F for `hit` and `steps`, RGBA8 scaled to [0, 1] otherwise): the debug
    /// views of the viewer, without compiling anything per frame. The default framebuffer
    /// is bound again afterwards.
    pub fn draw_float(
        &self,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
    ) -> Result<FloatImage, RenderError> {
        let format = if prepared.mode.is_float() { ColorFormat::Rgba32F } else { ColorFormat::Rgba8 };
        self.draw_read(prepared, scene, values, (width, height), format)
    }

    /// [`Renderer::draw_float`] into a target of `format` (RGBA8 read back scaled to [0, 1]).
    pub(crate) fn draw_read(
        &self,
        prepared: &Prepared,
        scene: &Scene,
        values: &Values,
        (width, height): (u32, u32),
        format: ColorFormat,
    ) -> Result<FloatImage, RenderError> {
        let target = Framebuffer::new(&self.gl, width, height, format)?;
        target.bind();
        let drawn = self.draw(prepared, scene, values, width, height);
        let data = match format {
            ColorFormat::Rgba32F => target.read_rgba32f(),
            _ => target.read_rgba8().into_iter().map(|b| b as f32 / 255.0).collect(),
        };
        // SAFETY: unbinding.
        unsafe { self.gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
        drawn?;
        Ok(FloatImage { width, height, data })
    }

    fn render_target(
        &mut self,
        layers: &[Layer],
        scene: &Scene,
        (width, height): (u32, u32),
        mode: OutputMode,
    ) -> Result<Framebuffer, RenderError> {
        let format = if mode.is_float() { ColorFormat::Rgba32F } else { ColorFormat::Rgba8 };
        let prepared = layers
            .iter()
            .map(|l| self.prepare_mode(l.effect, l.material, l.mesh, l.values, mode))
            .collect::<Result<Vec<_>, _>>()?;
        let target = Framebuffer::new(&self.gl, width, height, format)?;
        target.bind();
        for (k, (layer, prepared)) in layers.iter().zip(&prepared).enumerate() {
            let scene = Scene { world: layer.world, ..*scene };
            if k == 0 {
                self.draw(prepared, &scene, layer.values, width, height)?;
            } else {
                self.draw_over(prepared, &scene, layer.values, width, height)?;
            }
        }
        // SAFETY: unbinding.
        unsafe { self.gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
        Ok(target)
    }
}

/// Compiles a pass in an output mode: its own defines plus `RELIEFLAB_OUTPUT`.
fn build(gl: &Gl, pass: &crate::effect::Pass, mode: OutputMode) -> Result<Program, RenderError> {
    let mut defines = pass.defines.clone();
    defines.extend(mode.defines());
    let fragment = fragment_for(pass, mode);
    Ok(Program::build(gl, &pass.vertex, &fragment, &defines).map_err(EffectError::from)?)
}

/// A pass's fragment shader as the harness compiles it in `mode` (before the defines): what
/// the tests hold to the reference compiler, the probe's prelude included.
pub fn fragment_for(pass: &crate::effect::Pass, mode: OutputMode) -> crate::gl::ShaderSource {
    // The fixed-function alpha test, which no GL 2 shader can be spared by glow (it has no
    // glAlphaFunc): the fragment shader's main is wrapped to discard what fails it. Only the
    // picture is tested; the debug outputs keep every fragment.
    match (pass.states.alpha_func, mode) {
        (Some(func), OutputMode::Color) => {
            let mut f = pass.fragment.clone();
            f.text = crate::gl::legacy::alpha_test(&f.text, func.glsl(), pass.states.alpha_ref);
            f
        }
        // The probe: RELIEFLAB_PROBE defined before the shader's code, the kept fetch
        // written after its main (output.rs, "The probe").
        (_, OutputMode::Probe) => {
            let mut f = pass.fragment.clone();
            let text = crate::gl::program::with_prelude(&f.text, output::PROBE_PRELUDE);
            f.text = crate::gl::legacy::wrap_main(&text, "relieflab_probed_main", output::PROBE_OUTPUT);
            f
        }
        _ => pass.fragment.clone(),
    }
}

/// The baker a texture source names and its parameter values (the manifest's, variables'
/// current values, the baker's defaults), or an error naming the manifest.
fn baker_values(
    effect: &Effect,
    values: &Values,
    name: &str,
    params: &[(String, Param)],
) -> Result<(&'static dyn bakers::Baker, Vec<f32>), EffectError> {
    let fail = |m: String| EffectError::manifest(&effect.source, m);
    let baker = bakers::find(name).ok_or_else(|| {
        fail(format!("unknown map `{name}`; maps are: color, height, depth, {}", bakers::names().join(", ")))
    })?;
    let given: Vec<(String, f32)> =
        params.iter().map(|(k, p)| (k.clone(), param(effect, values, p))).collect();
    let values = bakers::resolve_params(baker, &given).map_err(|e| fail(format!("map = \"{name}\": {e}")))?;
    Ok((baker, values))
}

/// The most triangles a subdivided model may have: a finer cut is lowered to fit.
pub const MAX_SUBDIVIDED_TRIANGLES: usize = 1 << 20;

/// The count a model of `triangles` triangles is cut with: the effect's (1 to 512), lowered
/// so that the result has at most [`MAX_SUBDIVIDED_TRIANGLES`] (the plane's 2 triangles take
/// any count; the sphere's 3968 at most 16).
fn subdivision(effect: &Effect, values: &Values, p: &Param, triangles: usize) -> u32 {
    let asked = (param(effect, values, p).round() as i64).clamp(1, 512) as u32;
    let fits = ((MAX_SUBDIVIDED_TRIANGLES / triangles.max(1)) as f64).sqrt().floor().max(1.0) as u32;
    asked.min(fits)
}

/// A `model` on a map whose baker reads only height maps is the manifest's error.
fn check_model(effect: &Effect, baker: &dyn bakers::Baker, model: Option<&str>) -> Result<(), EffectError> {
    match model {
        Some(m) if !baker.reads_models() => Err(EffectError::manifest(
            &effect.source,
            format!(
                "map = \"{}\" bakes the material's height map; it takes no model (`model = \"{m}\"`)",
                baker.name()
            ),
        )),
        _ => Ok(()),
    }
}

fn param(effect: &Effect, values: &Values, p: &Param) -> f32 {
    match p {
        Param::Value(v) => *v,
        Param::Variable(name) => values
            .get(name)
            .or_else(|| effect.editable().find(|(n, _)| n == name).map(|(_, e)| &e.default))
            .map(Value::as_f32)
            .unwrap_or(0.0),
    }
}

/// A model's extent, object space: its box, centroid and bounding sphere (about the box's
/// centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
    pub centroid: Vec3,
    pub radius: f32,
}

impl Bounds {
    pub fn of(mesh: &Mesh) -> Bounds {
        if mesh.positions.is_empty() {
            return Bounds { min: Vec3::ZERO, max: Vec3::ZERO, centroid: Vec3::ZERO, radius: 0.0 };
        }
        let (min, max) = mesh.bounds();
        let centre = (min + max) * 0.5;
        let n = mesh.positions.len() as f32;
        let centroid = mesh.positions.iter().map(|p| Vec3::from(*p)).sum::<Vec3>() / n;
        let radius = mesh.positions.iter().map(|p| Vec3::from(*p).distance(centre)).fold(0.0, f32::max);
        Bounds { min, max, centroid, radius }
    }
}
