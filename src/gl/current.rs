//! Which context is current: the one piece of context handling every platform shares.
//! Creating contexts is platform code (`context.rs`, native; a browser host makes its own
//! WebGL2 context and wraps it with [`Gl::new`](super::Gl::new)).

use std::rc::Rc;

use glow::HasContext;

use super::GlError;

/// What the driver says about itself.
#[derive(Debug, Clone)]
pub struct GlInfo {
    pub vendor: String,
    pub renderer: String,
    pub version: String,
    pub glsl_version: String,
}

impl GlInfo {
    /// Asks the current context.
    pub fn query(gl: &glow::Context) -> Self {
        // SAFETY: plain string queries on a current context.
        unsafe {
            GlInfo {
                vendor: gl.get_parameter_string(glow::VENDOR),
                renderer: gl.get_parameter_string(glow::RENDERER),
                version: gl.get_parameter_string(glow::VERSION),
                glsl_version: gl.get_parameter_string(glow::SHADING_LANGUAGE_VERSION),
            }
        }
    }
}

impl std::fmt::Display for GlInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, GLSL {})", self.renderer, self.version, self.glsl_version)
    }
}

/// What a [`Gl`](super::Gl) keeps alive, and how it makes its context current again: a glutin
/// context on the desktop; on the web, where a canvas has one context, nothing to do.
pub trait Owner {
    fn make_current(&self);
}

thread_local! {
    /// The owner of the context last made current on this thread by this module.
    static CURRENT: std::cell::RefCell<Option<std::rc::Weak<dyn Owner>>> = const { std::cell::RefCell::new(None) };
}

pub fn set_current(owner: &Rc<dyn Owner>) {
    CURRENT.with(|c| *c.borrow_mut() = Some(Rc::downgrade(owner)));
}

/// The context current on this thread, while it lives.
pub fn current() -> Option<Rc<dyn Owner>> {
    CURRENT.with(|c| c.borrow().as_ref().and_then(std::rc::Weak::upgrade))
}

/// Whether two owners are the same context.
pub fn same(a: &Rc<dyn Owner>, b: &Rc<dyn Owner>) -> bool {
    std::ptr::addr_eq(Rc::as_ptr(a), Rc::as_ptr(b))
}

/// Drains the GL error queue; used after uploads to turn driver errors into values.
pub fn check_error(gl: &glow::Context, what: &str) -> Result<(), GlError> {
    // SAFETY: glGetError has no preconditions.
    let code = unsafe { gl.get_error() };
    if code == glow::NO_ERROR {
        Ok(())
    } else {
        while unsafe { gl.get_error() } != glow::NO_ERROR {}
        Err(GlError::Resource(format!("{what}: GL error 0x{code:x}")))
    }
}
