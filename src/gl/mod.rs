//! Thin RAII wrappers over glow: contexts (headless EGL device or a winit window),
//! programs with file/stage/line errors, textures, vertex buffers and framebuffers.
//!
//! Everything here knows only OpenGL; nothing knows about techniques or materials.

pub mod buffer;
pub mod context;
pub mod framebuffer;
pub mod program;
pub mod texture;

pub use buffer::GpuMesh;
pub use context::{headless, headless_on_device, Device, Headless, Windowed};
pub use framebuffer::{ColorFormat, Framebuffer};
pub use program::{Program, ShaderError, ShaderSource, Stage};
pub use texture::{Filter, SamplerState, Texture, Wrap};

/// The one OpenGL handle every wrapper shares. Resources keep a clone so that `Drop`
/// can delete them. An `Arc` because egui_glow's painter takes one.
pub type Gl = std::sync::Arc<glow::Context>;

/// Errors of the GL layer that are not shader errors.
#[derive(Debug, thiserror::Error)]
pub enum GlError {
    #[error("could not create an OpenGL context: {0}")]
    Context(String),
    #[error("OpenGL resource error: {0}")]
    Resource(String),
    #[error("framebuffer incomplete (status 0x{0:x})")]
    Framebuffer(u32),
}
