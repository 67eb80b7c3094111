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

pub mod script;

use std::collections::VecDeque;
use std::io::Write;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Result};
use glam::Vec3;
use image::RgbaImage;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};

use crate::assets::{self, Material, Mesh};
use crate::effect::{catalog, Effect, Value, ValueType, VariableKind};
use crate::files::{Format, Output, Wake, Watch};
use crate::gl::context::Windowed;
use crate::gl::framebuffer::read_default_rgba8;
use crate::render::live::LiveEffect;
use crate::render::{OutputMode, Renderer, Scene, Values, View};
use script::{Command, Step, WaitFor};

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
    /// Where the last frame's 3D view goes, checked before the window opens.
    pub screenshot: Option<Output>,
    /// Where the last frame's whole window (panel included) goes.
    pub window_screenshot: Option<Output>,
    /// Start in split view with this technique folder as B.
    pub split: Option<PathBuf>,
    /// What the 3D view shows: the picture or a debug view.
    pub debug: OutputMode,
    /// Commands to run, one per frame at most; the window closes after the last.
    pub script: Option<Vec<Step>>,
    /// Whether the clock (Time0_X) runs: false keeps `scene.time` as given.
    pub clock: bool,
}

struct Live {
    // Field order is drop order: GL objects before the context that owns them.
    effect: LiveEffect,
    /// The split view's second picture (same camera and light).
    other: Option<LiveEffect>,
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

/// What the panel offers: the catalog in the thesis's order, the built-in media.
struct Menu {
    /// (label, technique folder).
    techniques: Vec<(String, PathBuf)>,
    materials: Vec<String>,
    models: Vec<String>,
}

/// What the panel asked for this frame, applied after it is drawn.
#[derive(Default)]
struct Requests {
    technique: Option<PathBuf>,
    /// Split view: turn on (with B's technique) or off.
    split: Option<Option<PathBuf>>,
    other_values: bool,
    material: Option<String>,
    model: Option<String>,
    values: bool,
    screenshot: bool,
    /// Another output mode for the 3D view.
    mode: Option<OutputMode>,
    /// The material's files changed on disk and it was loaded again.
    material_reloaded: bool,
}

struct App {
    show: Show,
    live: Option<Live>,
    menu: Menu,
    frames: u32,
    dragging: Option<(f64, f64)>,
    cursor: (f64, f64),
    modifiers: ModifiersState,
    error: Option<anyhow::Error>,
    /// A message for the status line (a reload, a screenshot, a failed switch).
    status: String,
    last_frame: Option<Instant>,
    /// The left, middle and right mouse buttons held (RenderMonkey's mouse variables).
    buttons: [bool; 3],
    frame_ms: f32,
    screenshots: u32,
    requests: Requests,
    /// The 3D view's rectangle in window pixels (x, y from the bottom, width, height): what
    /// the panels left free last frame.
    view_rect: Option<(u32, u32, u32, u32)>,
    /// B's variables in the split view.
    other_values: Values,
    /// Show the FLIP difference of A and B, and its last result.
    difference: bool,
    flip: Option<(crate::golden::FlipStats, egui::TextureHandle)>,
    /// What the 3D view shows.
    mode: OutputMode,
    /// The debug pictures of this frame (float modes), painted by egui in the view.
    debug_pictures: Vec<(egui::Rect, egui::TextureHandle)>,
    /// Wakes the event loop from notify's thread.
    wake: Wake,
    /// The script's commands still to run, and whether there was a script.
    script: VecDeque<Step>,
    scripted: bool,
    /// Frames drawn for the script's current `frames` command.
    script_frames: u32,
    /// When the current `wait` began.
    wait_started: Option<Instant>,
    /// A screenshot the script asked for: taken this frame, then the command is done.
    script_shot: Option<(Output, bool)>,
    /// Successful reloads of A, and their count when the last script command finished.
    reloads: u32,
    reload_mark: u32,
    /// When the clock started (it gives `scene.time` while it runs).
    started: Instant,
}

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
    let script: VecDeque<Step> = show.script.take().map(VecDeque::from).unwrap_or_default();
    let mut app = App {
        mode: show.debug,
        scripted: !script.is_empty(),
        script,
        debug_pictures: Vec::new(),
        wake,
        script_frames: 0,
        wait_started: None,
        script_shot: None,
        reloads: 0,
        reload_mark: 0,
        started: Instant::now(),
        show,
        live: None,
        menu,
        frames: 0,
        dragging: None,
        cursor: (0.0, 0.0),
        modifiers: ModifiersState::empty(),
        error: None,
        status: String::new(),
        last_frame: None,
        buttons: [false; 3],
        frame_ms: 0.0,
        screenshots: 0,
        requests: Requests::default(),
        view_rect: None,
        other_values: Values::new(),
        difference: false,
        flip: None,
    };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The techniques sorted by thesis section, the built-in materials and models.
fn menu() -> Menu {
    let mut techniques = Vec::new();
    if let Ok(glsl) = crate::offscreen::glsl_dir() {
        if let Ok(catalog) = catalog::catalog(&glsl) {
            let mut effects = catalog.effects;
            let key = |e: &Effect| -> Vec<u32> {
                e.section.split(['.', '–', '-']).filter_map(|p| p.trim().parse().ok()).collect()
            };
            effects.sort_by_key(key);
            techniques = effects.iter().map(|e| (format!("§{} {}", e.section, e.name), e.dir())).collect();
        }
    }
    Menu {
        techniques,
        materials: assets::material::builtin_names(),
        models: assets::shapes::BUILTIN.iter().map(|s| s.to_string()).collect(),
    }
}

/// A technique's folder by name or path, as `--technique` takes it.
fn technique_dir(name: &str) -> Result<PathBuf, String> {
    let glsl = crate::offscreen::glsl_dir().map_err(|e| e.to_string())?;
    // A workspace is opened by its argument, so that editing it imports it again.
    catalog::find(&glsl, name)
        .map(|e| e.origin.clone().map(PathBuf::from).unwrap_or_else(|| e.dir()))
        .map_err(|e| e.to_string())
}

fn title(effect: &Effect) -> String {
    format!("relieflab — {} (§{})", effect.name, effect.section)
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
        let opened = s.effect.origin.as_ref().map(PathBuf::from).unwrap_or_else(|| s.effect.dir());
        let mut effect =
            LiveEffect::open_mode(&mut renderer, &opened, &s.material, &s.mesh, &s.values, self.mode)?;
        effect.on_change(self.wake.clone());
        if let Some(e) = effect.watch_error() {
            eprintln!("relieflab show: {e}");
        }
        let egui = egui_glow::EguiGlow::new(event_loop, windowed.gl.glow(), None, None, true);
        windowed.window().request_redraw();
        let other = match &s.split {
            Some(dir) => Some(self.open(&mut renderer, dir, &Values::new())?),
            None => None,
        };
        let material_watch = Watch::new(&s.material.files(), Some(self.wake.clone()));
        self.live = Some(Live { effect, other, material_watch, egui, renderer, windowed });
        Ok(())
    }

    /// Opens a technique folder in the current output mode, following its files.
    fn open(&self, renderer: &mut Renderer, dir: &std::path::Path, values: &Values) -> Result<LiveEffect> {
        let s = &self.show;
        let mut live = LiveEffect::open_mode(renderer, dir, &s.material, &s.mesh, values, self.mode)?;
        live.on_change(self.wake.clone());
        Ok(live)
    }

    /// Runs the script's commands up to the next that needs a frame drawn.
    fn step_script(&mut self) -> Result<()> {
        while let Some(step) = self.script.front().cloned() {
            let at = |e: String| anyhow!("{}: {e}", step.at);
            match &step.command {
                Command::Frames(n) => {
                    if self.script_frames < *n {
                        self.script_frames += 1;
                        return Ok(());
                    }
                    self.script_frames = 0;
                }
                Command::Set { b, assignment } => {
                    // A technique or split asked for by an earlier line comes first.
                    self.apply()?;
                    let Some(live) = &self.live else { return Ok(()) };
                    let effect = match (b, &live.other) {
                        (false, _) => live.effect.effect(),
                        (true, Some(o)) => o.effect(),
                        (true, None) => {
                            return Err(at("set-b needs the split view (split TECHNIQUE first)".into()))
                        }
                    };
                    let (name, value) = effect.parse_assignment(assignment).map_err(at)?;
                    if *b {
                        self.other_values.insert(name, value);
                        self.requests.other_values = true;
                    } else {
                        self.show.values.insert(name, value);
                        self.requests.values = true;
                    }
                }
                Command::Technique(t) => self.requests.technique = Some(technique_dir(t).map_err(at)?),
                Command::Split(t) => {
                    self.requests.split = Some(t.as_deref().map(technique_dir).transpose().map_err(at)?)
                }
                Command::Material(m) => self.requests.material = Some(m.clone()),
                Command::Model(m) => self.requests.model = Some(m.clone()),
                Command::View(v) => self.show.scene.camera = v.framing(&self.show.mesh),
                Command::Debug(m) => self.requests.mode = Some(*m),
                Command::Difference(on) => self.difference = *on,
                Command::Screenshot(path) | Command::WindowScreenshot(path) => {
                    let output = Output::check(path, &[Format::Png]).map_err(|e| at(e.to_string()))?;
                    let whole = matches!(step.command, Command::WindowScreenshot(_));
                    // Taken while this frame is drawn; the command is done when it is written.
                    self.script_shot = Some((output, whole));
                    return Ok(());
                }
                Command::Wait { until, timeout } => {
                    let started = *self.wait_started.get_or_insert_with(Instant::now);
                    let Some(live) = &self.live else { return Ok(()) };
                    let done = match until {
                        WaitFor::Error => {
                            live.effect.error.is_some()
                                || live.other.as_ref().is_some_and(|o| o.error.is_some())
                        }
                        WaitFor::Reload => self.reloads > self.reload_mark,
                    };
                    if !done {
                        if started.elapsed() > *timeout {
                            return Err(at(format!(
                                "waited {:.0} s and it did not happen",
                                timeout.as_secs_f64()
                            )));
                        }
                        return Ok(());
                    }
                    self.wait_started = None;
                }
                Command::Time(t) => {
                    self.show.clock = false;
                    self.show.scene.time = *t;
                }
                Command::PrintValues => {
                    let mut values: Vec<String> =
                        self.show.values.iter().map(|(k, v)| format!("{k}={}", v)).collect();
                    values.sort();
                    println!("values: {}", values.join(" "));
                }
            }
            self.finish_step();
        }
        Ok(())
    }

    /// The script's current command is done: say so, and go on to the next.
    fn finish_step(&mut self) {
        if let Some(step) = self.script.pop_front() {
            println!("script: {}", step.text);
            let _ = std::io::stdout().flush();
            self.reload_mark = self.reloads;
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        // The script's commands for this frame, carried out before it is drawn.
        self.step_script()?;
        self.apply()?;
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let s = &mut self.show;
        // The clock, for techniques that read Time0_X (they animate: redraw continuously).
        let animated = |e: &Effect| {
            e.variables.iter().any(|v| matches!(v.kind, VariableKind::Predefined(s) if s.follows_clock()))
        };
        let animating = s.clock
            && (animated(live.effect.effect()) || live.other.as_ref().is_some_and(|o| animated(o.effect())));
        if s.clock {
            s.scene.time = self.started.elapsed().as_secs_f32();
        }
        // A material whose files changed on disk is loaded again; its new revision makes
        // the renderer upload its textures (and rebake its maps) again.
        if live.material_watch.dirty() {
            live.material_watch.clear();
            if let Ok(m) = Material::load(&s.material.dir) {
                if m.revision != s.material.revision {
                    s.material = m;
                    self.requests.material_reloaded = true;
                }
            }
        }
        match live.effect.poll(&mut live.renderer, &s.material, &s.mesh, &s.values) {
            Some(Ok(())) => {
                self.reloads += 1;
                self.status = format!("reloaded {}", live.effect.effect().source.display());
                println!("relieflab show: {}", self.status);
            }
            Some(Err(message)) => {
                eprintln!("relieflab show: {message}\n(the last good program keeps drawing)")
            }
            None => {}
        }
        live.windowed.window().set_title(&title(live.effect.effect()));
        let size = live.windowed.window().inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        // SAFETY: drawing into the window's own framebuffer.
        unsafe {
            use glow::HasContext;
            live.windowed.gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            live.windowed.gl.viewport(0, 0, w as i32, h as i32);
        }
        // The 3D view fills what the panels leave (last frame's measure; the whole window
        // until then): one view, or A | B side by side with one camera and light.
        let (rx, ry, rw, rh) =
            self.view_rect.filter(|r| r.0 + r.2 <= w && r.1 + r.3 <= h).unwrap_or((0, 0, w, h));
        // RenderMonkey's mouse and frame-time variables: the cursor from the picture's
        // top-left corner, the buttons held, the smoothed frame time.
        let (cx, cy) = self.cursor;
        s.scene.mouse = crate::render::Mouse {
            x: cx as f32 - rx as f32,
            y: cy as f32 - h.saturating_sub(ry + rh) as f32,
            buttons: self.buttons,
        };
        if self.frame_ms > 0.0 {
            s.scene.frame_time = self.frame_ms / 1000.0;
        }
        let halves: Vec<(&LiveEffect, &Values, u32, u32)> = match &live.other {
            None => vec![(&live.effect, &s.values, rx, rw)],
            Some(b) => {
                vec![(&live.effect, &s.values, rx, rw / 2), (b, &self.other_values, rx + rw / 2, rw - rw / 2)]
            }
        };
        let gl = live.windowed.gl.clone();
        // SAFETY: clearing the window's framebuffer.
        unsafe {
            use glow::HasContext;
            gl.clear_color(0.1, 0.1, 0.11, 1.0);
            gl.stencil_mask(0xff);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
        }
        // Float debug views (steps, hit depth) are drawn offscreen and shown as pictures
        // with their scale; the others draw straight into the window.
        let mut debug = Vec::new();
        for (l, values, x, vw) in &halves {
            let vw = (*vw).max(1);
            let drawn = if self.mode.is_float() {
                let height = rh.saturating_sub(crate::picture::LEGEND).max(1);
                live.renderer.draw_float(&l.prepared, &s.scene, values, (vw, height)).map(|image| {
                    let title = format!("{}: {}", l.effect().id, self.mode.quantity());
                    debug.push(crate::picture::picture(self.mode, &image, &title));
                })
            } else {
                // SAFETY: viewport and scissor on the window's framebuffer.
                unsafe {
                    use glow::HasContext;
                    gl.viewport(*x as i32, ry as i32, vw as i32, rh as i32);
                    gl.scissor(*x as i32, ry as i32, vw as i32, rh as i32);
                    gl.enable(glow::SCISSOR_TEST);
                }
                live.renderer.draw(&l.prepared, &s.scene, values, vw, rh)
            };
            if let Err(e) = drawn {
                self.status = format!("drawing failed: {e}");
            }
        }
        // SAFETY: back to the whole window.
        unsafe {
            use glow::HasContext;
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.disable(glow::SCISSOR_TEST);
            gl.viewport(0, 0, w as i32, h as i32);
        }
        self.frames += 1;
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.frame_ms = 0.9 * self.frame_ms + 0.1 * (now - t).as_secs_f32() * 1000.0;
        }
        self.last_frame = Some(now);
        let last = (s.frames > 0 && self.frames >= s.frames) || (self.scripted && self.script.is_empty());
        let wanted = std::mem::take(&mut self.requests.screenshot);
        let script_view = matches!(self.script_shot, Some((_, false)));
        let shot = (last && s.screenshot.is_some()) || wanted || script_view;
        // What each half shows, as images: for the difference map and the screenshots
        // (the 3D view alone: read before the panel is painted).
        let mut pictures: Vec<RgbaImage> = Vec::new();
        if (self.difference && halves.len() == 2) || shot {
            if debug.len() == halves.len() {
                pictures = debug.clone();
            } else {
                let pixels = read_default_rgba8(&gl, w, h);
                let full = RgbaImage::from_raw(w, h, pixels).expect("size matches");
                let top = h - (ry + rh);
                for (_, _, x, vw) in &halves {
                    pictures.push(image::imageops::crop_imm(&full, *x, top, *vw, rh).to_image());
                }
            }
        }
        if let ([a, b], true) = (pictures.as_slice(), self.difference) {
            let b = if b.dimensions() == a.dimensions() {
                b.clone()
            } else {
                image::imageops::resize(b, a.width(), a.height(), image::imageops::FilterType::Nearest)
            };
            let (stats, map) = crate::golden::flip(a, &b);
            let size = [map.width() as usize, map.height() as usize];
            let image = egui::ColorImage::from_rgb(size, map.as_raw());
            let texture = live.egui.egui_ctx.load_texture("flip", image, egui::TextureOptions::LINEAR);
            self.flip = Some((stats, texture));
        } else if !self.difference || live.other.is_none() {
            self.flip = None;
        }
        if shot {
            let mut view = RgbaImage::new(rw, rh);
            for (picture, (_, _, x, _)) in pictures.iter().zip(&halves) {
                image::imageops::replace(&mut view, picture, (*x - rx) as i64, 0);
            }
            let output = match (&s.screenshot, last, &self.script_shot) {
                (_, _, Some((o, false))) => Ok(o.clone()),
                (Some(o), true, _) => Ok(o.clone()),
                _ => {
                    self.screenshots += 1;
                    Output::check(
                        &PathBuf::from(format!("screenshot-{}.png", self.screenshots)),
                        &[Format::Png],
                    )
                }
            };
            match output.and_then(|o| o.write_png(&view).map(|_| o)) {
                Ok(o) => {
                    println!("wrote {}", o.path().display());
                    self.status = format!("wrote {}", o.path().display());
                }
                Err(e) if last || script_view => return Err(e.into()),
                Err(e) => self.status = format!("screenshot failed: {e}"),
            }
        }
        // Debug pictures go to egui, painted in the view's place.
        let ppp = live.egui.egui_ctx.pixels_per_point();
        self.debug_pictures = debug
            .iter()
            .zip(&halves)
            .enumerate()
            .map(|(k, (picture, (_, _, x, vw)))| {
                let size = [picture.width() as usize, picture.height() as usize];
                let image = egui::ColorImage::from_rgba_unmultiplied(size, picture.as_raw());
                let texture = live.egui.egui_ctx.load_texture(
                    format!("debug-{k}"),
                    image,
                    egui::TextureOptions::NEAREST,
                );
                let min = egui::pos2(*x as f32 / ppp, (h - (ry + rh)) as f32 / ppp);
                (egui::Rect::from_min_size(min, egui::vec2(*vw as f32 / ppp, rh as f32 / ppp)), texture)
            })
            .collect();
        // The panel.
        let mut requests = Requests::default();
        let (menu, status, frame_ms, mode) = (&self.menu, &self.status, self.frame_ms, self.mode);
        let window = live.windowed.window();
        let error = live.effect.error.clone().or_else(|| live.other.as_ref().and_then(|o| o.error.clone()));
        let effect = live.effect.effect();
        let other = live.other.as_ref().map(|o| o.effect());
        let (other_values, difference, flip) = (&mut self.other_values, &mut self.difference, &self.flip);
        let debug_pictures = &self.debug_pictures;
        let mut central = egui::Rect::NOTHING;
        let mut ppp = 1.0;
        live.egui.run(window, |ui| {
            panel(ui, menu, effect, s, &mut requests, status, frame_ms, error.as_deref(), (rw, rh), mode);
            split_panel(ui, menu, effect, other, other_values, difference, flip, &mut requests);
            central = ui.available_rect_before_wrap();
            ppp = ui.ctx().pixels_per_point();
            let painter = ui.ctx().layer_painter(egui::LayerId::background());
            for (rect, texture) in debug_pictures {
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(texture.id(), *rect, uv, egui::Color32::WHITE);
            }
            light_marker(ui, &s.scene, central);
        });
        live.egui.paint(window);
        if central.is_positive() {
            let x0 = (central.min.x * ppp).round().max(0.0) as u32;
            let x1 = ((central.max.x * ppp).round() as u32).min(w);
            let y0 = (central.min.y * ppp).round().max(0.0) as u32;
            let y1 = ((central.max.y * ppp).round() as u32).min(h);
            if x1 > x0 + 16 && y1 > y0 + 16 {
                self.view_rect = Some((x0, h - y1, x1 - x0, y1 - y0));
            }
        }
        let whole = match (&self.script_shot, last, &s.window_screenshot) {
            (Some((o, true)), _, _) => Some(o.clone()),
            (_, true, Some(o)) => Some(o.clone()),
            _ => None,
        };
        if let Some(o) = whole {
            let pixels = read_default_rgba8(&live.windowed.gl, w, h);
            o.write_png(&RgbaImage::from_raw(w, h, pixels).expect("size matches"))?;
            println!("wrote {}", o.path().display());
        }
        live.windowed.swap()?;
        if self.script_shot.take().is_some() {
            self.finish_step();
        }
        requests.material_reloaded = self.requests.material_reloaded;
        requests.screenshot |= self.requests.screenshot;
        self.requests = requests;
        self.apply()?;
        let live = self.live.as_ref().expect("live");
        if last {
            event_loop.exit();
        } else if self.show.frames > 0
            || self.scripted
            || animating
            || live.egui.egui_ctx.has_requested_repaint()
        {
            live.windowed.window().request_redraw();
        }
        Ok(())
    }

    /// Carries out what the panel (or the script) asked for.
    fn apply(&mut self) -> Result<()> {
        if self.live.is_none() {
            return Ok(());
        }
        let r = std::mem::take(&mut self.requests);
        self.requests.screenshot = r.screenshot;
        let mut reopen = None;
        let mut scene_changed = r.material.is_some() || r.model.is_some() || r.material_reloaded;
        let current = self.live.as_ref().map(|l| l.effect.dir().to_owned()).expect("live");
        if let Some(name) = &r.material {
            match Material::resolve(name) {
                Ok(m) => {
                    self.show.material = m;
                    let live = self.live.as_mut().expect("live");
                    live.material_watch = Watch::new(&self.show.material.files(), Some(self.wake.clone()));
                    reopen = Some(current.clone());
                }
                Err(e) => {
                    self.status = e.to_string();
                    scene_changed = false;
                }
            }
        }
        if r.material_reloaded {
            reopen = Some(current.clone());
            self.status = format!("reloaded material {}", self.show.material.dir.display());
        }
        if let Some(name) = &r.model {
            match assets::resolve_model(name) {
                Ok(m) => {
                    self.show.mesh = m;
                    reopen = Some(current.clone());
                }
                Err(e) => self.status = e.to_string(),
            }
        }
        if let Some(mode) = r.mode {
            self.mode = mode;
            reopen = reopen.or(Some(current.clone()));
            scene_changed = true;
        }
        if let Some(dir) = r.technique.clone() {
            reopen = Some(dir);
        }
        let mut live = self.live.take().expect("live");
        if let Some(dir) = reopen {
            match self.open(&mut live.renderer, &dir, &self.show.values) {
                Ok(new) => {
                    self.show.values = LiveEffect::keep_values(new.effect(), &self.show.values);
                    live.effect = new;
                }
                Err(e) => self.status = e.to_string(),
            }
        } else if r.values {
            let s = &self.show;
            if let Err(e) = live.renderer.refresh(&mut live.effect.prepared, &s.material, &s.values) {
                self.status = e.to_string();
            }
        }
        // The split view's B: opened on request, and again when the scene's material, model
        // or output mode changed; its values refreshed like A's.
        let b_dir = match r.split {
            Some(Some(dir)) => Some(dir),
            Some(None) => {
                live.other = None;
                None
            }
            None => live.other.as_ref().filter(|_| scene_changed).map(|o| o.dir().to_owned()),
        };
        if let Some(dir) = b_dir {
            match self.open(&mut live.renderer, &dir, &self.other_values) {
                Ok(b) => {
                    self.other_values = LiveEffect::keep_values(b.effect(), &self.other_values);
                    live.other = Some(b);
                }
                Err(e) => self.status = e.to_string(),
            }
        } else if r.other_values {
            if let Some(b) = &mut live.other {
                if let Err(e) =
                    live.renderer.refresh(&mut b.prepared, &self.show.material, &self.other_values)
                {
                    self.status = e.to_string();
                }
            }
        }
        if let Some(b) = &mut live.other {
            let s = &self.show;
            if let Some(Err(m)) = b.poll(&mut live.renderer, &s.material, &s.mesh, &self.other_values) {
                eprintln!("relieflab show (B): {m}");
            }
        }
        self.live = Some(live);
        Ok(())
    }

    fn redraw_soon(&self) {
        if let Some(live) = &self.live {
            live.windowed.window().request_redraw();
        }
    }
}

/// Draws the workspace panel, noting what it asks for in `requests`.
#[allow(clippy::too_many_arguments)]
fn panel(
    ui: &mut egui::Ui,
    menu: &Menu,
    effect: &Effect,
    show: &mut Show,
    requests: &mut Requests,
    status: &str,
    frame_ms: f32,
    error: Option<&str>,
    (w, h): (u32, u32),
    mode: OutputMode,
) {
    if let Some(message) = error {
        egui::Panel::bottom("errors").show(ui, |ui| {
            ui.colored_label(
                egui::Color32::from_rgb(255, 110, 110),
                "Shader or manifest error (the last good program keeps drawing):",
            );
            egui::ScrollArea::vertical().max_height(160.0).show(ui, |ui| {
                ui.monospace(message);
            });
        });
    }
    egui::Panel::left("workspace").default_size(300.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading(&effect.name);
            ui.label(format!("§{} — {}", effect.section, effect.paper));
            ui.small(&effect.summary);
            ui.separator();
            egui::ComboBox::from_label("technique").selected_text(&effect.id).show_ui(ui, |ui| {
                for (label, dir) in &menu.techniques {
                    if ui.selectable_label(*dir == effect.dir(), label).clicked() && *dir != effect.dir() {
                        requests.technique = Some(dir.clone());
                    }
                }
            });
            egui::ComboBox::from_label("material").selected_text(&show.material.name).show_ui(ui, |ui| {
                for name in &menu.materials {
                    if ui.selectable_label(*name == show.material.name, name).clicked() {
                        requests.material = Some(name.clone());
                    }
                }
            });
            egui::ComboBox::from_label("model").selected_text(&show.mesh.name).show_ui(ui, |ui| {
                for name in &menu.models {
                    if ui.selectable_label(*name == show.mesh.name, name).clicked() {
                        requests.model = Some(name.clone());
                    }
                }
            });
            let label = |m: OutputMode| m.title();
            egui::ComboBox::from_label("view").selected_text(label(mode)).show_ui(ui, |ui| {
                for m in OutputMode::ALL {
                    if ui.selectable_label(m == mode, label(m)).clicked() && m != mode {
                        requests.mode = Some(m);
                    }
                }
            });
            ui.separator();
            ui.strong("Variables");
            for (name, editable) in effect.editable() {
                let mut value = show.values.get(name).cloned().unwrap_or_else(|| editable.default.clone());
                if variable(ui, name, editable, &mut value).on_hover_text(&editable.doc).changed() {
                    show.values.insert(name.to_owned(), value);
                    requests.values = true;
                }
            }
            if ui.button("Reset to defaults").clicked() {
                show.values.clear();
                requests.values = true;
            }
            ui.separator();
            ui.strong("Predefined");
            for v in &effect.variables {
                if let VariableKind::Predefined(semantic) = &v.kind {
                    ui.label(format!("{} = {}", v.name, semantic.name()));
                }
            }
            let c = show.scene.camera;
            ui.label(format!("camera: yaw {:.0}°, pitch {:.0}°, distance {:.2}", c.yaw, c.pitch, c.distance));
            ui.horizontal(|ui| {
                ui.label("light");
                let l = &mut show.scene.light;
                ui.add(egui::DragValue::new(&mut l.x).speed(0.05).prefix("x "));
                ui.add(egui::DragValue::new(&mut l.y).speed(0.05).prefix("y "));
                ui.add(egui::DragValue::new(&mut l.z).speed(0.05).prefix("z "));
            });
            ui.separator();
            ui.label(format!("{:.1} ms per frame, {w}×{h}", frame_ms));
            if ui.button("Screenshot (F12)").clicked() {
                requests.screenshot = true;
            }
            if !status.is_empty() {
                ui.small(status);
            }
            ui.small("Drag: orbit · Shift+drag: light · wheel: zoom · 1–4: views · Esc: close");
        });
    });
}

/// The light's marker, where it projects in the 3D view's rectangle `view` (points).
fn light_marker(ui: &egui::Ui, scene: &Scene, view: egui::Rect) {
    let aspect = view.width() / view.height().max(1.0);
    let clip = scene.camera.projection(aspect) * scene.camera.view() * scene.light.extend(1.0);
    if clip.w <= 0.0 {
        return;
    }
    let ndc = clip.truncate() / clip.w;
    let pos = egui::pos2(
        view.min.x + (ndc.x + 1.0) * 0.5 * view.width(),
        view.min.y + (1.0 - ndc.y) * 0.5 * view.height(),
    );
    if view.contains(pos) {
        let painter = ui.ctx().debug_painter();
        painter.circle_filled(pos, 6.0, egui::Color32::from_rgb(255, 230, 90));
        painter.circle_stroke(pos, 9.0, egui::Stroke::new(1.5, egui::Color32::BLACK));
    }
}

/// The split view: B's technique (or A's again) with its own variables, and the FLIP
/// difference of the two halves.
#[allow(clippy::too_many_arguments)]
fn split_panel(
    ui: &mut egui::Ui,
    menu: &Menu,
    a: &Effect,
    b: Option<&Effect>,
    values: &mut Values,
    difference: &mut bool,
    flip: &Option<(crate::golden::FlipStats, egui::TextureHandle)>,
    requests: &mut Requests,
) {
    egui::Panel::right("split").default_size(260.0).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.strong("Side by side");
            let mut on = b.is_some();
            if ui.checkbox(&mut on, "split view: A | B, one camera and light").changed() {
                requests.split = Some(on.then(|| a.dir()));
            }
            let Some(b) = b else {
                ui.small("B starts as A's technique with its own variables: two parameter sets, or pick another technique.");
                return;
            };
            egui::ComboBox::from_label("B").selected_text(&b.id).show_ui(ui, |ui| {
                for (label, dir) in &menu.techniques {
                    if ui.selectable_label(*dir == b.dir(), label).clicked() && *dir != b.dir() {
                        requests.split = Some(Some(dir.clone()));
                    }
                }
            });
            for (name, editable) in b.editable() {
                let mut value = values.get(name).cloned().unwrap_or_else(|| editable.default.clone());
                if variable(ui, name, editable, &mut value).on_hover_text(&editable.doc).changed() {
                    values.insert(name.to_owned(), value);
                    requests.other_values = true;
                }
            }
            if ui.button("Reset B to defaults").clicked() {
                values.clear();
                requests.other_values = true;
            }
            ui.separator();
            ui.checkbox(difference, "difference (FLIP, A vs B)");
            if let (true, Some((stats, texture))) = (*difference, flip) {
                ui.label(format!("FLIP mean {:.4}, p99 {:.4}", stats.mean, stats.p99));
                let width = ui.available_width();
                let size = texture.size_vec2();
                ui.image((texture.id(), egui::vec2(width, width * size.y / size.x.max(1.0))));
            }
        });
    });
}

/// One editable variable's widget, by its type, within its manifest range.
fn variable(ui: &mut egui::Ui, name: &str, e: &crate::effect::Editable, value: &mut Value) -> egui::Response {
    let range = |v: &Option<Value>, fallback: f32| v.as_ref().map(|v| v.as_f32()).unwrap_or(fallback);
    match (e.ty, value) {
        (ValueType::Float, Value::Float(f)) => {
            ui.add(egui::Slider::new(f, range(&e.min, 0.0)..=range(&e.max, 1.0)).text(name))
        }
        (ValueType::Int, Value::Int(i)) => {
            let (lo, hi) = (range(&e.min, 0.0) as i32, range(&e.max, 64.0) as i32);
            ui.add(egui::Slider::new(i, lo..=hi).text(name))
        }
        (ValueType::Bool, Value::Bool(b)) => ui.checkbox(b, name),
        (ValueType::Color, Value::Vector(v)) if v.len() == 4 => {
            ui.horizontal(|ui| {
                let mut rgba = [v[0], v[1], v[2], v[3]];
                let r = ui.color_edit_button_rgba_unmultiplied(&mut rgba);
                v.copy_from_slice(&rgba);
                ui.label(name);
                r
            })
            .inner
        }
        (_, Value::Vector(v)) => {
            ui.horizontal(|ui| {
                let mut changed = ui.label(name);
                for c in v.iter_mut() {
                    changed = changed.union(ui.add(egui::DragValue::new(c).speed(0.01)));
                }
                changed
            })
            .inner
        }
        (_, other) => ui.label(format!("{name} = {other:?}")),
    }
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
        if live.effect.changed() || live.material_watch.dirty() {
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
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                let view = |pitch: f32| pitch;
                match event.logical_key.as_ref() {
                    Key::Named(NamedKey::Escape) => event_loop.exit(),
                    Key::Named(NamedKey::F12) => self.requests.screenshot = true,
                    Key::Character(c) => {
                        let pitch = match c {
                            "1" => Some(view(View::Front.pitch())),
                            "2" => Some(view(View::Oblique.pitch())),
                            "3" => Some(70.0),
                            "4" => Some(view(View::Grazing.pitch())),
                            _ => None,
                        };
                        if let Some(p) = pitch {
                            let preset =
                                if p == View::Grazing.pitch() { View::Grazing } else { View::Oblique };
                            *camera = preset.framing(&self.show.mesh);
                            camera.pitch = p;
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
                        self.buttons[0] = pressed;
                        self.dragging = pressed.then_some(self.cursor);
                    }
                    MouseButton::Middle => self.buttons[1] = pressed,
                    MouseButton::Right => self.buttons[2] = pressed,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x, position.y);
                if let Some((x0, y0)) = self.dragging {
                    let (dx, dy) = ((position.x - x0) as f32, (position.y - y0) as f32);
                    if self.modifiers.shift_key() {
                        // The light turns about the vertical axis and rises or sinks.
                        let l = self.show.scene.light;
                        let turned = glam::Quat::from_rotation_z(-dx * 0.01) * l;
                        self.show.scene.light =
                            Vec3::new(turned.x, turned.y, (turned.z - dy * 0.02).max(0.05));
                    } else {
                        camera.yaw -= dx * 0.4;
                        camera.pitch = (camera.pitch + dy * 0.4).clamp(-89.0, 89.0);
                    }
                    self.dragging = Some(self.cursor);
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
