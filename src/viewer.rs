//! The interactive workspace (`relieflab show`): the windowed twin of the offscreen path,
//! drawing with the same `Renderer` through a glutin-winit context, with an egui panel
//! (egui_glow) — RenderMonkey's preview and artist editor:
//! - the techniques in the thesis's order, material and model pickers;
//! - each editable variable as a slider, checkbox or colour picker with its range and doc
//!   (hover), "reset to defaults"; predefined variables listed with the live camera and light;
//! - an error pane: the technique's manifest and shaders are watched (read every quarter
//!   second); a save rebuilds the effect, one that fails shows its error (file, stage, line)
//!   and leaves the last good program drawing (`render::live`); the panel's values survive;
//! - side by side: A | B with one camera and light — two techniques, or one with two
//!   parameter sets — and their FLIP difference map with its mean and 99th percentile;
//! - the frame time; F12 writes a screenshot (`screenshot-<n>.png`).
//!
//! Drag with the left button to orbit, with Shift to move the light (drawn as a marker);
//! scroll to zoom; keys 1–4 are the views at 0°, 45°, 70° and 80°; Esc closes.
//! `--frames N` closes after N frames and `--screenshot` saves the last one — the 3D view
//! alone, read before the panel is painted, so it matches an offscreen render (CI, Xvfb).

use std::path::PathBuf;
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
use crate::effect::{manifest, Effect, Value, ValueType, VariableKind};
use crate::files::{Format, Output};
use crate::gl::context::Windowed;
use crate::gl::framebuffer::read_default_rgba8;
use crate::render::live::LiveEffect;
use crate::render::{Renderer, Scene, Values, View};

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
}

struct Live {
    // Field order is drop order: GL objects before the context that owns them.
    effect: LiveEffect,
    /// The split view's second picture (same camera and light).
    other: Option<LiveEffect>,
    egui: egui_glow::EguiGlow,
    renderer: Renderer,
    windowed: Windowed,
}

impl Drop for Live {
    fn drop(&mut self) {
        self.egui.destroy();
    }
}

/// How often the watched files are read.
const WATCH: Duration = Duration::from_millis(250);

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
}

/// Opens the window and runs until it is closed (or `frames` have been drawn).
pub fn run(show: Show) -> Result<()> {
    let event_loop =
        EventLoop::new().map_err(|e| anyhow!("cannot open a window (is there a display?): {e}"))?;
    let menu = menu();
    let mut app = App {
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
        if let Ok(catalog) = manifest::catalog(&glsl) {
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
        let effect = LiveEffect::open(&mut renderer, &s.effect.dir(), &s.material, &s.mesh, &s.values)?;
        let egui = egui_glow::EguiGlow::new(event_loop, windowed.gl.clone(), None, None, true);
        windowed.window.request_redraw();
        let other = match &s.split {
            Some(dir) => Some(LiveEffect::open(&mut renderer, dir, &s.material, &s.mesh, &Values::new())?),
            None => None,
        };
        self.live = Some(Live { effect, other, egui, renderer, windowed });
        Ok(())
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some(live) = &mut self.live else {
            return Ok(());
        };
        let s = &mut self.show;
        match live.effect.poll(&mut live.renderer, &s.material, &s.mesh, &s.values) {
            Some(Ok(())) => self.status = format!("reloaded {}", live.effect.effect.source.display()),
            Some(Err(message)) => {
                eprintln!("relieflab show: {message}\n(the last good program keeps drawing)")
            }
            None => {}
        }
        live.windowed.window.set_title(&title(&live.effect.effect));
        let size = live.windowed.window.inner_size();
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
        let halves: Vec<(&LiveEffect, &Values, i32, u32)> = match &live.other {
            None => vec![(&live.effect, &s.values, rx as i32, rw)],
            Some(b) => vec![
                (&live.effect, &s.values, rx as i32, rw / 2),
                (b, &self.other_values, (rx + rw / 2) as i32, rw - rw / 2),
            ],
        };
        let gl = live.windowed.gl.clone();
        // SAFETY: clearing the window's framebuffer.
        unsafe {
            use glow::HasContext;
            gl.clear_color(0.1, 0.1, 0.11, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        let mut pictures = Vec::new();
        for (l, values, x, vw) in &halves {
            // SAFETY: viewport and scissor on the window's framebuffer.
            unsafe {
                use glow::HasContext;
                gl.viewport(*x, ry as i32, *vw as i32, rh as i32);
                gl.scissor(*x, ry as i32, *vw as i32, rh as i32);
                gl.enable(glow::SCISSOR_TEST);
            }
            if let Err(e) = live.renderer.draw(&l.effect, &l.prepared, &s.scene, values, (*vw).max(1), rh) {
                self.status = format!("drawing failed: {e}");
            }
        }
        // The difference: both halves from one read of the window.
        if self.difference && halves.len() == 2 {
            let pixels = read_default_rgba8(&gl, w, h);
            let full = RgbaImage::from_raw(w, h, pixels).expect("size matches");
            let top = h - (ry + rh);
            for (_, _, x, _) in &halves {
                pictures.push(image::imageops::crop_imm(&full, *x as u32, top, rw / 2, rh).to_image());
            }
        }
        // SAFETY: back to the whole window.
        unsafe {
            use glow::HasContext;
            gl.disable(glow::SCISSOR_TEST);
            gl.viewport(0, 0, w as i32, h as i32);
        }
        if let [a, b] = pictures.as_slice() {
            let (stats, map) = crate::golden::flip(a, b);
            let size = [map.width() as usize, map.height() as usize];
            let image = egui::ColorImage::from_rgb(size, map.as_raw());
            let texture = live.egui.egui_ctx.load_texture("flip", image, egui::TextureOptions::LINEAR);
            self.flip = Some((stats, texture));
        } else if !self.difference || live.other.is_none() {
            self.flip = None;
        }
        self.frames += 1;
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.frame_ms = 0.9 * self.frame_ms + 0.1 * (now - t).as_secs_f32() * 1000.0;
        }
        self.last_frame = Some(now);
        let last = s.frames > 0 && self.frames >= s.frames;
        // Screenshots are the 3D view alone: read before the panel is painted.
        let wanted = std::mem::take(&mut self.requests.screenshot);
        if (last && s.screenshot.is_some()) || wanted {
            let pixels = read_default_rgba8(&live.windowed.gl, w, h);
            let full = RgbaImage::from_raw(w, h, pixels).expect("size matches");
            let image = image::imageops::crop_imm(&full, rx, h - (ry + rh), rw, rh).to_image();
            let output = match (&s.screenshot, last) {
                (Some(o), true) => Ok(o.clone()),
                _ => {
                    self.screenshots += 1;
                    Output::check(
                        &PathBuf::from(format!("screenshot-{}.png", self.screenshots)),
                        &[Format::Png],
                    )
                }
            };
            match output.and_then(|o| o.write_png(&image).map(|_| o)) {
                Ok(o) => {
                    println!("wrote {}", o.path().display());
                    self.status = format!("wrote {}", o.path().display());
                }
                Err(e) if last => return Err(e.into()),
                Err(e) => self.status = format!("screenshot failed: {e}"),
            }
        }
        // The panel.
        let mut requests = Requests::default();
        let (menu, status, frame_ms) = (&self.menu, &self.status, self.frame_ms);
        let window = &live.windowed.window;
        let error = live.effect.error.clone().or_else(|| live.other.as_ref().and_then(|o| o.error.clone()));
        let effect = &live.effect.effect;
        let other = live.other.as_ref().map(|o| &o.effect);
        let (other_values, difference, flip) = (&mut self.other_values, &mut self.difference, &self.flip);
        let mut central = egui::Rect::NOTHING;
        let mut ppp = 1.0;
        live.egui.run(window, |ui| {
            panel(ui, menu, effect, s, &mut requests, status, frame_ms, error.as_deref(), (rw, rh));
            split_panel(ui, menu, effect, other, other_values, difference, flip, &mut requests);
            central = ui.available_rect_before_wrap();
            ppp = ui.ctx().pixels_per_point();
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
        if let (true, Some(o)) = (last, &s.window_screenshot) {
            let pixels = read_default_rgba8(&live.windowed.gl, w, h);
            o.write_png(&RgbaImage::from_raw(w, h, pixels).expect("size matches"))?;
            println!("wrote {}", o.path().display());
        }
        live.windowed.swap()?;
        self.requests = requests;
        self.apply()?;
        let live = self.live.as_ref().expect("live");
        if last {
            event_loop.exit();
        } else if self.show.frames > 0 || live.egui.egui_ctx.has_requested_repaint() {
            live.windowed.window.request_redraw();
        }
        Ok(())
    }

    /// Carries out what the panel asked for.
    fn apply(&mut self) -> Result<()> {
        let Some(live) = &mut self.live else { return Ok(()) };
        let s = &mut self.show;
        let r = std::mem::take(&mut self.requests);
        self.requests.screenshot = r.screenshot;
        let mut reopen = None;
        let scene_changed = r.material.is_some() || r.model.is_some();
        if let Some(name) = r.material {
            match Material::resolve(&name) {
                Ok(m) => {
                    s.material = m;
                    reopen = Some(live.effect.effect.dir());
                }
                Err(e) => self.status = e.to_string(),
            }
        }
        if let Some(name) = r.model {
            match assets::resolve_model(&name) {
                Ok(m) => {
                    s.mesh = m;
                    reopen = Some(live.effect.effect.dir());
                }
                Err(e) => self.status = e.to_string(),
            }
        }
        if let Some(dir) = r.technique.clone() {
            reopen = Some(dir);
        }
        let reopen_b = scene_changed;
        if let Some(dir) = reopen {
            match LiveEffect::open(&mut live.renderer, &dir, &s.material, &s.mesh, &s.values) {
                Ok(new) => {
                    s.values = LiveEffect::keep_values(&new.effect, &s.values);
                    live.effect = new;
                }
                Err(e) => self.status = e.to_string(),
            }
        } else if r.values {
            let l = &mut live.effect;
            if let Err(e) = live.renderer.refresh(&l.effect, &mut l.prepared, &s.material, &s.values) {
                self.status = e.to_string();
            }
        }
        // The split view's B: opened on request, and again when the scene's material or
        // model changed; its values refreshed like A's.
        let b_dir = match r.split {
            Some(Some(dir)) => Some(dir),
            Some(None) => {
                live.other = None;
                None
            }
            None => live.other.as_ref().filter(|_| reopen_b).map(|o| o.effect.dir()),
        };
        if let Some(dir) = b_dir {
            match LiveEffect::open(&mut live.renderer, &dir, &s.material, &s.mesh, &self.other_values) {
                Ok(b) => {
                    self.other_values = LiveEffect::keep_values(&b.effect, &self.other_values);
                    live.other = Some(b);
                }
                Err(e) => self.status = e.to_string(),
            }
        } else if r.other_values {
            if let Some(b) = &mut live.other {
                if let Err(e) =
                    live.renderer.refresh(&b.effect, &mut b.prepared, &s.material, &self.other_values)
                {
                    self.status = e.to_string();
                }
            }
        }
        if let Some(b) = &mut live.other {
            if let Some(Err(m)) = b.poll(&mut live.renderer, &s.material, &s.mesh, &self.other_values) {
                eprintln!("relieflab show (B): {m}");
            }
        }
        Ok(())
    }

    fn redraw_soon(&self) {
        if let Some(live) = &self.live {
            live.windowed.window.request_redraw();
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

    /// Wakes every [`WATCH`] to look at the technique's files.
    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(live) = &self.live {
            if live.effect.changed() {
                live.windowed.window.request_redraw();
            }
        }
        event_loop.set_control_flow(ControlFlow::WaitUntil(Instant::now() + WATCH));
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        // The panel first: what it takes (a click on a slider) does not orbit the camera.
        if let Some(live) = &mut self.live {
            let response = live.egui.on_window_event(&live.windowed.window, &event);
            if response.repaint {
                live.windowed.window.request_redraw();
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
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                self.dragging = (state == ElementState::Pressed).then_some(self.cursor);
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
