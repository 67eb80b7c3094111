//! The texture factory and cache: what each texture source's texels are (the material's
//! maps, bakes, files, cube maps, 3D noise), uploaded once per content and sampling and kept
//! while used.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use image::RgbaImage;

use super::*;
use crate::assets::{bakers, image_io, AssetError, Material};
use crate::effect::{Effect, EffectError, TextureSource};
use crate::gl::texture::TexelData;
use crate::gl::{Gl, Texture};

#[derive(Hash, PartialEq, Eq, Clone)]
pub(super) enum TextureKey {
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
pub(super) type CacheKey = (TextureKey, [u32; 3], [u8; 32]);

/// The most textures the renderer keeps cached.
pub const TEXTURE_CACHE: usize = 64;

/// The cache key of a texture source (the material's maps, a bake with its parameter values,
/// a file); None for what is made per prepare or per frame (program floats, pre-warped maps).
pub(super) fn key_of(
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

/// A cube map from an image ([`image_io::cube_faces`]: a 6:1 strip, or one image on every
/// face).
pub(super) fn cube_map(
    gl: &Gl,
    path: &Path,
    sampler: crate::gl::SamplerState,
) -> Result<Texture, RenderError> {
    let faces = image_io::cube_faces(path)?;
    let side = faces[0].width();
    let raws: Vec<&[u8]> = faces.iter().map(|f| f.as_raw().as_slice()).collect();
    let faces: [&[u8]; 6] = raws.try_into().expect("six faces");
    Texture::cube(gl, side, faces, sampler).map_err(|e| AssetError::file(path, e.to_string()).into())
}

/// `n`³ RGBA8 texels of smooth value noise (trilinear between random lattice values, two
/// octaves), the same every run.
pub(super) fn noise_3d(n: u32) -> Vec<u8> {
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
pub(super) fn file_stamp(path: &Path) -> [u8; 32] {
    let Ok(meta) = std::fs::metadata(path) else { return [0; 32] };
    let modified = meta.modified().ok().and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok());
    let mut hasher = blake3::Hasher::new();
    hasher.update(&meta.len().to_le_bytes());
    hasher.update(&modified.map(|d| d.as_nanos()).unwrap_or(0).to_le_bytes());
    *hasher.finalize().as_bytes()
}

impl Renderer {
    pub(super) fn texture(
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
        if let Some(t) = self.textures.get(&(key.clone(), sampling, revision)) {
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
    pub(super) fn image_of(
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
    pub(super) fn insert_texture(&mut self, key: CacheKey, texture: Rc<Texture>) {
        self.textures.put(key, texture);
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

    /// The material's normal map baked with `depth_scale` (from the bake cache).
    pub(super) fn normal_image(&self, material: &Material, depth_scale: f32) -> RgbaImage {
        let baker = bakers::find("normal").expect("the normal baker exists");
        let params = bakers::resolve_params(baker, &[("depth_scale".to_owned(), depth_scale)])
            .unwrap_or_else(|_| vec![depth_scale]);
        self.bake_cache.bake(baker, &material.height, &params, &bakers::Progress::quiet()).0.into_rgba8()
    }
}
