//! 2D textures with the sampler state a manifest asks for.

use glow::HasContext;
use serde::{Deserialize, Serialize};

use super::{current::check_error, Gl, GlError};

/// Minification/magnification filter. `Trilinear` builds mipmaps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Filter {
    Nearest,
    Linear,
    #[default]
    Trilinear,
}

/// Texture-coordinate wrap mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Wrap {
    #[default]
    Repeat,
    Clamp,
    Mirror,
}

/// How a sampler reads a texture.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct SamplerState {
    pub filter: Filter,
    pub wrap: Wrap,
    /// Maximum anisotropy (1 = off).
    pub anisotropy: f32,
}

impl Default for SamplerState {
    fn default() -> Self {
        SamplerState { filter: Filter::Trilinear, wrap: Wrap::Repeat, anisotropy: 1.0 }
    }
}

/// Texel layout of an upload.
#[derive(Debug, Clone, Copy)]
pub enum TexelData<'a> {
    Rgba8(&'a [u8]),
    Rgba32F(&'a [f32]),
}

/// A 2D texture, a cube map or a 3D texture. Deleted on drop.
pub struct Texture {
    gl: Gl,
    pub raw: glow::Texture,
    pub width: u32,
    pub height: u32,
    /// Whether the texels are RGBA32F (else RGBA8).
    float: bool,
    sampler: SamplerState,
    /// GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP or GL_TEXTURE_3D.
    target: u32,
}

impl Texture {
    /// Uploads `data`, given top row first as images store it; the rows are flipped so that
    /// texture coordinate v = 0 is the image's bottom row (the OBJ/OpenGL convention).
    pub fn new(
        gl: &Gl,
        width: u32,
        height: u32,
        data: TexelData<'_>,
        sampler: SamplerState,
    ) -> Result<Texture, GlError> {
        let row_floats = width as usize * 4;
        let expected = row_floats * height as usize;
        let len = match data {
            TexelData::Rgba8(d) => d.len(),
            TexelData::Rgba32F(d) => d.len(),
        };
        if len != expected || width == 0 || height == 0 {
            return Err(GlError::Resource(format!(
                "texture {width}x{height} needs {expected} values, got {len}"
            )));
        }
        // SAFETY: uploads sized exactly as checked above.
        unsafe {
            let raw = gl.create_texture().map_err(GlError::Resource)?;
            gl.bind_texture(glow::TEXTURE_2D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            match data {
                TexelData::Rgba8(d) => {
                    let flipped = flip_rows(d, row_floats);
                    gl.tex_image_2d(
                        glow::TEXTURE_2D,
                        0,
                        glow::RGBA8 as i32,
                        width as i32,
                        height as i32,
                        0,
                        glow::RGBA,
                        glow::UNSIGNED_BYTE,
                        glow::PixelUnpackData::Slice(Some(&flipped)),
                    );
                }
                TexelData::Rgba32F(d) => {
                    let flipped = flip_rows(d, row_floats);
                    let bytes: Vec<u8> = flipped.iter().flat_map(|f| f.to_ne_bytes()).collect();
                    gl.tex_image_2d(
                        glow::TEXTURE_2D,
                        0,
                        glow::RGBA32F as i32,
                        width as i32,
                        height as i32,
                        0,
                        glow::RGBA,
                        glow::FLOAT,
                        glow::PixelUnpackData::Slice(Some(&bytes)),
                    );
                }
            }
            let float = matches!(data, TexelData::Rgba32F(_));
            Texture::finish(gl, raw, (width, height), float, sampler, glow::TEXTURE_2D, "texture upload")
        }
    }

    /// The texture object `raw`, just uploaded: its sampler state applied (mipmaps built for
    /// trilinear filtering) and the upload checked for GL errors.
    fn finish(
        gl: &Gl,
        raw: glow::Texture,
        (width, height): (u32, u32),
        float: bool,
        sampler: SamplerState,
        target: u32,
        what: &str,
    ) -> Result<Texture, GlError> {
        let texture = Texture { gl: gl.clone(), raw, width, height, float, sampler, target };
        texture.apply(sampler);
        check_error(gl, what)?;
        Ok(texture)
    }

    /// A cube map of six `size` × `size` RGBA8 faces (+X, −X, +Y, −Y, +Z, −Z; each top row
    /// first, as GL's cube-map convention has them).
    pub fn cube(gl: &Gl, size: u32, faces: [&[u8]; 6], sampler: SamplerState) -> Result<Texture, GlError> {
        let expected = (size * size * 4) as usize;
        if size == 0 || faces.iter().any(|f| f.len() != expected) {
            return Err(GlError::Resource(format!("a {size}² cube map needs six faces of {expected} bytes")));
        }
        // SAFETY: uploads sized exactly as checked above.
        unsafe {
            let raw = gl.create_texture().map_err(GlError::Resource)?;
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            for (k, face) in faces.iter().enumerate() {
                gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + k as u32,
                    0,
                    glow::RGBA8 as i32,
                    size as i32,
                    size as i32,
                    0,
                    glow::RGBA,
                    glow::UNSIGNED_BYTE,
                    glow::PixelUnpackData::Slice(Some(face)),
                );
            }
            Texture::finish(gl, raw, (size, size), false, sampler, glow::TEXTURE_CUBE_MAP, "cube map upload")
        }
    }

    /// A `size`³ RGBA8 3D texture (`texels` slice after slice, row after row).
    pub fn volume(gl: &Gl, size: u32, texels: &[u8], sampler: SamplerState) -> Result<Texture, GlError> {
        let expected = (size * size * size * 4) as usize;
        if size == 0 || texels.len() != expected {
            return Err(GlError::Resource(format!(
                "a {size}³ texture needs {expected} bytes, got {}",
                texels.len()
            )));
        }
        // SAFETY: the upload is sized exactly as checked above.
        unsafe {
            let raw = gl.create_texture().map_err(GlError::Resource)?;
            gl.bind_texture(glow::TEXTURE_3D, Some(raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            gl.tex_image_3d(
                glow::TEXTURE_3D,
                0,
                glow::RGBA8 as i32,
                size as i32,
                size as i32,
                size as i32,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(texels)),
            );
            Texture::finish(gl, raw, (size, size), false, sampler, glow::TEXTURE_3D, "3D texture upload")
        }
    }

    /// Replaces every texel in place (same size and format; top row first, as [`Texture::new`]
    /// takes them) and rebuilds the mipmaps a trilinear texture needs: for maps that change
    /// every frame without a new texture object.
    pub fn update(&self, data: TexelData<'_>) -> Result<(), GlError> {
        let row = self.width as usize * 4;
        let (len, float) = match data {
            TexelData::Rgba8(d) => (d.len(), false),
            TexelData::Rgba32F(d) => (d.len(), true),
        };
        if len != row * self.height as usize || float != self.float {
            return Err(GlError::Resource(format!(
                "updating a {}x{} {} texture needs {} {} values, got {len} {}",
                self.width,
                self.height,
                if self.float { "RGBA32F" } else { "RGBA8" },
                row * self.height as usize,
                if self.float { "float" } else { "byte" },
                if float { "float" } else { "byte" }
            )));
        }
        if self.target != glow::TEXTURE_2D {
            return Err(GlError::Resource("only 2D textures are updated in place".into()));
        }
        let gl = &self.gl;
        // SAFETY: our texture; the upload is sized exactly as checked above.
        unsafe {
            gl.bind_texture(glow::TEXTURE_2D, Some(self.raw));
            gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 1);
            let (w, h) = (self.width as i32, self.height as i32);
            match data {
                TexelData::Rgba8(d) => {
                    let flipped = flip_rows(d, row);
                    let pixels = glow::PixelUnpackData::Slice(Some(&flipped));
                    gl.tex_sub_image_2d(
                        glow::TEXTURE_2D,
                        0,
                        0,
                        0,
                        w,
                        h,
                        glow::RGBA,
                        glow::UNSIGNED_BYTE,
                        pixels,
                    );
                }
                TexelData::Rgba32F(d) => {
                    let flipped = flip_rows(d, row);
                    let bytes: Vec<u8> = flipped.iter().flat_map(|f| f.to_ne_bytes()).collect();
                    let pixels = glow::PixelUnpackData::Slice(Some(&bytes));
                    gl.tex_sub_image_2d(glow::TEXTURE_2D, 0, 0, 0, w, h, glow::RGBA, glow::FLOAT, pixels);
                }
            }
            if self.sampler.filter == Filter::Trilinear {
                gl.generate_mipmap(glow::TEXTURE_2D);
            }
        }
        check_error(gl, "texture update")
    }

    /// Sets filter, wrap and anisotropy; builds mipmaps for trilinear filtering.
    fn apply(&self, sampler: SamplerState) {
        let gl = &self.gl;
        let (min, mag) = match sampler.filter {
            Filter::Nearest => (glow::NEAREST, glow::NEAREST),
            Filter::Linear => (glow::LINEAR, glow::LINEAR),
            Filter::Trilinear => (glow::LINEAR_MIPMAP_LINEAR, glow::LINEAR),
        };
        let wrap = match sampler.wrap {
            Wrap::Repeat => glow::REPEAT,
            Wrap::Clamp => glow::CLAMP_TO_EDGE,
            Wrap::Mirror => glow::MIRRORED_REPEAT,
        };
        // SAFETY: our texture, bound here.
        let t = self.target;
        // A cube map's faces meet at clamped edges.
        let wrap = if t == glow::TEXTURE_CUBE_MAP { glow::CLAMP_TO_EDGE } else { wrap };
        unsafe {
            gl.bind_texture(t, Some(self.raw));
            if sampler.filter == Filter::Trilinear {
                gl.generate_mipmap(t);
            }
            gl.tex_parameter_i32(t, glow::TEXTURE_MIN_FILTER, min as i32);
            gl.tex_parameter_i32(t, glow::TEXTURE_MAG_FILTER, mag as i32);
            gl.tex_parameter_i32(t, glow::TEXTURE_WRAP_S, wrap as i32);
            gl.tex_parameter_i32(t, glow::TEXTURE_WRAP_T, wrap as i32);
            if t != glow::TEXTURE_2D {
                gl.tex_parameter_i32(t, glow::TEXTURE_WRAP_R, wrap as i32);
            }
            if sampler.anisotropy > 1.0
                && gl.supported_extensions().contains("GL_EXT_texture_filter_anisotropic")
            {
                gl.tex_parameter_f32(t, glow::TEXTURE_MAX_ANISOTROPY_EXT, sampler.anisotropy);
            }
        }
    }

    /// Binds to texture unit `unit`.
    pub fn bind(&self, unit: u32) {
        // SAFETY: our texture.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0 + unit);
            self.gl.bind_texture(self.target, Some(self.raw));
        }
    }
}

impl Drop for Texture {
    fn drop(&mut self) {
        // SAFETY: we own the texture; its context is current in the closure.
        self.gl.with_current(|gl| unsafe { gl.delete_texture(self.raw) });
    }
}

/// The largest texture edge the driver takes (`GL_MAX_TEXTURE_SIZE`).
pub fn max_size(gl: &glow::Context) -> u32 {
    // SAFETY: a plain query on a current context.
    unsafe { gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE).max(64) as u32 }
}

/// Reverses the order of rows of `row_len` values.
pub fn flip_rows<T: Copy>(data: &[T], row_len: usize) -> Vec<T> {
    data.chunks_exact(row_len).rev().flatten().copied().collect()
}
