//! Draws an [`Effect`] on a mesh with a camera and a light into a target.
//!
//! The renderer resolves each pass's textures (material maps, baked maps, files), fills
//! predefined variables from the scene, artist-editable ones from their defaults or the
//! caller's overrides, binds uniforms by exact name and attributes by stream name.

pub mod camera;
pub mod live;
pub mod output;
pub mod prewarp;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;
use image::RgbaImage;

pub use camera::{Camera, View, DEFAULT_LIGHT};
pub use output::{OutputMode, NO_HIT};

use crate::assets::{bakers, image_io, AssetError, Material, Mesh};
use crate::effect::{
    Cull, Effect, EffectError, Param, Semantic, TextureSource, Value, VariableKind, WarpLayer,
};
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

/// Overrides of artist-editable variables, by name.
pub type Values = HashMap<String, Value>;

#[derive(Hash, PartialEq, Eq, Clone)]
enum TextureKey {
    Color(PathBuf),
    Height(PathBuf),
    Depth(PathBuf),
    /// Material folder, baker name, parameter values (bits).
    Baked(PathBuf, &'static str, Vec<u32>),
    /// A model baker's model (name or OBJ path), baker name, parameter values (bits).
    BakedModel(String, &'static str, Vec<u32>),
    File(PathBuf),
    Cube(PathBuf),
    Noise3D,
}

/// A cached texture's key: what the texels are, how they are sampled (filter, wrap,
/// anisotropy bits), and their revision.
type CacheKey = (TextureKey, [u32; 3], [u8; 32]);

/// A pass made ready to draw: its program and its textures by unit.
struct ReadyPass {
    program: Program,
    textures: Vec<(String, u32, Rc<Texture>)>,
    /// The render target it draws into (an index into `Prepared::targets`).
    target: Option<usize>,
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

/// The inputs of relief texture mapping's pre-warp (`prewarp`) and the textures it fills.
struct PreWarpState {
    quad: prewarp::Quad,
    width: u32,
    height: u32,
    /// The material's colour at the height map's size, its normal map, its depth 1 − h.
    color: RgbaImage,
    normal: RgbaImage,
    displ: Vec<f32>,
    depth_scale: Param,
    /// The depth scale `normal` was baked with.
    baked_at: f32,
    /// (pass, texture index, layer) of each pre-warped texture.
    slots: Vec<(usize, usize, WarpLayer)>,
    /// The eye (object space) and depth scale of the last warp.
    last: std::cell::Cell<Option<[f32; 4]>>,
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

/// The most textures the renderer keeps cached.
pub const TEXTURE_CACHE: usize = 64;

/// Owns the GL handle and caches textures (material maps and bakes) between frames.
pub struct Renderer {
    gl: Gl,
    /// Keyed by what the texels are and how they are sampled: OpenGL 2 keeps the sampler
    /// state in the texture object, so two samplings of one image are two textures.
    /// Each entry remembers when it was last used; past [`TEXTURE_CACHE`] entries the least
    /// recently used goes (a prepared effect keeps its own textures alive).
    /// The third part of the key is the texels' revision: the material's hash, or a file's
    /// size and modification time, so a changed file is read again.
    textures: HashMap<CacheKey, (Rc<Texture>, u64)>,
    /// Counts texture lookups, for the cache's "last used".
    uses: u64,
    /// Baked maps on disk, shared by every run.
    bake_cache: bakers::cache::BakeCache,
    /// Meshes uploaded lately, by a hash of their streams: a re-prepare (a reload, another
    /// technique, a debug view) on the same mesh uploads nothing. Most recent last.
    meshes: Vec<(blake3::Hash, Rc<GpuMesh>)>,
}

impl Renderer {
    pub fn new(gl: Gl) -> Renderer {
        Renderer {
            gl,
            textures: HashMap::new(),
            uses: 0,
            bake_cache: bakers::cache::BakeCache::user(),
            meshes: Vec::new(),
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
        let targets = effect
            .targets
            .iter()
            .map(|t| {
                crate::gl::framebuffer::TextureTarget::new(&self.gl, t.width, t.height, t.float)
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
                let texture =
                    match &binding.source {
                        TextureSource::PreWarp { layer, depth_scale } => {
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
                            let (w, h) = (state.width, state.height);
                            // Filled by the first draw; until then the unwarped texels.
                            let texture = match layer {
                                WarpLayer::Color => Texture::new(
                                    &self.gl,
                                    w,
                                    h,
                                    TexelData::Rgba8(state.color.as_raw()),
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
                            Rc::new(texture.map_err(|e| {
                                AssetError::file(&material.dir.join("height.png"), e.to_string())
                            })?)
                        }
                        TextureSource::Target(name) => {
                            let k = target_index(name).expect("the manifest checked the target");
                            targets[k].0.texture.clone()
                        }
                        source => self.texture(effect, values, material, source, binding.sampler)?,
                    };
                textures.push((binding.uniform.clone(), binding.unit, texture));
            }
            passes.push(ReadyPass {
                program,
                textures,
                target: pass.target.as_deref().and_then(target_index),
                mesh: own_mesh,
                bounds,
            });
        }
        Ok(Prepared { effect: effect.clone(), passes, mesh: gpu_mesh, mode, subdivided, prewarp, targets })
    }

    /// What relief texture mapping warps: the material at its height map's size, and the
    /// polygon it lies on.
    fn prewarp_state(
        &mut self,
        effect: &Effect,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        depth_scale: &Param,
    ) -> Result<PreWarpState, RenderError> {
        let quad = prewarp::Quad::of(mesh).map_err(|m| EffectError::manifest(&effect.source, m))?;
        let h = &material.height;
        let color = if material.color.dimensions() == (h.width, h.height) {
            material.color.clone()
        } else {
            image::imageops::resize(&material.color, h.width, h.height, image::imageops::FilterType::Triangle)
        };
        let ds = param(effect, values, depth_scale);
        let normal = self.normal_image(material, ds);
        let displ = h.data.iter().map(|v| 1.0 - v.clamp(0.0, 1.0)).collect();
        Ok(PreWarpState {
            quad,
            width: h.width,
            height: h.height,
            color,
            normal,
            displ,
            depth_scale: depth_scale.clone(),
            baked_at: ds,
            slots: Vec::new(),
            last: std::cell::Cell::new(None),
        })
    }

    /// The material's normal map baked with `depth_scale` (from the bake cache).
    fn normal_image(&self, material: &Material, depth_scale: f32) -> RgbaImage {
        let baker = bakers::find("normal").expect("the normal baker exists");
        let params = bakers::resolve_params(baker, &[("depth_scale".to_owned(), depth_scale)])
            .unwrap_or_else(|_| vec![depth_scale]);
        self.bake_cache.bake(baker, &material.height, &params, &bakers::Progress::quiet()).0.into_rgba8()
    }

    /// Warps the material again for `scene`'s eye when it (or the depth scale) moved since
    /// the last warp, and uploads the results.
    fn update_prewarp(&self, prepared: &Prepared, scene: &Scene, values: &Values) -> Result<(), RenderError> {
        let Some(state) = &prepared.prewarp else { return Ok(()) };
        let eye = scene.world.inverse().transform_point3(scene.camera.eye());
        let ds = param(&prepared.effect, values, &state.depth_scale);
        let key = [eye.x, eye.y, eye.z, ds];
        if state.last.get() == Some(key) {
            return Ok(());
        }
        // A unit of displacement moves a point depth_scale texture units down (the tracers'
        // convention): |a| object units per texture unit along u.
        let f = -state.quad.normal() * ds * state.quad.a.length();
        let k = prewarp::Constants::new(&state.quad, f, eye);
        let warped =
            prewarp::prewarp(&[&state.color, &state.normal], &state.displ, state.width, state.height, k);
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
        if let Some(k) = self.meshes.iter().position(|(h, _)| *h == key) {
            let entry = self.meshes.remove(k);
            let gpu = entry.1.clone();
            self.meshes.push(entry);
            return Ok(gpu);
        }
        let gpu = Rc::new(GpuMesh::new(&self.gl, &streams, &mesh.indices)?);
        if self.meshes.len() >= MESH_CACHE {
            self.meshes.remove(0);
        }
        self.meshes.push((key, gpu.clone()));
        Ok(gpu)
    }

    /// How many meshes are uploaded and kept (at most 8).
    pub fn cached_meshes(&self) -> usize {
        self.meshes.len()
    }

    fn texture(
        &mut self,
        effect: &Effect,
        values: &Values,
        material: &Material,
        source: &TextureSource,
        sampler: crate::gl::SamplerState,
    ) -> Result<Rc<Texture>, RenderError> {
        if let TextureSource::Floats { width, height, data } = source {
            let texture = Texture::new(&self.gl, *width, *height, TexelData::Rgba32F(data), sampler)?;
            return Ok(Rc::new(texture));
        }
        let key = key_of(effect, values, material, source)?
            .expect("program floats are uploaded above; pre-warped maps are made by prepare_mode");
        let sampling = [sampler.filter as u32, sampler.wrap as u32, sampler.anisotropy.to_bits()];
        let revision = match &key {
            TextureKey::File(path) | TextureKey::Cube(path) => file_stamp(path),
            TextureKey::Noise3D => [0; 32],
            TextureKey::BakedModel(model, ..) => file_stamp(Path::new(model)),
            _ => *material.revision.as_bytes(),
        };
        self.uses += 1;
        if let Some((t, used)) = self.textures.get_mut(&(key.clone(), sampling, revision)) {
            *used = self.uses;
            return Ok(t.clone());
        }
        // Where the texels come from, for messages.
        let origin = match &key {
            TextureKey::Color(dir) => dir.join("color.png"),
            TextureKey::Height(dir) | TextureKey::Depth(dir) | TextureKey::Baked(dir, ..) => {
                dir.join("height.png")
            }
            TextureKey::File(path) | TextureKey::Cube(path) => path.clone(),
            TextureKey::BakedModel(model, ..) => PathBuf::from(model),
            TextureKey::Noise3D => PathBuf::from("noise3d"),
        };
        // Cube maps and 3D textures are made here; the rest from one image below.
        let special = match &key {
            TextureKey::Cube(path) => Some(cube_map(&self.gl, path, sampler)?),
            TextureKey::Noise3D => {
                Some(Texture::volume(&self.gl, 32, &noise_3d(32), sampler).map_err(RenderError::from)?)
            }
            _ => None,
        };
        if let Some(texture) = special {
            let texture = Rc::new(texture);
            self.insert_texture((key, sampling, revision), texture.clone());
            return Ok(texture);
        }
        let image = self.image_of(effect, material, &key)?;
        let limit = crate::gl::texture::max_size(&self.gl);
        if image.width() > limit || image.height() > limit {
            return Err(AssetError::file(
                &origin,
                format!(
                    "{}x{} is larger than this driver's GL_MAX_TEXTURE_SIZE ({limit}); scale it down",
                    image.width(),
                    image.height()
                ),
            )
            .into());
        }
        let texture =
            Texture::new(&self.gl, image.width(), image.height(), TexelData::Rgba8(image.as_raw()), sampler)
                .map_err(|e| AssetError::file(&origin, e.to_string()))?;
        let texture = Rc::new(texture);
        self.insert_texture((key, sampling, revision), texture.clone());
        Ok(texture)
    }

    /// The texels a texture key stands for (the material's maps, a bake, a file).
    fn image_of(
        &self,
        effect: &Effect,
        material: &Material,
        key: &TextureKey,
    ) -> Result<RgbaImage, RenderError> {
        Ok(match key {
            TextureKey::Color(_) => material.color.clone(),
            TextureKey::Height(_) | TextureKey::Depth(_) => {
                let h = &material.height;
                let depth = matches!(key, TextureKey::Depth(_));
                RgbaImage::from_fn(h.width, h.height, |x, y| {
                    let height = h.data[(y * h.width + x) as usize];
                    let value = if depth { 1.0 - height } else { height };
                    let v = (value.clamp(0.0, 1.0) * 255.0).round() as u8;
                    image::Rgba([v, v, v, v])
                })
            }
            TextureKey::Baked(_, name, bits) => {
                let values: Vec<f32> = bits.iter().map(|b| f32::from_bits(*b)).collect();
                let baker = bakers::find(name).expect("found when the key was made");
                let label = format!("baking {name} for {}", material.name);
                let progress = bakers::Progress::new(&label);
                self.bake_cache.bake(baker, &material.height, &values, &progress).0.into_rgba8()
            }
            TextureKey::BakedModel(model, name, bits) => {
                let values: Vec<f32> = bits.iter().map(|b| f32::from_bits(*b)).collect();
                let baker = bakers::find(name).expect("found when the key was made");
                let mesh = crate::assets::resolve_model_in(model, &effect.dir())?;
                let progress = bakers::Progress::new(&format!("baking {name} for model {model}"));
                baker.bake_model(&mesh, &values, &progress).expect("checked: reads models").into_rgba8()
            }
            TextureKey::File(path) => image_io::load_rgba(path)?,
            TextureKey::Cube(_) | TextureKey::Noise3D => unreachable!("made above"),
        })
    }

    /// The RGBA8 image a 2D texture source of `effect` holds for `material` and `values`
    /// (what `relieflab export` writes beside a workspace); an error for sources made per
    /// frame or not 2D (pre-warped, cube, 3D, program floats).
    pub fn texture_image(
        &mut self,
        effect: &Effect,
        material: &Material,
        source: &TextureSource,
        values: &Values,
    ) -> Result<RgbaImage, RenderError> {
        let key = match key_of(effect, values, material, source)? {
            Some(key @ (TextureKey::Color(_) | TextureKey::Height(_) | TextureKey::Depth(_))) => key,
            Some(key @ (TextureKey::Baked(..) | TextureKey::BakedModel(..) | TextureKey::File(_))) => key,
            _ => {
                let what = match source {
                    TextureSource::PreWarp { .. } => "a pre-warped map (made on the CPU for each camera)",
                    TextureSource::CubeFile(_) => "a cube map",
                    TextureSource::Noise3D => "a 3D texture",
                    _ => "a texture the program makes",
                };
                return Err(EffectError::manifest(
                    &effect.source,
                    format!("{what} is not one 2D image a workspace can hold: it cannot be written out"),
                )
                .into());
            }
        };
        self.image_of(effect, material, &key)
    }

    /// Caches `texture`, dropping the least recently used past [`TEXTURE_CACHE`].
    fn insert_texture(&mut self, key: CacheKey, texture: Rc<Texture>) {
        if self.textures.len() >= TEXTURE_CACHE {
            if let Some(oldest) =
                self.textures.iter().min_by_key(|(_, (_, used))| *used).map(|(k, _)| k.clone())
            {
                self.textures.remove(&oldest);
            }
        }
        self.textures.insert(key, (texture, self.uses));
    }

    /// Brings `prepared`'s textures up to date with `values`: a baked map whose parameters
    /// follow a variable (the normal map's `depth_scale`) is rebaked — or found in the cache —
    /// when the variable changed, and a model cut by a variable's count is cut again; nothing
    /// is uploaded when nothing changed. Returns how many textures (and meshes) were replaced.
    pub fn refresh(
        &mut self,
        prepared: &mut Prepared,
        material: &Material,
        values: &Values,
    ) -> Result<usize, RenderError> {
        let mut replaced = 0;
        // A subdivision that follows a variable: the model cut again (or found uploaded).
        if let (Some((base, n)), Some(p)) = (&prepared.subdivided, &prepared.effect.subdivide) {
            let wanted = subdivision(&prepared.effect, values, p, base.triangle_count());
            if wanted != *n {
                let base = base.clone();
                prepared.mesh = self.gpu_mesh(&base.subdivided(wanted))?;
                prepared.subdivided = Some((base, wanted));
                replaced += 1;
            }
        }
        // Pre-warped maps: the normal map they warp follows the depth scale.
        if let Some(state) = &mut prepared.prewarp {
            let ds = param(&prepared.effect, values, &state.depth_scale);
            if ds != state.baked_at {
                state.normal = self.normal_image(material, ds);
                state.baked_at = ds;
                state.last.set(None);
                replaced += 1;
            }
        }
        let effect = &prepared.effect;
        for (pass, ready) in effect.passes.iter().zip(&mut prepared.passes) {
            for (binding, slot) in pass.textures.iter().zip(&mut ready.textures) {
                if matches!(binding.source, TextureSource::PreWarp { .. } | TextureSource::Target(_)) {
                    continue;
                }
                let texture = self.texture(effect, values, material, &binding.source, binding.sampler)?;
                if !Rc::ptr_eq(&texture, &slot.2) {
                    slot.2 = texture;
                    replaced += 1;
                }
            }
        }
        Ok(replaced)
    }

    /// How many textures the cache holds (at most [`TEXTURE_CACHE`]).
    pub fn cached_textures(&self) -> usize {
        self.textures.len()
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
        let clear = match prepared.mode {
            OutputMode::Color | OutputMode::Normal | OutputMode::Shadow => {
                prepared.effect.passes.first().map(|p| p.states.clear_color).unwrap_or([0.0; 4])
            }
            OutputMode::Hit | OutputMode::Steps => [NO_HIT; 4],
        };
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

/// The cache key of a texture source (the material's maps, a bake with its parameter values,
/// a file); None for what is made per prepare or per frame (program floats, pre-warped maps).
fn key_of(
    effect: &Effect,
    values: &Values,
    material: &Material,
    source: &TextureSource,
) -> Result<Option<TextureKey>, RenderError> {
    let dir = material.dir.clone();
    Ok(Some(match source {
        TextureSource::Color => TextureKey::Color(dir),
        TextureSource::Height => TextureKey::Height(dir),
        TextureSource::Depth => TextureKey::Depth(dir),
        TextureSource::Baked { baker, params, model } => {
            let (baker, values) = baker_values(effect, values, baker, params)?;
            check_model(effect, baker, model.as_deref())?;
            let bits = values.iter().map(|v| v.to_bits()).collect();
            match model {
                Some(m) => TextureKey::BakedModel(m.clone(), baker.name(), bits),
                None => TextureKey::Baked(dir, baker.name(), bits),
            }
        }
        TextureSource::File(path) => TextureKey::File(path.clone()),
        TextureSource::CubeFile(path) => TextureKey::Cube(path.clone()),
        TextureSource::Noise3D => TextureKey::Noise3D,
        TextureSource::Floats { .. } | TextureSource::PreWarp { .. } | TextureSource::Target(_) => {
            return Ok(None)
        }
    }))
}

/// A cube map from an image: a 6:1 strip of faces (+X −X +Y −Y +Z −Z), or the one image
/// on every face.
fn cube_map(gl: &Gl, path: &Path, sampler: crate::gl::SamplerState) -> Result<Texture, RenderError> {
    let image = image_io::load_rgba(path)?;
    let (w, h) = image.dimensions();
    let side = if w == 6 * h { h } else { w.min(h) };
    let faces: Vec<RgbaImage> = if w == 6 * h {
        (0..6).map(|k| image::imageops::crop_imm(&image, k * h, 0, h, h).to_image()).collect()
    } else {
        let square = image::imageops::crop_imm(&image, 0, 0, side, side).to_image();
        vec![square; 6]
    };
    let raws: Vec<&[u8]> = faces.iter().map(|f| f.as_raw().as_slice()).collect();
    let faces: [&[u8]; 6] = raws.try_into().expect("six faces");
    Texture::cube(gl, side, faces, sampler).map_err(|e| AssetError::file(path, e.to_string()).into())
}

/// `n`³ RGBA8 texels of smooth value noise (trilinear between random lattice values, two
/// octaves), the same every run.
fn noise_3d(n: u32) -> Vec<u8> {
    let lattice = |x: i32, y: i32, z: i32, seed: u32| -> f32 {
        let mut h = (x as u32).wrapping_mul(73856093)
            ^ (y as u32).wrapping_mul(19349663)
            ^ (z as u32).wrapping_mul(83492791)
            ^ seed;
        h ^= h >> 13;
        h = h.wrapping_mul(0x5bd1e995);
        h ^= h >> 15;
        (h & 0xffff) as f32 / 65535.0
    };
    let smooth = |p: [f32; 3], cells: f32, seed: u32| -> f32 {
        let q = p.map(|c| c * cells);
        let i = q.map(|c| c.floor() as i32);
        let f = [q[0] - i[0] as f32, q[1] - i[1] as f32, q[2] - i[2] as f32].map(|t| t * t * (3.0 - 2.0 * t));
        let wrap = |c: i32| c.rem_euclid(cells as i32);
        let mut v = 0.0;
        for corner in 0..8 {
            let d = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let w: f32 = (0..3).map(|k| if d[k] == 1 { f[k] } else { 1.0 - f[k] }).product();
            v += w * lattice(wrap(i[0] + d[0]), wrap(i[1] + d[1]), wrap(i[2] + d[2]), seed);
        }
        v
    };
    let mut out = Vec::with_capacity((n * n * n * 4) as usize);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let p = [x, y, z].map(|c| (c as f32 + 0.5) / n as f32);
                let v = 0.65 * smooth(p, 4.0, 1) + 0.35 * smooth(p, 8.0, 2);
                let b = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
                let g = (smooth(p, 4.0, 3).clamp(0.0, 1.0) * 255.0).round() as u8;
                out.extend([b, g, 255 - b, 255]);
            }
        }
    }
    out
}

/// A file's size and modification time, hashed (zeros when it cannot be read: the load
/// that follows reports why).
fn file_stamp(path: &Path) -> [u8; 32] {
    let Ok(meta) = std::fs::metadata(path) else { return [0; 32] };
    let modified = meta.modified().ok().and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok());
    let mut hasher = blake3::Hasher::new();
    hasher.update(&meta.len().to_le_bytes());
    hasher.update(&modified.map(|d| d.as_nanos()).unwrap_or(0).to_le_bytes());
    *hasher.finalize().as_bytes()
}

/// Compiles a pass in an output mode: its own defines plus `RELIEFLAB_OUTPUT`.
fn build(gl: &Gl, pass: &crate::effect::Pass, mode: OutputMode) -> Result<Program, RenderError> {
    let mut defines = pass.defines.clone();
    defines.extend(mode.defines());
    // The fixed-function alpha test, which no GL 2 shader can be spared by glow (it has no
    // glAlphaFunc): the fragment shader's main is wrapped to discard what fails it. Only the
    // picture is tested; the debug outputs keep every fragment.
    let fragment = match (pass.states.alpha_func, mode) {
        (Some(func), OutputMode::Color) => {
            let mut f = pass.fragment.clone();
            f.text = crate::gl::legacy::alpha_test(&f.text, func.glsl(), pass.states.alpha_ref);
            f
        }
        _ => pass.fragment.clone(),
    };
    Ok(Program::build(gl, &pass.vertex, &fragment, &defines).map_err(EffectError::from)?)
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

/// The matrices and vectors of one frame, from which predefined variables are read.
struct Frame {
    world: Mat4,
    view: Mat4,
    projection: Mat4,
    eye: Vec3,
    target: Vec3,
    up: Vec3,
    fov_y: f32,
    /// The near and far clip distances.
    clip: (f32, f32),
    light: Vec3,
    time: f32,
    frame_time: f32,
    mouse: Mouse,
    viewport: [f32; 2],
    /// The pass being drawn (`PassIndex`, the per-pass random fractions).
    pass: usize,
    /// The model the pass draws, object space (the `Model…` semantics).
    bounds: Bounds,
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

impl Frame {
    fn new(scene: &Scene, width: u32, height: u32) -> Frame {
        let rotation_up = (scene.camera.view().inverse()).transform_vector3(Vec3::Y);
        Frame {
            world: scene.world,
            view: scene.camera.view(),
            projection: scene.camera.projection(width as f32 / height.max(1) as f32),
            eye: scene.camera.eye(),
            target: scene.camera.target,
            up: rotation_up,
            fov_y: scene.camera.fov_y,
            clip: scene.camera.clip(),
            light: scene.light,
            time: scene.time,
            frame_time: scene.frame_time,
            mouse: scene.mouse,
            viewport: [width as f32, height as f32],
            pass: 0,
            bounds: Bounds { min: Vec3::ZERO, max: Vec3::ZERO, centroid: Vec3::ZERO, radius: 0.0 },
        }
    }

    fn for_pass(&self, pass: usize, bounds: Bounds) -> Frame {
        Frame { pass, bounds, ..*self }
    }

    /// A fraction in [0, 1) fixed by the time, the pass (for per-pass values) and the
    /// variable's number: RenderMonkey's random fractions, repeatable for a given frame.
    fn random(&self, n: u8, pass: Option<usize>) -> f32 {
        let mut x =
            (self.time.to_bits() as u64) << 32 ^ (n as u64) << 8 ^ pass.map_or(0xff, |p| p as u64 & 0xff);
        // SplitMix64's finaliser.
        x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^= x >> 31;
        (x >> 40) as f32 / (1u64 << 24) as f32
    }

    /// The value of a legacy built-in (`gl::legacy`'s `rl_` names) in this frame: the
    /// fixed-function state a compatibility context would hold for this camera, model and
    /// light — OpenGL's defaults where the scene says nothing (light 0 white, the others
    /// dark; the default material; the light in eye space, as `glLightfv` stores it).
    fn legacy(&self, name: &str, effect: &Effect) -> Option<Vec<f32>> {
        let m = |m: Mat4| m.to_cols_array().to_vec();
        let model_view = self.view * self.world;
        let mvp = self.projection * model_view;
        let matrix = |base: Mat4, suffix: &str| -> Option<Vec<f32>> {
            Some(match suffix {
                "" => m(base),
                "Inverse" => m(base.inverse()),
                "Transpose" => m(base.transpose()),
                "InverseTranspose" => m(base.inverse().transpose()),
                _ => return None,
            })
        };
        if let Some(rest) = name.strip_prefix("rl_ModelViewProjectionMatrix") {
            return matrix(mvp, rest);
        }
        if let Some(rest) = name.strip_prefix("rl_ModelViewMatrix") {
            return matrix(model_view, rest);
        }
        if let Some(rest) = name.strip_prefix("rl_ProjectionMatrix") {
            return matrix(self.projection, rest);
        }
        let light_eye = self.view.transform_point3(self.light);
        // A light the effect sets (a workspace's light object), as glLightfv stores it: the
        // position and spot direction in eye space.
        let set_light = |l: &crate::effect::FixedLight, field: &str| -> Option<Vec<f32>> {
            let p = Vec4::from(l.position);
            let eye = self.view * p;
            Some(match field {
                "ambient" => l.ambient.to_vec(),
                "diffuse" => l.diffuse.to_vec(),
                "specular" => l.specular.to_vec(),
                "position" => eye.to_array().to_vec(),
                "halfVector" => {
                    let to_light = if p.w == 0.0 { eye.truncate() } else { eye.truncate() / eye.w };
                    (to_light.normalize_or_zero() + Vec3::Z)
                        .normalize_or_zero()
                        .extend(0.0)
                        .to_array()
                        .to_vec()
                }
                "spotDirection" => {
                    self.view.transform_vector3(Vec3::from(l.spot_direction)).to_array().to_vec()
                }
                "spotExponent" => vec![l.spot_exponent],
                "spotCutoff" => vec![l.spot_cutoff],
                "spotCosCutoff" => vec![l.spot_cutoff.to_radians().cos()],
                "constantAttenuation" => vec![l.attenuation[0]],
                "linearAttenuation" => vec![l.attenuation[1]],
                "quadraticAttenuation" => vec![l.attenuation[2]],
                _ => return None,
            })
        };
        let default_light = |k: usize, field: &str| -> Option<Vec<f32>> {
            if let Some((_, l)) = effect.lights.iter().find(|(i, _)| *i == k) {
                return set_light(l, field);
            }
            let on = if k == 0 { 1.0 } else { 0.0 };
            Some(match field {
                "ambient" => vec![0.0, 0.0, 0.0, 1.0],
                "diffuse" | "specular" => vec![on, on, on, 1.0],
                "position" if k == 0 => vec![light_eye.x, light_eye.y, light_eye.z, 1.0],
                "position" => vec![0.0, 0.0, 1.0, 0.0],
                "halfVector" => (light_eye.normalize_or_zero() + Vec3::Z)
                    .normalize_or_zero()
                    .extend(0.0)
                    .to_array()
                    .to_vec(),
                "spotDirection" => vec![0.0, 0.0, -1.0],
                "spotExponent" | "linearAttenuation" | "quadraticAttenuation" => vec![0.0],
                "spotCutoff" => vec![180.0],
                "spotCosCutoff" => vec![-1.0],
                "constantAttenuation" => vec![1.0],
                _ => return None,
            })
        };
        let material = |field: &str| -> Option<Vec<f32>> {
            let m = effect.front_material.unwrap_or_default();
            Some(match field {
                "emission" => m.emission.to_vec(),
                "ambient" => m.ambient.to_vec(),
                "diffuse" => m.diffuse.to_vec(),
                "specular" => m.specular.to_vec(),
                "shininess" => vec![m.shininess],
                _ => return None,
            })
        };
        match name {
            "rl_NormalMatrix" => {
                Some(glam::Mat3::from_mat4(model_view).inverse().transpose().to_cols_array().to_vec())
            }
            "rl_NormalScale" => Some(vec![1.0]),
            "rl_TextureMatrix" => Some(m(Mat4::IDENTITY).repeat(8)),
            "rl_LightModel.ambient" => Some(vec![0.2, 0.2, 0.2, 1.0]),
            _ => {
                if let Some(rest) = name.strip_prefix("rl_LightSource[") {
                    let (k, field) = rest.split_once("].")?;
                    return default_light(k.parse().ok()?, field);
                }
                let field = name
                    .strip_prefix("rl_FrontMaterial.")
                    .or_else(|| name.strip_prefix("rl_BackMaterial."))?;
                material(field)
            }
        }
    }

    fn semantic(&self, s: Semantic) -> Vec<f32> {
        use crate::effect::semantic::{Clock, Form, Matrix, Wave, CYCLE_PERIOD};
        let v4 = |v: Vec3, w: f32| v.extend(w).to_array().to_vec();
        let world_point = |p: Vec3| v4(self.world.transform_point3(p), 1.0);
        let [w, h] = self.viewport;
        let mouse_ndc = [self.mouse.x / w.max(1.0), self.mouse.y / h.max(1.0)];
        let button = |k: usize| if self.mouse.buttons[k] { 1.0 } else { 0.0 };
        let forward = (self.target - self.eye).normalize_or_zero();
        match s {
            Semantic::Matrix(m, f) => {
                let base = match m {
                    Matrix::View => self.view,
                    Matrix::Projection => self.projection,
                    Matrix::ViewProjection => self.projection * self.view,
                    Matrix::World => self.world,
                    Matrix::WorldView => self.view * self.world,
                    Matrix::WorldViewProjection => self.projection * self.view * self.world,
                };
                let m = match f {
                    Form::Plain => base,
                    Form::Transpose => base.transpose(),
                    Form::Inverse => base.inverse(),
                    Form::InverseTranspose => base.inverse().transpose(),
                };
                m.to_cols_array().to_vec()
            }
            Semantic::Time(clock, wave) => {
                let seconds = self.time.rem_euclid(CYCLE_PERIOD);
                let t = match clock {
                    Clock::Seconds => seconds,
                    Clock::Fraction => seconds / CYCLE_PERIOD,
                    Clock::Angle => seconds / CYCLE_PERIOD * std::f32::consts::TAU,
                };
                match wave {
                    Wave::Value => vec![t],
                    Wave::Cos => vec![t.cos()],
                    Wave::Sin => vec![t.sin()],
                    Wave::Tan => vec![t.tan()],
                    Wave::Packed => vec![t, t.cos(), t.sin(), t.tan()],
                }
            }
            Semantic::TimeCyclePeriod => vec![CYCLE_PERIOD],
            Semantic::Fps => vec![if self.frame_time > 0.0 { 1.0 / self.frame_time } else { 0.0 }],
            Semantic::TimeElapsed => vec![self.frame_time],
            Semantic::ViewportWidth => vec![w],
            Semantic::ViewportHeight => vec![h],
            Semantic::ViewportDimensions => vec![w, h],
            Semantic::ViewportWidthInverse => vec![1.0 / w.max(1.0)],
            Semantic::ViewportHeightInverse => vec![1.0 / h.max(1.0)],
            Semantic::InverseViewportDimensions => vec![1.0 / w.max(1.0), 1.0 / h.max(1.0)],
            Semantic::RandomPerPass(n) => vec![self.random(n, Some(self.pass))],
            Semantic::RandomPerEffect(n) => vec![self.random(n, None)],
            Semantic::PassIndex => vec![self.pass as f32],
            Semantic::LeftMouseButton => vec![button(0)],
            Semantic::MiddleMouseButton => vec![button(1)],
            Semantic::RightMouseButton => vec![button(2)],
            Semantic::MouseButtonsPacked => vec![button(0), button(1), button(2), 0.0],
            Semantic::MouseCoordinateX => vec![self.mouse.x],
            Semantic::MouseCoordinateY => vec![self.mouse.y],
            Semantic::MouseCoordinateXNdc => vec![mouse_ndc[0]],
            Semantic::MouseCoordinateYNdc => vec![mouse_ndc[1]],
            Semantic::MouseCoordsPacked => vec![self.mouse.x, self.mouse.y, mouse_ndc[0], mouse_ndc[1]],
            Semantic::MouseCoordinateXY => vec![self.mouse.x, self.mouse.y],
            Semantic::MouseCoordinateXYNdc => mouse_ndc.to_vec(),
            Semantic::ModelBoundingBoxTopLeftCorner | Semantic::ModelBoundingBoxBottomRightCorner => {
                // The box of the world-placed corners.
                let b = &self.bounds;
                let corners = (0..8).map(|k| {
                    let pick = |bit: u32, lo: f32, hi: f32| if k >> bit & 1 == 0 { lo } else { hi };
                    self.world.transform_point3(Vec3::new(
                        pick(0, b.min.x, b.max.x),
                        pick(1, b.min.y, b.max.y),
                        pick(2, b.min.z, b.max.z),
                    ))
                });
                let (lo, hi) = corners.fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), c| {
                    (lo.min(c), hi.max(c))
                });
                v4(if s == Semantic::ModelBoundingBoxTopLeftCorner { lo } else { hi }, 1.0)
            }
            Semantic::ModelBoundingBoxCenter | Semantic::ModelBoundingSphereCenter => {
                world_point((self.bounds.min + self.bounds.max) * 0.5)
            }
            Semantic::ModelCentroid => world_point(self.bounds.centroid),
            Semantic::ModelBoundingSphereRadius => {
                let scale = self
                    .world
                    .x_axis
                    .truncate()
                    .length()
                    .max(self.world.y_axis.truncate().length())
                    .max(self.world.z_axis.truncate().length());
                vec![self.bounds.radius * scale]
            }
            Semantic::ViewPosition => v4(self.eye, 1.0),
            Semantic::ViewDirection => v4(forward, 0.0),
            Semantic::ViewSideVector => v4(forward.cross(self.up).normalize_or_zero(), 0.0),
            Semantic::ViewUpVector => v4(self.up.normalize_or_zero(), 0.0),
            Semantic::Fov => vec![self.fov_y.to_radians()],
            Semantic::NearClipPlane => vec![self.clip.0],
            Semantic::FarClipPlane => vec![self.clip.1],
            Semantic::LightPosition => v4(self.light, 1.0),
        }
    }
}

/// Sets every fixed-function state a pass may set: what `st` says, OpenGL's default for the
/// rest, whatever the host left bound (egui leaves blending on, which would blend the `hit`
/// output — alpha = fetches — with the background).
unsafe fn apply_states(gl: &glow::Context, st: &crate::effect::RenderStates) {
    match st.blending() {
        None => gl.disable(glow::BLEND),
        Some(([src, dst], [src_a, dst_a])) => {
            gl.enable(glow::BLEND);
            gl.blend_func_separate(src.gl(), dst.gl(), src_a.gl(), dst_a.gl());
        }
    }
    gl.blend_equation(st.blend_equation.gl());
    let [r, g, b, a] = st.blend_color;
    gl.blend_color(r, g, b, a);
    gl.depth_mask(st.depth_write);
    gl.depth_func(st.depth_func.gl());
    gl.depth_range_f32(st.depth_range[0], st.depth_range[1]);
    let [r, g, b, a] = st.color_write;
    gl.color_mask(r, g, b, a);
    if st.depth_test {
        gl.enable(glow::DEPTH_TEST);
    } else {
        gl.disable(glow::DEPTH_TEST);
    }
    match st.cull {
        Cull::None => gl.disable(glow::CULL_FACE),
        Cull::Back | Cull::Front | Cull::Both => {
            gl.enable(glow::CULL_FACE);
            gl.cull_face(match st.cull {
                Cull::Front => glow::FRONT,
                Cull::Both => glow::FRONT_AND_BACK,
                _ => glow::BACK,
            });
        }
    }
    gl.front_face(match st.front_face {
        crate::effect::FrontFace::Ccw => glow::CCW,
        crate::effect::FrontFace::Cw => glow::CW,
    });
    gl.polygon_mode(
        glow::FRONT_AND_BACK,
        match st.polygon_mode {
            crate::effect::PolygonMode::Fill => glow::FILL,
            crate::effect::PolygonMode::Line => glow::LINE,
            crate::effect::PolygonMode::Point => glow::POINT,
        },
    );
    match st.stencil {
        Some(t) => {
            gl.enable(glow::STENCIL_TEST);
            gl.stencil_func(t.func.gl(), t.reference as i32, t.mask as u32);
            gl.stencil_op(t.fail.gl(), t.depth_fail.gl(), t.pass.gl());
            gl.stencil_mask(t.write_mask as u32);
        }
        None => {
            gl.disable(glow::STENCIL_TEST);
            gl.stencil_mask(0xff);
        }
    }
    gl.line_width(st.line_width);
    let offset = [glow::POLYGON_OFFSET_FILL, glow::POLYGON_OFFSET_LINE, glow::POLYGON_OFFSET_POINT];
    match st.polygon_offset {
        Some([factor, units]) => {
            offset.iter().for_each(|cap| gl.enable(*cap));
            gl.polygon_offset(factor, units);
        }
        None => offset.iter().for_each(|cap| gl.disable(*cap)),
    }
}

/// Sets a uniform array of GL type `gl_type` from its elements' components, in order.
unsafe fn set_uniform_array(gl: &glow::Context, loc: &glow::UniformLocation, gl_type: u32, d: &[f32]) {
    match gl_type {
        glow::FLOAT => gl.uniform_1_f32_slice(Some(loc), d),
        glow::FLOAT_VEC2 => gl.uniform_2_f32_slice(Some(loc), d),
        glow::FLOAT_VEC3 => gl.uniform_3_f32_slice(Some(loc), d),
        glow::FLOAT_VEC4 => gl.uniform_4_f32_slice(Some(loc), d),
        glow::INT | glow::BOOL => {
            let ints: Vec<i32> = d.iter().map(|x| *x as i32).collect();
            gl.uniform_1_i32_slice(Some(loc), &ints)
        }
        glow::FLOAT_MAT2 => gl.uniform_matrix_2_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT3 => gl.uniform_matrix_3_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT4 => gl.uniform_matrix_4_f32_slice(Some(loc), false, d),
        _ => {}
    }
}

/// Sets a uniform of GL type `gl_type` from float components (truncated to its size).
unsafe fn set_uniform(gl: &glow::Context, loc: &glow::UniformLocation, gl_type: u32, d: &[f32]) {
    let at = |i: usize| d.get(i).copied().unwrap_or(0.0);
    match gl_type {
        glow::FLOAT => gl.uniform_1_f32(Some(loc), at(0)),
        glow::FLOAT_VEC2 => gl.uniform_2_f32(Some(loc), at(0), at(1)),
        glow::FLOAT_VEC3 => gl.uniform_3_f32(Some(loc), at(0), at(1), at(2)),
        glow::FLOAT_VEC4 => gl.uniform_4_f32(Some(loc), at(0), at(1), at(2), at(3)),
        glow::INT | glow::BOOL => gl.uniform_1_i32(Some(loc), at(0) as i32),
        glow::FLOAT_MAT4 if d.len() % 16 == 0 && !d.is_empty() => {
            gl.uniform_matrix_4_f32_slice(Some(loc), false, d)
        }
        glow::FLOAT_MAT3 if d.len() == 9 => gl.uniform_matrix_3_f32_slice(Some(loc), false, d),
        glow::FLOAT_MAT2 if d.len() == 4 => gl.uniform_matrix_2_f32_slice(Some(loc), false, d),
        _ => {}
    }
}
