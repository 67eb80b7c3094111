//! Context creation. Headless rendering uses the EGL device platform
//! (`EGL_EXT_platform_device`): no display server, works with Mesa llvmpipe, and prefers a
//! hardware device when one exists. Windowed rendering goes through glutin-winit. Both hand
//! out the same [`Gl`].

use std::num::NonZeroU32;
use std::rc::Rc;
use std::sync::Arc;

use glutin::api::egl;
use glutin::config::{Config, ConfigSurfaceTypes, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, NotCurrentGlContext, PossiblyCurrentContext,
    PossiblyCurrentGlContext, Version,
};
use glutin::display::{GetGlDisplay, GlDisplay};
use glutin::surface::{GlSurface, Surface, SwapInterval, WindowSurface};

use super::current::{GlInfo, Owner};
use super::{Gl, GlError};

/// A surfaceless OpenGL context on an EGL device. Keep it alive while rendering.
pub struct Headless {
    pub gl: Gl,
    pub info: GlInfo,
}

/// A surfaceless EGL context and its display (dropped in that order).
struct HeadlessOwner {
    context: egl::context::PossiblyCurrentContext,
    _display: egl::display::Display,
}

impl Owner for HeadlessOwner {
    fn make_current(&self) {
        if !self.context.is_current() {
            let _ = self.context.make_current_surfaceless();
        }
    }
}

/// A window's surface, its context and the window (dropped in that order).
pub struct WindowOwner {
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    window: winit::window::Window,
}

impl Owner for WindowOwner {
    fn make_current(&self) {
        if !self.context.is_current() {
            let _ = self.context.make_current(&self.surface);
        }
    }
}

/// The attributes both paths ask for: a compatibility profile, OpenGL 2.1 or later, so
/// GLSL 1.10/1.20 and the fixed-function built-ins (`gl_ModelViewMatrix`) are available.
fn context_attributes(
    window: Option<raw_window_handle::RawWindowHandle>,
) -> glutin::context::ContextAttributes {
    ContextAttributesBuilder::new()
        .with_profile(GlProfile::Compatibility)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(2, 1))))
        .build(window)
}

fn load_gl(display: &impl GlDisplay) -> glow::Context {
    // SAFETY: the loader returns entry points of the context current on this thread.
    unsafe { glow::Context::from_loader_function_cstr(|s| display.get_proc_address(s)) }
}

/// Which EGL device a headless context uses: `RELIEFLAB_DEVICE=software|hardware|auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Device {
    /// Mesa's software rasteriser (llvmpipe): what the golden images were made with.
    Software,
    /// A GPU's EGL device; an error when there is none.
    Hardware,
    /// A GPU when there is one, else software (the default).
    Auto,
}

impl Device {
    /// From `RELIEFLAB_DEVICE` (unset: auto).
    pub fn from_env() -> Result<Device, GlError> {
        match std::env::var("RELIEFLAB_DEVICE").as_deref() {
            Err(_) | Ok("") | Ok("auto") => Ok(Device::Auto),
            Ok("software") => Ok(Device::Software),
            Ok("hardware") => Ok(Device::Hardware),
            Ok(other) => Err(GlError::Context(format!(
                "RELIEFLAB_DEVICE={other}: expected software, hardware or auto"
            ))),
        }
    }
}

/// Creates a headless context on the device `RELIEFLAB_DEVICE` asks for.
pub fn headless() -> Result<Headless, GlError> {
    headless_on_device(Device::from_env()?)
}

/// Creates a headless context on the first EGL device of the kind asked for that works
/// (auto: hardware devices first).
pub fn headless_on_device(kind: Device) -> Result<Headless, GlError> {
    headless_with(kind, false)
}

/// A headless OpenGL ES 3.0 context: the browser build's API (WebGL2 is ES 3.0), so that
/// the harness's ES path — shaders translated to GLSL ES 3.00, no polygon mode — runs in
/// `cargo test` on the same rasteriser as the golden images.
pub fn headless_es(kind: Device) -> Result<Headless, GlError> {
    headless_with(kind, true)
}

fn headless_with(kind: Device, es: bool) -> Result<Headless, GlError> {
    let devices: Vec<egl::device::Device> = egl::device::Device::query_devices()
        .map_err(|e| GlError::Context(format!("no EGL devices ({e}); is Mesa's libegl installed?")))?
        .collect();
    let software = |d: &egl::device::Device| d.extensions().contains("EGL_MESA_device_software");
    let mut ordered: Vec<&egl::device::Device> = devices
        .iter()
        .filter(|d| match kind {
            Device::Software => software(d),
            Device::Hardware => !software(d),
            Device::Auto => true,
        })
        .collect();
    if ordered.is_empty() {
        return Err(GlError::Context(format!(
            "no {} EGL device among the {} found (RELIEFLAB_DEVICE={})",
            if kind == Device::Software { "software" } else { "hardware" },
            devices.len(),
            if kind == Device::Software { "software" } else { "hardware" }
        )));
    }
    ordered.sort_by_key(|d| software(d));
    let mut failures = Vec::new();
    for device in ordered {
        match headless_on(device, es) {
            Ok(h) => return Ok(h),
            Err(e) => failures.push(format!("{}: {e}", device.name().unwrap_or("EGL device"))),
        }
    }
    if failures.is_empty() {
        failures.push("no EGL device found".into());
    }
    Err(GlError::Context(failures.join("; ")))
}

fn headless_on(device: &egl::device::Device, es: bool) -> Result<Headless, String> {
    // SAFETY: the device comes from query_devices and outlives this call.
    let display = unsafe { egl::display::Display::with_device(device, None) }.map_err(|e| e.to_string())?;
    let template = ConfigTemplateBuilder::new().with_surface_type(ConfigSurfaceTypes::empty());
    let template = if es { template.with_api(glutin::config::Api::GLES3) } else { template }.build();
    // SAFETY: the template is valid; configs are plain values.
    let config = unsafe { display.find_configs(template) }
        .map_err(|e| e.to_string())?
        .next()
        .ok_or("no surfaceless EGL config")?;
    // SAFETY: config belongs to display.
    let attributes = match es {
        true => ContextAttributesBuilder::new()
            .with_context_api(ContextApi::Gles(Some(Version::new(3, 0))))
            .build(None),
        false => context_attributes(None),
    };
    let context = unsafe { display.create_context(&config, &attributes) }
        .map_err(|e| e.to_string())?
        .make_current_surfaceless()
        .map_err(|e| e.to_string())?;
    let gl = load_gl(&display);
    let info = GlInfo::query(&gl);
    let owner: Rc<dyn Owner> = Rc::new(HeadlessOwner { context, _display: display });
    Ok(Headless { gl: Gl::new(Arc::new(gl), owner), info })
}

/// A window with a current context on its surface.
pub struct Windowed {
    pub gl: Gl,
    pub info: GlInfo,
    parts: Rc<WindowOwner>,
}

impl Windowed {
    /// Opens a window with a depth buffer and a current OpenGL context.
    pub fn open(
        event_loop: &winit::event_loop::ActiveEventLoop,
        attributes: winit::window::WindowAttributes,
    ) -> Result<Windowed, GlError> {
        use glutin_winit::GlWindow;
        use raw_window_handle::HasWindowHandle;
        let template = ConfigTemplateBuilder::new().with_alpha_size(8).with_depth_size(24);
        let (window, config) = glutin_winit::DisplayBuilder::new()
            .with_window_attributes(Some(attributes))
            .build(event_loop, template, pick_config)
            .map_err(|e| GlError::Context(e.to_string()))?;
        let window = window.ok_or_else(|| GlError::Context("no window was created".into()))?;
        let raw = window.window_handle().map_err(|e| GlError::Context(e.to_string()))?.as_raw();
        let display = config.display();
        // SAFETY: config and window belong to display.
        let context = unsafe { display.create_context(&config, &context_attributes(Some(raw))) }
            .map_err(|e| GlError::Context(e.to_string()))?;
        let surface_attributes = window
            .build_surface_attributes(Default::default())
            .map_err(|e| GlError::Context(e.to_string()))?;
        // SAFETY: as above.
        let surface = unsafe { display.create_window_surface(&config, &surface_attributes) }
            .map_err(|e| GlError::Context(e.to_string()))?;
        let context = context.make_current(&surface).map_err(|e| GlError::Context(e.to_string()))?;
        // Vsync is a wish, not a requirement (Xvfb has none).
        let _ = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN));
        let gl = load_gl(&display);
        let info = GlInfo::query(&gl);
        let parts = Rc::new(WindowOwner { surface, context, window });
        let owner: Rc<dyn Owner> = parts.clone();
        Ok(Windowed { gl: Gl::new(Arc::new(gl), owner), info, parts })
    }

    pub fn window(&self) -> &winit::window::Window {
        &self.parts.window
    }

    pub fn resize(&self, width: u32, height: u32) {
        if let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) {
            self.parts.surface.resize(&self.parts.context, w, h);
        }
    }

    pub fn swap(&self) -> Result<(), GlError> {
        self.parts.surface.swap_buffers(&self.parts.context).map_err(|e| GlError::Context(e.to_string()))
    }
}

/// No multisampling: the window shows exactly what offscreen rendering (and the golden
/// images) show.
/// The config with a stencil buffer (RenderMonkey's stencil states) and the fewest
/// samples; one without a stencil buffer when none has one.
fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
    let rank = |c: &Config| (c.stencil_size() == 0, c.num_samples());
    configs.reduce(|a, b| if rank(&b) < rank(&a) { b } else { a }).expect("glutin offers at least one config")
}
