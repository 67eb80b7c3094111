//! A window on one technique (`relieflab show`): the windowed twin of the offscreen path,
//! drawing with the same `Renderer` through a glutin-winit context. Drag with the left
//! button to orbit, scroll to zoom, Esc to close. `--frames N` closes after N frames and
//! `--screenshot` saves the last one (what CI uses under Xvfb).
//!
//! Hot reload: the technique's manifest and shaders are watched (read every quarter second);
//! a save rebuilds the effect, and one that fails prints its error (file, stage, line) and
//! leaves the last good program drawing (`render::live`). The panel with sliders for the
//! variables is built on this.

use anyhow::{anyhow, Result};
use image::RgbaImage;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::assets::{Material, Mesh};
use crate::effect::Effect;
use crate::files::Output;
use crate::gl::context::Windowed;
use crate::gl::framebuffer::read_default_rgba8;
use crate::render::live::LiveEffect;
use crate::render::{Renderer, Scene, Values};

/// What to show.
pub struct Show {
    pub effect: Effect,
    pub material: Material,
    pub mesh: Mesh,
    pub scene: Scene,
    pub values: Values,
    pub size: u32,
    /// Close after this many frames (0: run until the window is closed).
    pub frames: u32,
    /// Where the last frame goes, checked before the window opens.
    pub screenshot: Option<Output>,
}

struct Live {
    // Field order is drop order: GL objects before the context that owns them.
    effect: LiveEffect,
    renderer: Renderer,
    windowed: Windowed,
}

/// How often the watched files are read.
const WATCH: std::time::Duration = std::time::Duration::from_millis(250);

struct App {
    show: Show,
    live: Option<Live>,
    frames: u32,
    dragging: Option<(f64, f64)>,
    cursor: (f64, f64),
    error: Option<anyhow::Error>,
}

/// Opens the window and runs until it is closed (or `frames` have been drawn).
pub fn run(show: Show) -> Result<()> {
    let event_loop =
        EventLoop::new().map_err(|e| anyhow!("cannot open a window (is there a display?): {e}"))?;
    let mut app = App { show, live: None, frames: 0, dragging: None, cursor: (0.0, 0.0), error: None };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let attributes = Window::default_attributes()
            .with_title(title(&self.show.effect))
            .with_inner_size(PhysicalSize::new(self.show.size, self.show.size));
        let windowed = Windowed::open(event_loop, attributes)?;
        let mut renderer = Renderer::new(windowed.gl.clone());
        let s = &self.show;
        let effect = LiveEffect::open(&mut renderer, &s.effect.dir(), &s.material, &s.mesh, &s.values)?;
        windowed.window.request_redraw();
        self.live = Some(Live { effect, renderer, windowed });
        Ok(())
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let s = &self.show;
        match live.effect.poll(&mut live.renderer, &s.material, &s.mesh, &s.values) {
            Some(Ok(())) => {
                eprintln!("relieflab show: reloaded {}", live.effect.effect.source.display());
                live.windowed.window.set_title(&title(&live.effect.effect));
            }
            Some(Err(message)) => {
                eprintln!("relieflab show: {message}\n(the last good program keeps drawing)");
                let t = format!("{} — error, see the terminal", title(&live.effect.effect));
                live.windowed.window.set_title(&t);
            }
            None => {}
        }
        let size = live.windowed.window.inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        // SAFETY: drawing into the window's own framebuffer.
        unsafe {
            use glow::HasContext;
            live.windowed.gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            live.windowed.gl.viewport(0, 0, w as i32, h as i32);
        }
        let l = &live.effect;
        if let Err(e) = live.renderer.draw(&l.effect, &l.prepared, &s.scene, &s.values, w, h) {
            eprintln!("relieflab show: drawing failed: {e}");
        }
        self.frames += 1;
        let last = s.frames > 0 && self.frames >= s.frames;
        if last {
            if let Some(path) = &s.screenshot {
                let pixels = read_default_rgba8(&live.windowed.gl, w, h);
                let image = RgbaImage::from_raw(w, h, pixels).expect("size matches");
                path.write_png(&image)?;
                println!("wrote {}", path.path().display());
            }
        }
        live.windowed.swap()?;
        if last {
            event_loop.exit();
        } else if s.frames > 0 {
            live.windowed.window.request_redraw();
        }
        Ok(())
    }
}

fn title(effect: &crate::effect::Effect) -> String {
    format!("relieflab — {} (§{})", effect.name, effect.section)
}

impl ApplicationHandler for App {
    /// Wakes every [`WATCH`] to look at the technique's files.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(live) = &self.live {
            if live.effect.changed() {
                live.windowed.window.request_redraw();
            }
        }
        event_loop
            .set_control_flow(winit::event_loop::ControlFlow::WaitUntil(std::time::Instant::now() + WATCH));
    }

    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let camera = &mut self.show.scene.camera;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed
                    && event.logical_key == Key::Named(NamedKey::Escape) =>
            {
                event_loop.exit()
            }
            WindowEvent::Resized(size) => {
                if let Some(live) = &self.live {
                    live.windowed.resize(size.width, size.height);
                    live.windowed.window.request_redraw();
                }
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                self.dragging = (state == ElementState::Pressed).then_some(self.cursor);
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x, position.y);
                if let Some((x0, y0)) = self.dragging {
                    camera.yaw -= (position.x - x0) as f32 * 0.4;
                    camera.pitch = (camera.pitch + (position.y - y0) as f32 * 0.4).clamp(-89.0, 89.0);
                    self.dragging = Some(self.cursor);
                    if let Some(live) = &self.live {
                        live.windowed.window.request_redraw();
                    }
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                camera.distance = (camera.distance * 0.9f32.powf(steps)).clamp(0.5, 50.0);
                if let Some(live) = &self.live {
                    live.windowed.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {}
        }
    }
}
