//! Thin RAII wrappers over glow: contexts (headless EGL device or a winit window),
//! programs with file/stage/line errors, textures, vertex buffers and framebuffers.
//!
//! Everything here knows only OpenGL; nothing knows about techniques or materials.

pub mod buffer;
#[cfg(feature = "native")]
pub mod context;
pub mod current;
pub mod es3;
pub mod framebuffer;
pub mod glsl;
pub mod legacy;
pub mod program;
pub mod stage;
pub mod texture;

pub use buffer::GpuMesh;

/// The names the harness declares in shaders for itself (the probe's index and sample):
/// no manifest feeds them.
pub const HARNESS_PREFIX: &str = "relieflab_";
#[cfg(feature = "native")]
pub use context::{headless, headless_es, headless_on_device, Device, Headless, Windowed};
pub use current::{GlInfo, Owner};
pub use framebuffer::{ColorFormat, Framebuffer};
pub use program::{Program, ShaderError, ShaderSource};
pub use stage::Stage;
pub use texture::{Filter, SamplerState, Texture, Wrap};

/// The one OpenGL handle every wrapper shares. Resources keep a clone so that `Drop` can
/// delete them, and the clone keeps the context itself alive (the glutin context, its
/// display, a window's surface): a resource that outlives the `Headless` or `Windowed` it
/// came from still deletes into a live context. A thread may hold several contexts (tests
/// do): every `Drop` here runs [`Gl::with_current`], which makes the object's context
/// current for the delete and the one current before it current again.
#[derive(Clone)]
pub struct Gl {
    glow: std::sync::Arc<glow::Context>,
    owner: std::rc::Rc<dyn Owner>,
}

impl Gl {
    /// Wraps a glow context and what keeps it alive (made current as [`Owner`] says).
    pub fn new(glow: std::sync::Arc<glow::Context>, owner: std::rc::Rc<dyn Owner>) -> Gl {
        current::set_current(&owner);
        Gl { glow, owner }
    }

    /// The glow handle itself, for libraries that take one (egui_glow).
    pub fn glow(&self) -> std::sync::Arc<glow::Context> {
        self.glow.clone()
    }

    /// Makes this handle's context current on this thread, if it is not.
    pub fn make_current(&self) {
        self.owner.make_current();
        current::set_current(&self.owner);
    }

    /// Runs `f` with this handle's context current, then makes current again the context
    /// that was (a delete from a `Drop` must not leave another context current).
    pub fn with_current(&self, f: impl FnOnce(&glow::Context)) {
        let previous = current::current();
        let same = previous.as_ref().is_some_and(|p| current::same(p, &self.owner));
        if !same {
            self.owner.make_current();
        }
        f(&self.glow);
        if let (false, Some(p)) = (same, previous) {
            p.make_current();
        }
    }
}

impl std::ops::Deref for Gl {
    type Target = glow::Context;
    fn deref(&self) -> &glow::Context {
        &self.glow
    }
}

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
