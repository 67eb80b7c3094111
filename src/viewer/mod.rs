//! The interactive workspace (`relieflab show`): the windowed twin of the offscreen path,
//! drawing with the same `Renderer` through a glutin-winit context, with an egui panel
//! (egui_glow) — RenderMonkey's preview and artist editor:
//! - the techniques in the thesis's order, material and model pickers;
//! - each editable variable as a slider, checkbox or colour picker with its range and doc
//!   (hover), "reset to defaults"; predefined variables listed with the live camera and light;
//! - an error pane: the technique's manifest and shaders are watched (notify); a save
//!   rebuilds the effect, one that fails shows its error (file, stage, line) and leaves the
//!   last good program drawing (`render::live`); the panel's values survive; a material's
//!   files are watched too, and a changed texture is loaded and uploaded again;
//! - debug views from the output modes: the step-count heat map, the hit depth, the shading
//!   normals, the shadow mask (`--debug MODE`);
//! - side by side: A | B with one camera and light — two techniques, or one with two
//!   parameter sets — and their FLIP difference map with its mean and 99th percentile;
//! - the frame time; F12 writes a screenshot (`screenshot-<n>.png`).
//!
//! Drag with the left button to orbit, with Shift to move the light (drawn as a marker);
//! scroll to zoom; keys 1–4 are the views at 0°, 45°, 70° and 80°; Esc closes.
//! `--frames N` closes after N frames and `--screenshot` saves the last one — the 3D view
//! alone, read before the panel is painted, so it matches an offscreen render (CI, Xvfb).
//! `--script FILE` replays a session ([`script`]).

mod app;
mod draw;
mod inspect;
mod panel;
pub mod script;

use app::*;
use inspect::*;
use panel::*;

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Result};
use glam::Vec3;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::WindowId;

use crate::assets::{Material, Mesh};
use crate::effect::{catalog, Effect};
use crate::files::{Output, Wake, Watch};
use crate::gl::context::Windowed;
use crate::render::live::LiveEffect;
use crate::render::{OutputMode, Renderer, Scene, Values, View};
use crate::workspace::{menu, variable, Menu};
use script::Step;

/// What to show.
/// The most pictures the window shows side by side (A, B, C, D).
pub const MAX_PANELS: usize = 4;

pub struct Show {
    pub effect: Effect,
    pub material: Material,
    pub mesh: Mesh,
    pub scene: Scene,
    pub values: Values,
    /// The window's inner size: `--size N` gives N × N; else 1280 × 720, or the screen's
    /// size when smaller.
    pub size: Option<u32>,
    /// Close after this many frames (0: run until the window is closed).
    pub frames: u32,
    /// Where the last frame's 3D view goes, checked before the window opens.
    pub screenshot: Option<Output>,
    /// Where the last frame's whole window (panel included) goes.
    pub window_screenshot: Option<Output>,
    /// Start side by side with these technique folders as B, C and D (at most three:
    /// two panels share the view's width, three or four a 2 × 2 grid).
    pub split: Vec<PathBuf>,
    /// What the 3D view shows: the picture or a debug view.
    pub debug: OutputMode,
    /// Commands to run, one per frame at most; the window closes after the last.
    pub script: Option<Vec<Step>>,
    /// Whether the clock (Time0_X) runs: false keeps `scene.time` as given.
    pub clock: bool,
    /// Whether `--distance` was given (the framing then keeps it).
    pub distance_given: bool,
}

struct Live {
    // Field order is drop order: GL objects before the context that owns them.
    effect: LiveEffect,
    /// The side-by-side view's other pictures, B, C and D (same camera and light).
    others: Vec<LiveEffect>,
    /// notify's watch on the material's color.png and height.png.
    material_watch: Watch,
    egui: egui_glow::EguiGlow,
    renderer: Renderer,
    windowed: Windowed,
}

impl Drop for Live {
    fn drop(&mut self) {
        self.egui.destroy();
    }
}

/// How often the files are read where notify cannot watch them.
const POLL: Duration = Duration::from_millis(250);

/// Opens the window and runs until it is closed (or `frames` have been drawn).
pub fn run(show: Show) -> Result<()> {
    let event_loop =
        EventLoop::new().map_err(|e| anyhow!("cannot open a window (is there a display?): {e}"))?;
    let menu = menu();
    let proxy = Mutex::new(event_loop.create_proxy());
    let wake: Wake = Arc::new(move || {
        if let Ok(p) = proxy.lock() {
            let _ = p.send_event(());
        }
    });
    let mut show = show;
    // A script, even one without a command (empty, comments only), closes the window when
    // it has run.
    let scripted = show.script.is_some();
    let script: VecDeque<Step> = show.script.take().map(VecDeque::from).unwrap_or_default();
    let mut app = App {
        mode: show.debug,
        script: Scripting { scripted, steps: script, ..Scripting::default() },
        fitted: None,
        debug_pictures: Vec::new(),
        wake,
        reloads: 0,
        show,
        live: None,
        menu,
        error: None,
        status: String::new(),
        screenshots: 0,
        requests: Requests::default(),
        view_rect: None,
        inspecting: Inspecting::default(),
        cells: Vec::new(),
        pointer: Pointer {
            pressed_at: None,
            dragging: None,
            cursor: (0.0, 0.0),
            modifiers: ModifiersState::empty(),
            buttons: [false; 3],
        },
        timing: Timing { frames: 0, last_frame: None, frame_ms: 0.0, started: Instant::now() },
        split: Split::default(),
    };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The techniques sorted by thesis section, the built-in materials and models.
/// A technique's folder by name or path, as `--technique` takes it.
fn technique_dir(name: &str) -> Result<PathBuf, String> {
    let glsl = crate::effect::catalog::glsl_dir().map_err(|e| e.to_string())?;
    // A workspace is opened by its argument, so that editing it imports it again.
    catalog::find(&glsl, name)
        .map(|e| e.origin.clone().map(PathBuf::from).unwrap_or_else(|| e.dir()))
        .map_err(|e| e.to_string())
}

fn title(effect: &Effect) -> String {
    format!("relieflab — {} (§{})", effect.name, effect.section)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_none() {
            if let Err(e) = self.start(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    /// notify wakes the loop when a followed file changes; where it cannot watch, the
    /// loop wakes every [`POLL`] to read the files.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(live) = &self.live else { return };
        if live.effect.changed() || live.others.iter().any(|o| o.changed()) || live.material_watch.dirty() {
            live.windowed.window().request_redraw();
        }
        let polling = live.effect.watch_error().is_some() || !live.material_watch.is_watching();
        event_loop.set_control_flow(if polling {
            ControlFlow::WaitUntil(Instant::now() + POLL)
        } else {
            ControlFlow::Wait
        });
    }

    /// A followed file changed (sent from notify's thread).
    fn user_event(&mut self, _event_loop: &ActiveEventLoop, _event: ()) {
        self.redraw_soon();
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        // The panel first: what it takes (a click on a slider) does not orbit the camera.
        if let Some(live) = &mut self.live {
            let response = live.egui.on_window_event(live.windowed.window(), &event);
            if response.repaint {
                live.windowed.window().request_redraw();
            }
            if response.consumed {
                return;
            }
        }
        let camera = &mut self.show.scene.camera;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::ModifiersChanged(m) => self.pointer.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                match event.logical_key.as_ref() {
                    Key::Named(NamedKey::Escape) => event_loop.exit(),
                    Key::Named(NamedKey::F12) => self.requests.screenshot = true,
                    Key::Character(c) => {
                        // The four views of `--view` and the script, framed for the 3D
                        // view's shape.
                        if let Some(v) = View::of_key(c) {
                            let aspect = self.view_aspect();
                            self.show.scene.camera = v.framing_at(&self.show.mesh, aspect);
                        }
                    }
                    _ => {}
                }
                self.redraw_soon();
            }
            WindowEvent::Resized(size) => {
                if let Some(live) = &self.live {
                    live.windowed.resize(size.width, size.height);
                }
                self.redraw_soon();
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pressed = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => {
                        self.pointer.buttons[0] = pressed;
                        self.pointer.dragging = pressed.then_some(self.pointer.cursor);
                        // A click (press and release in one place) picks the inspector's
                        // pixel; a drag orbits.
                        if pressed {
                            self.pointer.pressed_at = Some(self.pointer.cursor);
                        } else if let Some((x0, y0)) = self.pointer.pressed_at.take() {
                            let (x, y) = self.pointer.cursor;
                            if (x - x0).abs() < 4.0 && (y - y0).abs() < 4.0 {
                                self.pick((x, y));
                            }
                        }
                    }
                    MouseButton::Middle => self.pointer.buttons[1] = pressed,
                    MouseButton::Right => self.pointer.buttons[2] = pressed,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.pointer.cursor = (position.x, position.y);
                if let Some((x0, y0)) = self.pointer.dragging {
                    let (dx, dy) = ((position.x - x0) as f32, (position.y - y0) as f32);
                    if self.pointer.modifiers.shift_key() {
                        // The light turns about the vertical axis and rises or sinks.
                        let l = self.show.scene.light;
                        let turned = glam::Quat::from_rotation_z(-dx * 0.01) * l;
                        self.show.scene.light =
                            Vec3::new(turned.x, turned.y, (turned.z - dy * 0.02).max(0.05));
                    } else {
                        camera.yaw -= dx * 0.4;
                        camera.pitch = (camera.pitch + dy * 0.4).clamp(-89.0, 89.0);
                    }
                    self.pointer.dragging = Some(self.pointer.cursor);
                    self.redraw_soon();
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                camera.distance = (camera.distance * 0.9f32.powf(steps)).clamp(0.3, 50.0);
                self.redraw_soon();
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
