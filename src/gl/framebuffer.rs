//! Offscreen render targets: an RGBA8 or RGBA32F colour texture plus a depth buffer.

use glow::HasContext;

use super::{texture::flip_rows, Gl, GlError};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorFormat {
    Rgba8,
    Rgba32F,
}

/// A framebuffer object. Deleted on drop.
pub struct Framebuffer {
    gl: Gl,
    raw: glow::Framebuffer,
    pub color: glow::Texture,
    depth: glow::Renderbuffer,
    pub width: u32,
    pub height: u32,
    pub format: ColorFormat,
}

impl Framebuffer {
    pub fn new(gl: &Gl, width: u32, height: u32, format: ColorFormat) -> Result<Framebuffer, GlError> {
        if width == 0 || height == 0 {
            return Err(GlError::Resource(format!("framebuffer size {width}x{height}")));
        }
        // SAFETY: objects created and attached here.
        unsafe {
            let color = gl.create_texture().map_err(GlError::Resource)?;
            specify(gl, color, width, height, format);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MIN_FILTER, glow::NEAREST as i32);
            gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_MAG_FILTER, glow::NEAREST as i32);
            let (raw, depth, status) = attach(gl, color, width, height)?;
            let fb = Framebuffer { gl: gl.clone(), raw, color, depth, width, height, format };
            if status != glow::FRAMEBUFFER_COMPLETE {
                return Err(GlError::Framebuffer(status));
            }
            Ok(fb)
        }
    }

    /// Binds for drawing and sets the viewport to the whole target.
    pub fn bind(&self) {
        // SAFETY: our framebuffer.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.raw));
            self.gl.viewport(0, 0, self.width as i32, self.height as i32);
        }
    }

    /// RGBA8 pixels, top row first (as image files store them).
    pub fn read_rgba8(&self) -> Vec<u8> {
        read_rgba8(&self.gl, Some(self.raw), self.width, self.height)
    }

    /// The RGBA32F value of one pixel, `x` from the left and `y` from the bottom.
    pub fn read_pixel_rgba32f(&self, x: u32, y: u32) -> [f32; 4] {
        let mut bytes = [0u8; 16];
        // SAFETY: a buffer of one RGBA32F pixel.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.raw));
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            self.gl.read_pixels(
                x as i32,
                y as i32,
                1,
                1,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(&mut bytes)),
            );
        }
        std::array::from_fn(|k| {
            f32::from_ne_bytes([bytes[4 * k], bytes[4 * k + 1], bytes[4 * k + 2], bytes[4 * k + 3]])
        })
    }

    /// RGBA32F values, top row first.
    pub fn read_rgba32f(&self) -> Vec<f32> {
        let n = self.width as usize * self.height as usize * 4;
        let mut bytes = vec![0u8; n * 4];
        // SAFETY: buffer sized for the whole target.
        unsafe {
            self.gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.raw));
            self.gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
            self.gl.read_pixels(
                0,
                0,
                self.width as i32,
                self.height as i32,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(&mut bytes)),
            );
        }
        let floats: Vec<f32> =
            bytes.chunks_exact(4).map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]])).collect();
        flip_rows(&floats, self.width as usize * 4)
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        // SAFETY: we own these objects; their context is current in the closure.
        self.gl.with_current(|gl| unsafe {
            gl.delete_framebuffer(self.raw);
            gl.delete_texture(self.color);
            gl.delete_renderbuffer(self.depth);
        });
    }
}

/// RGBA8 pixels of the window's back buffer (framebuffer 0), top row first.
pub fn read_default_rgba8(gl: &Gl, width: u32, height: u32) -> Vec<u8> {
    // SAFETY: selecting the default framebuffer's back buffer for reading.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.read_buffer(glow::BACK);
    }
    read_rgba8(gl, None, width, height)
}

/// RGBA8 pixels of `framebuffer` (None: the default one), top row first.
fn read_rgba8(gl: &Gl, framebuffer: Option<glow::Framebuffer>, width: u32, height: u32) -> Vec<u8> {
    let mut pixels = vec![0u8; width as usize * height as usize * 4];
    // SAFETY: buffer sized for the region read.
    unsafe {
        gl.bind_framebuffer(glow::FRAMEBUFFER, framebuffer);
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
        gl.read_pixels(
            0,
            0,
            width as i32,
            height as i32,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut pixels)),
        );
    }
    flip_rows(&pixels, width as usize * 4)
}

/// Gives the 2D texture `color` (left bound) `width` × `height` texels of `format`,
/// undefined until drawn.
unsafe fn specify(gl: &Gl, color: glow::Texture, width: u32, height: u32, format: ColorFormat) {
    let (internal, ty) = match format {
        ColorFormat::Rgba8 => (glow::RGBA8, glow::UNSIGNED_BYTE),
        ColorFormat::Rgba32F => (glow::RGBA32F, glow::FLOAT),
    };
    gl.bind_texture(glow::TEXTURE_2D, Some(color));
    gl.tex_image_2d(
        glow::TEXTURE_2D,
        0,
        internal as i32,
        width as i32,
        height as i32,
        0,
        glow::RGBA,
        ty,
        glow::PixelUnpackData::Slice(None),
    );
}

/// A framebuffer (left bound) drawing into `color` with a new 24-bit depth and 8-bit
/// stencil buffer of the same size, and its completeness status: what both kinds of target are made of.
unsafe fn attach(
    gl: &Gl,
    color: glow::Texture,
    width: u32,
    height: u32,
) -> Result<(glow::Framebuffer, glow::Renderbuffer, u32), GlError> {
    let depth = gl.create_renderbuffer().map_err(GlError::Resource)?;
    gl.bind_renderbuffer(glow::RENDERBUFFER, Some(depth));
    gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH24_STENCIL8, width as i32, height as i32);
    let raw = gl.create_framebuffer().map_err(GlError::Resource)?;
    gl.bind_framebuffer(glow::FRAMEBUFFER, Some(raw));
    gl.framebuffer_texture_2d(glow::FRAMEBUFFER, glow::COLOR_ATTACHMENT0, glow::TEXTURE_2D, Some(color), 0);
    gl.framebuffer_renderbuffer(
        glow::FRAMEBUFFER,
        glow::DEPTH_STENCIL_ATTACHMENT,
        glow::RENDERBUFFER,
        Some(depth),
    );
    Ok((raw, depth, gl.check_framebuffer_status(glow::FRAMEBUFFER)))
}

/// A render target whose colour is an ordinary [`super::Texture`] (RGBA8, linear filtering,
/// clamped), so later passes sample it like any other texture: RenderMonkey's renderable
/// textures. Deleted on drop (the texture when its last user drops it).
pub struct TextureTarget {
    gl: Gl,
    raw: glow::Framebuffer,
    depth: glow::Renderbuffer,
    pub texture: std::rc::Rc<super::Texture>,
    /// Its size now (a target that follows the frame is resized in place by [`fit`]).
    size: std::cell::Cell<(u32, u32)>,
    float: bool,
    /// For a pass that samples the target it draws into (feedback, ping-pong): a texture
    /// holding the target's contents from before that pass ([`TextureTarget::keep_previous`]).
    pub previous: Option<std::rc::Rc<super::Texture>>,
}

impl TextureTarget {
    /// A `width` × `height` target of RGBA8 texels, or RGBA32F ones when `float`.
    pub fn new(gl: &Gl, width: u32, height: u32, float: bool) -> Result<TextureTarget, GlError> {
        Self::with_history(gl, width, height, float, false)
    }

    /// [`TextureTarget::new`], with a [`TextureTarget::previous`] texture when `history`.
    pub fn with_history(
        gl: &Gl,
        width: u32,
        height: u32,
        float: bool,
        history: bool,
    ) -> Result<TextureTarget, GlError> {
        if width == 0 || height == 0 || width > 8192 || height > 8192 {
            return Err(GlError::Resource(format!("render target size {width}x{height}")));
        }
        let sampler =
            super::SamplerState { filter: super::Filter::Linear, wrap: super::Wrap::Clamp, anisotropy: 1.0 };
        let make = || {
            if float {
                let zeros = vec![0f32; (width * height * 4) as usize];
                super::Texture::new(gl, width, height, super::texture::TexelData::Rgba32F(&zeros), sampler)
            } else {
                let zeros = vec![0u8; (width * height * 4) as usize];
                super::Texture::new(gl, width, height, super::texture::TexelData::Rgba8(&zeros), sampler)
            }
        };
        let texture = make()?;
        let previous = if history { Some(std::rc::Rc::new(make()?)) } else { None };
        // SAFETY: objects created and attached here.
        unsafe {
            let (raw, depth, status) = attach(gl, texture.raw, width, height)?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            let target = TextureTarget {
                gl: gl.clone(),
                raw,
                depth,
                texture: std::rc::Rc::new(texture),
                size: std::cell::Cell::new((width, height)),
                float,
                previous,
            };
            if status != glow::FRAMEBUFFER_COMPLETE {
                return Err(GlError::Framebuffer(status));
            }
            Ok(target)
        }
    }

    pub fn width(&self) -> u32 {
        self.size.get().0
    }

    pub fn height(&self) -> u32 {
        self.size.get().1
    }

    /// Gives the target `width` × `height` texels (contents undefined until drawn), keeping
    /// its texture and framebuffer objects, so that what samples it still does.
    pub fn fit(&self, width: u32, height: u32) {
        let (width, height) = (width.clamp(1, 8192), height.clamp(1, 8192));
        if self.size.get() == (width, height) {
            return;
        }
        let gl = &self.gl;
        // SAFETY: storage of objects this target owns, re-specified at a checked size.
        unsafe {
            let format = if self.float { ColorFormat::Rgba32F } else { ColorFormat::Rgba8 };
            specify(gl, self.texture.raw, width, height, format);
            if let Some(p) = &self.previous {
                specify(gl, p.raw, width, height, format);
            }
            gl.bind_renderbuffer(glow::RENDERBUFFER, Some(self.depth));
            gl.renderbuffer_storage(glow::RENDERBUFFER, glow::DEPTH24_STENCIL8, width as i32, height as i32);
        }
        self.size.set((width, height));
    }

    /// Copies the target's colour into [`TextureTarget::previous`] (when it has one), so a
    /// pass that draws into the target can sample what was there: RenderMonkey let such a
    /// pass read the target's previous contents.
    pub fn keep_previous(&self) {
        let Some(previous) = &self.previous else { return };
        let gl = &self.gl;
        let (width, height) = self.size.get();
        // SAFETY: objects this target owns, the read framebuffer restored after the copy.
        unsafe {
            let before = gl.get_parameter_framebuffer(glow::READ_FRAMEBUFFER_BINDING);
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.raw));
            gl.bind_texture(glow::TEXTURE_2D, Some(previous.raw));
            gl.copy_tex_sub_image_2d(glow::TEXTURE_2D, 0, 0, 0, 0, 0, width as i32, height as i32);
            gl.bind_texture(glow::TEXTURE_2D, None);
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, before);
        }
    }

    /// Runs `draw` with this target bound (viewport its size, scissor off; its colour
    /// cleared to `clear` when given, its depth when `clear_depth`), then binds again the
    /// framebuffer, viewport and scissor test that were.
    pub fn draw_into<T>(&self, clear: Option<[f32; 4]>, clear_depth: bool, draw: impl FnOnce() -> T) -> T {
        let gl = &self.gl;
        let (width, height) = self.size.get();
        // SAFETY: queries and state changes on a current context; restored below.
        unsafe {
            let previous = gl.get_parameter_framebuffer(glow::FRAMEBUFFER_BINDING);
            let mut viewport = [0i32; 4];
            gl.get_parameter_i32_slice(glow::VIEWPORT, &mut viewport);
            let scissor = gl.is_enabled(glow::SCISSOR_TEST);
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.raw));
            gl.viewport(0, 0, width as i32, height as i32);
            gl.disable(glow::SCISSOR_TEST);
            let mut bits = 0;
            if let Some(c) = clear {
                gl.clear_color(c[0], c[1], c[2], c[3]);
                gl.color_mask(true, true, true, true);
                bits |= glow::COLOR_BUFFER_BIT;
            }
            if clear_depth {
                // The stencil goes with the depth: one buffer.
                gl.depth_mask(true);
                gl.stencil_mask(0xff);
                gl.clear_stencil(0);
                bits |= glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT;
            }
            if bits != 0 {
                gl.clear(bits);
            }
            let result = draw();
            gl.bind_framebuffer(glow::FRAMEBUFFER, previous);
            gl.viewport(viewport[0], viewport[1], viewport[2], viewport[3]);
            if scissor {
                gl.enable(glow::SCISSOR_TEST);
            }
            result
        }
    }
}

impl Drop for TextureTarget {
    fn drop(&mut self) {
        // SAFETY: we own these objects; their context is current in the closure.
        self.gl.with_current(|gl| unsafe {
            gl.delete_framebuffer(self.raw);
            gl.delete_renderbuffer(self.depth);
        });
    }
}
