//! The workspace in the page: the techniques in the thesis's order, materials and models,
//! the variables' sliders, A | B side by side with their difference, the debug views on one
//! colour scale, orbit / zoom / light by mouse and touch, the shader editor (the last good
//! program keeps drawing), and a height map dropped on the page as a material.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use eframe::egui;
use glam::Vec3;
use relieflab::assets::{self, image_io, HeightMap, Material, Mesh};
use relieflab::effect::{catalog, Effect, VariableKind};
use relieflab::gl::{Gl, Owner};
use relieflab::render::{Camera, FloatImage, OutputMode, Prepared, Renderer, Scene, Values, View};
use relieflab::workspace::{menu, variable, Menu};

/// A canvas has one context, always current.
struct Canvas;

impl Owner for Canvas {
    fn make_current(&self) {}
}

/// The renderer and what each panel last prepared without error. In a thread-local, because
/// egui's paint callbacks must be `Send` and the renderer is not (the page has one thread).
pub struct Gpu {
    pub renderer: Renderer,
    prepared: Vec<Option<Prepared>>,
}

thread_local! {
    static GPU: RefCell<Option<Gpu>> = const { RefCell::new(None) };
    static DROPPED: RefCell<Vec<Dropped>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on the renderer, leaving the GL state egui's painter relies on as it was: the
/// default vertex array bound while the renderer's streams are set, texture unit 0 active.
pub fn with_gpu<R>(f: impl FnOnce(&mut Gpu) -> R) -> Option<R> {
    GPU.with(|g| {
        let mut g = g.borrow_mut();
        let gpu = g.as_mut()?;
        let gl = gpu.renderer.gl().clone();
        // SAFETY: state changes on the page's current context.
        unsafe {
            use glow::HasContext;
            gl.bind_vertex_array(None);
        }
        let out = f(gpu);
        // SAFETY: as above.
        unsafe {
            use glow::HasContext;
            gl.active_texture(glow::TEXTURE0);
            gl.bind_vertex_array(None);
        }
        Some(out)
    })
}

/// A file dropped on the page, as read: its name, and its bytes or why not.
type Dropped = (String, Result<Vec<u8>, String>);

/// Something the panel asked for that may compile and bake: done at the next frame, after
/// one that says so (the page has one thread; a bake holds it).
type Action = Box<dyn FnOnce(&mut App)>;

/// One panel's technique (as loaded, or as the editor changed it) and its values.
struct Side {
    effect: Effect,
    values: Values,
}

/// The shader editor: which pass and stage, the text as edited, when it last changed.
struct Editor {
    open: bool,
    pass: usize,
    fragment: bool,
    text: String,
    /// The time of the last keystroke not yet compiled.
    pending: Option<f64>,
}

/// What a debug view or the difference shows, made again when the frame changes.
struct Pictures {
    key: String,
    textures: Vec<egui::TextureHandle>,
    difference: Option<(f32, egui::TextureHandle)>,
}

pub struct App {
    menu: Menu,
    sides: Vec<Side>,
    material: Material,
    model: String,
    mesh: Mesh,
    camera: Camera,
    light: Vec3,
    mode: OutputMode,
    /// The aspect the camera was last fitted to.
    fitted: f32,
    editor: Editor,
    /// The last error (a shader that does not compile, a file dropped that is no image).
    error: Option<String>,
    status: String,
    panel_open: bool,
    pictures: Option<Pictures>,
    frames: u64,
    /// What is to be done next frame, and whether a frame has said so.
    pending: Option<(String, Action, bool)>,
    /// The ray inspector: on, and the pixel it shows with each panel's inspection.
    inspect_on: bool,
    inspected: Option<Inspected>,
}

/// The inspected pixel (of each panel's picture, from its top-left) and its rays, made
/// again when the frame changes.
struct Inspected {
    pixel: (u32, u32),
    key: String,
    inspections: Vec<relieflab::inspect::Inspection>,
}

impl App {
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<App, Box<dyn std::error::Error + Send + Sync>> {
        let glow = cc.gl.clone().ok_or("eframe gave no WebGL2 context")?;
        crate::check::started(&cc.egui_ctx);
        let gl = Gl::new(glow, Rc::new(Canvas));
        GPU.with(|g| *g.borrow_mut() = Some(Gpu { renderer: Renderer::new(gl), prepared: vec![None, None] }));
        let menu = menu();
        let glsl = catalog::glsl_dir()?;
        let first = menu.techniques.iter().find(|(_, d)| d.ends_with("relief")).or(menu.techniques.first());
        let dir = first.map(|(_, d)| d.clone()).ok_or("no technique is built in")?;
        let effect = catalog::find(&glsl, &dir.to_string_lossy())?;
        let material = Material::resolve(&effect.material)?;
        let model = effect.model.clone();
        let mesh = assets::resolve_model(&model)?;
        let camera = View::Oblique.camera();
        let mut app = App {
            menu,
            sides: vec![Side { effect, values: Values::new() }],
            material,
            model,
            mesh,
            camera,
            light: relieflab::render::DEFAULT_LIGHT,
            mode: OutputMode::Color,
            fitted: 0.0,
            editor: Editor { open: false, pass: 0, fragment: true, text: String::new(), pending: None },
            error: None,
            status: String::new(),
            panel_open: true,
            pictures: None,
            frames: 0,
            pending: None,
            inspect_on: false,
            inspected: None,
        };
        app.editor.text = app.source_text();
        app.prepare(0);
        Ok(app)
    }

    /// Does `action` at the frame after the next, the next one saying "preparing `what`"
    /// (a bake may hold the page's one thread for seconds).
    fn later(&mut self, what: String, action: impl FnOnce(&mut App) + 'static) {
        if let Some((_, earlier, _)) = self.pending.take() {
            earlier(self);
        }
        self.pending = Some((what, Box::new(action), false));
    }

    /// The pending action: announced this frame, done the next, timed.
    fn run_pending(&mut self, ctx: &egui::Context) {
        match self.pending.take() {
            Some((what, action, false)) => {
                self.status =
                    format!("preparing {what}: compiling, baking its maps (in the page, on one thread)…");
                self.pending = Some((what, action, true));
                ctx.request_repaint();
            }
            Some((what, action, true)) => {
                let started = js_sys::Date::now();
                action(self);
                self.status = format!("{what}: ready in {:.1} s", (js_sys::Date::now() - started) / 1000.0);
                ctx.request_repaint();
            }
            None => {}
        }
    }

    /// Prepares panel `k` (compiles, bakes, uploads); on failure the last good program
    /// keeps drawing and the error is shown.
    fn prepare(&mut self, k: usize) -> bool {
        let side = &self.sides[k];
        let (material, mesh, mode) = (&self.material, &self.mesh, self.mode);
        // A technique without this debug output draws its picture.
        let mode = if mode.drawn_by(&side.effect) { mode } else { OutputMode::Color };
        let result = with_gpu(|g| {
            let prepared = g.renderer.prepare_mode(&side.effect, material, mesh, &side.values, mode)?;
            g.prepared[k] = Some(prepared);
            Ok::<(), relieflab::render::RenderError>(())
        });
        self.pictures = None;
        match result {
            Some(Ok(())) => {
                self.error = None;
                true
            }
            Some(Err(e)) => {
                self.error = Some(e.to_string());
                false
            }
            None => false,
        }
    }

    fn prepare_all(&mut self) {
        for k in 0..self.sides.len() {
            self.prepare(k);
        }
    }

    /// Loads a technique into panel `k` (its defaults), keeping the scene.
    fn open(&mut self, k: usize, dir: &Path) {
        let loaded = catalog::glsl_dir()
            .map_err(|e| e.to_string())
            .and_then(|g| catalog::find(&g, &dir.to_string_lossy()).map_err(|e| e.to_string()));
        match loaded {
            Ok(effect) => {
                let side = Side { effect, values: Values::new() };
                if k < self.sides.len() {
                    self.sides[k] = side;
                } else {
                    self.sides.push(side);
                }
                if k == 0 {
                    self.editor.pass = 0;
                    self.editor.text = self.source_text();
                    self.editor.pending = None;
                }
                self.prepare(k);
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// The text of the shader the editor shows, as panel A's technique holds it now.
    fn source_text(&self) -> String {
        let passes = &self.sides[0].effect.passes;
        let pass = &passes[self.editor.pass.min(passes.len().saturating_sub(1))];
        if self.editor.fragment {
            pass.fragment.text.clone()
        } else {
            pass.vertex.text.clone()
        }
    }

    /// Compiles the editor's text as panel A's shader: kept when it builds, else the error
    /// (file, stage, line) is shown and the last good program keeps drawing.
    pub fn apply_edit(&mut self) -> Option<String> {
        let previous = self.sides[0].effect.clone();
        let pass = self.editor.pass.min(previous.passes.len().saturating_sub(1));
        let mut edited = previous.clone();
        let source = match self.editor.fragment {
            true => &mut edited.passes[pass].fragment,
            false => &mut edited.passes[pass].vertex,
        };
        source.text = self.editor.text.clone();
        self.sides[0].effect = edited;
        if self.prepare(0) {
            self.status = format!("compiled {}", self.shader_name());
            None
        } else {
            // The effect that drew last stays the one shown; the text stays in the editor.
            self.sides[0].effect = previous;
            self.error.clone()
        }
    }

    fn shader_name(&self) -> String {
        let pass = &self.sides[0].effect.passes[self.editor.pass.min(self.sides[0].effect.passes.len() - 1)];
        let path = if self.editor.fragment { &pass.fragment.path } else { &pass.vertex.path };
        path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
    }

    /// A dropped image: its luminance is the height, the colour a light grey, so that the
    /// shading shows the relief.
    fn drop_height_map(&mut self, name: &str, bytes: &[u8]) {
        let path = PathBuf::from(name);
        match image_io::decode(&path, bytes) {
            Ok(image) => {
                let height: HeightMap = image_io::height_of(&image);
                let color = image::RgbaImage::from_pixel(
                    height.width,
                    height.height,
                    image::Rgba([200, 200, 200, 255]),
                );
                let stem = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| name.to_owned());
                self.material = Material::from_maps(&stem, &path, color, height);
                self.status = format!("material `{stem}` from the dropped height map");
                self.prepare_all();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn set_model(&mut self, name: &str) {
        match assets::resolve_model(name) {
            Ok(mesh) => {
                self.model = name.to_owned();
                self.mesh = mesh;
                self.fitted = 0.0;
                self.prepare_all();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn set_material(&mut self, name: &str) {
        match Material::resolve(name) {
            Ok(m) => {
                self.material = m;
                self.prepare_all();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn scene(&self) -> Scene {
        Scene { camera: self.camera, light: self.light, ..Scene::default() }
    }

    /// The side panel: pickers, variables, debug view, split, the editor's switch.
    fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("relieflab");
        ui.label("Relief texture mapping (Medić, 2009), on WebGL2 from the same GLSL files.");
        ui.separator();
        self.technique_picker(ui, 0, "technique".into());
        let mut material = None;
        egui::ComboBox::from_label("material").selected_text(&self.material.name).show_ui(ui, |ui| {
            for name in &self.menu.materials {
                if ui.selectable_label(*name == self.material.name, name).clicked() {
                    material = Some(name.clone());
                }
            }
        });
        if let Some(m) = material {
            self.later(format!("material {m}"), move |app| app.set_material(&m));
        }
        let mut model = None;
        egui::ComboBox::from_label("model").selected_text(&self.model).show_ui(ui, |ui| {
            for name in &self.menu.models {
                if ui.selectable_label(*name == self.model, name).clicked() {
                    model = Some(name.clone());
                }
            }
        });
        if let Some(m) = model {
            self.later(format!("model {m}"), move |app| app.set_model(&m));
        }
        let mut mode = self.mode;
        egui::ComboBox::from_label("view").selected_text(mode.name()).show_ui(ui, |ui| {
            for m in OutputMode::ALL {
                ui.selectable_value(&mut mode, m, m.title());
            }
        });
        if mode != self.mode {
            self.later(format!("the {} view", mode.name()), move |app| {
                app.mode = mode;
                app.prepare_all();
            });
        }
        ui.horizontal(|ui| {
            for view in View::ALL {
                if ui.button(format!("{:.0}°", view.pitch())).on_hover_text(view.name()).clicked() {
                    self.camera = view.camera();
                    self.fitted = 0.0;
                }
            }
        });
        ui.separator();
        let mut split = self.sides.len() > 1;
        if ui.checkbox(&mut split, "Side by side (A | B)").changed() {
            if split {
                let dir = self.sides[0].effect.dir();
                self.later("B".into(), move |app| app.open(1, &dir));
            } else {
                self.unsplit();
            }
        }
        ui.toggle_value(&mut self.editor.open, "Shader editor");
        egui::ScrollArea::vertical().show(ui, |ui| {
            for k in 0..self.sides.len() {
                self.variables(ui, k);
            }
            ui.separator();
            ui.small("Drag: orbit · Shift+drag: light · wheel or pinch: zoom");
            ui.small("Drop a height map (PNG, JPEG) on the page: it becomes the material.");
        });
    }

    /// The techniques in the thesis's order, for panel `k`.
    fn technique_picker(&mut self, ui: &mut egui::Ui, k: usize, label: String) {
        let current = self.sides[k].effect.dir();
        let mut open = None;
        egui::ComboBox::from_label(label).selected_text(&self.sides[k].effect.name).width(160.0).show_ui(
            ui,
            |ui| {
                for (label, dir) in &self.menu.techniques {
                    if ui.selectable_label(*dir == current, label).clicked() {
                        open = Some(dir.clone());
                    }
                }
            },
        );
        if let Some(dir) = open {
            let what = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            self.later(what, move |app| app.open(k, &dir));
        }
    }

    /// Panel `k`'s variables (and, for B, its technique).
    fn variables(&mut self, ui: &mut egui::Ui, k: usize) {
        ui.separator();
        let letter = ['A', 'B'][k];
        if k > 0 {
            self.technique_picker(ui, k, format!("technique {letter}"));
        }
        ui.strong(format!("{letter}: {} (§{})", self.sides[k].effect.name, self.sides[k].effect.section));
        let mut changed = false;
        let side = &mut self.sides[k];
        for (name, editable) in side.effect.editable() {
            let mut value = side.values.get(name).cloned().unwrap_or_else(|| editable.default.clone());
            if variable(ui, name, editable, &mut value).on_hover_text(&editable.doc).changed() {
                side.values.insert(name.to_owned(), value);
                changed = true;
            }
        }
        if ui.button(format!("Reset {letter} to defaults")).clicked() {
            side.values.clear();
            changed = true;
        }
        for v in &side.effect.variables {
            if let VariableKind::Predefined(semantic) = &v.kind {
                ui.small(format!("{} = {}", v.name, semantic.name()));
            }
        }
        if changed {
            let values = side.values.clone();
            let material = &self.material;
            let refreshed = with_gpu(|g| match &mut g.prepared[k] {
                Some(p) => g.renderer.refresh(p, material, &values).map(|_| ()),
                None => Ok(()),
            });
            if let Some(Err(e)) = refreshed {
                self.error = Some(e.to_string());
            }
            self.pictures = None;
        }
    }

    /// The shader editor window: A's shaders, recompiled 0.4 s after the last keystroke.
    fn editor(&mut self, ctx: &egui::Context) {
        let mut open = self.editor.open;
        let passes: Vec<String> = self.sides[0].effect.passes.iter().map(|p| p.name.clone()).collect();
        let mut reload = false;
        egui::Window::new(format!("Shader editor — {}", self.shader_name()))
            .open(&mut open)
            .default_width(560.0)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if passes.len() > 1 {
                        egui::ComboBox::from_label("pass")
                            .selected_text(&passes[self.editor.pass.min(passes.len() - 1)])
                            .show_ui(ui, |ui| {
                                for (k, name) in passes.iter().enumerate() {
                                    reload |= ui.selectable_value(&mut self.editor.pass, k, name).changed();
                                }
                            });
                    }
                    reload |= ui.selectable_value(&mut self.editor.fragment, false, "vertex").changed();
                    reload |= ui.selectable_value(&mut self.editor.fragment, true, "fragment").changed();
                    if ui.button("Revert to the file").on_hover_text("the technique as built in").clicked() {
                        let dir = self.sides[0].effect.dir();
                        let (pass, fragment) = (self.editor.pass, self.editor.fragment);
                        self.open(0, &dir);
                        self.editor.pass = pass;
                        self.editor.fragment = fragment;
                        reload = true;
                    }
                });
                if let Some(message) = &self.error {
                    ui.colored_label(
                        egui::Color32::from_rgb(255, 110, 110),
                        "Error (the last good program keeps drawing):",
                    );
                    egui::ScrollArea::vertical().id_salt("error").max_height(140.0).show(ui, |ui| {
                        ui.monospace(message);
                    });
                }
                egui::ScrollArea::vertical().id_salt("source").show(ui, |ui| {
                    let edit = egui::TextEdit::multiline(&mut self.editor.text)
                        .code_editor()
                        .desired_width(f32::INFINITY)
                        .desired_rows(30);
                    if ui.add(edit).changed() {
                        self.editor.pending = Some(ui.input(|i| i.time));
                    }
                });
            });
        self.editor.open = open;
        if reload {
            self.editor.text = self.source_text();
            self.editor.pending = None;
        }
        if let Some(at) = self.editor.pending {
            let now = ctx.input(|i| i.time);
            if now - at > 0.4 {
                self.editor.pending = None;
                self.apply_edit();
            } else {
                ctx.request_repaint_after(std::time::Duration::from_millis(100));
            }
        }
    }

    /// Orbit, light and zoom from the pointer and touch over the 3D view.
    fn navigate(&mut self, ui: &egui::Ui, response: &egui::Response) {
        if response.dragged() {
            let d = response.drag_delta();
            if ui.input(|i| i.modifiers.shift) {
                let r = self.light.length().max(0.1);
                let yaw = d.x * 0.01;
                let (s, c) = yaw.sin_cos();
                let l = Vec3::new(
                    self.light.x * c + self.light.z * s,
                    self.light.y - d.y * 0.01 * r,
                    -self.light.x * s + self.light.z * c,
                );
                self.light = l.normalize() * r;
            } else {
                self.camera.yaw -= d.x * 0.4;
                self.camera.pitch = (self.camera.pitch + d.y * 0.4).clamp(-89.0, 89.0);
            }
            self.pictures = None;
        }
        if response.hovered() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = (-scroll * 0.002).exp() / zoom;
            if factor != 1.0 {
                self.camera.distance = (self.camera.distance * factor).clamp(0.2, 50.0);
                self.pictures = None;
            }
        }
    }

    /// The 3D view: one panel, or A | B; a debug view as a picture on one shared scale.
    fn view(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.navigate(ui, &response);
        let n = self.sides.len();
        let ppp = ui.ctx().pixels_per_point();
        let width = rect.width() / n as f32;
        let picture_h =
            if n > 1 && self.mode == OutputMode::Color { rect.height() * 0.75 } else { rect.height() };
        let aspect = width / picture_h.max(1.0);
        if (aspect - self.fitted).abs() > 1e-3 {
            self.camera = self.camera.fit(&self.mesh, aspect);
            self.fitted = aspect;
            self.pictures = None;
        }
        let scene = self.scene();
        let cells: Vec<egui::Rect> = (0..n)
            .map(|k| {
                egui::Rect::from_min_size(
                    rect.min + egui::vec2(width * k as f32, 0.0),
                    egui::vec2(width, picture_h),
                )
            })
            .collect();
        if self.mode == OutputMode::Color {
            for (k, cell) in cells.iter().enumerate() {
                let values = self.sides[k].values.clone();
                let callback = eframe::egui_glow::CallbackFn::new(move |info, _painter| {
                    let v = info.viewport_in_pixels();
                    // egui clips to the panel, not to this picture: the renderer's clear
                    // must not reach the picture beside it.
                    with_gpu(|g| {
                        // SAFETY: state on the page's current context.
                        unsafe {
                            use glow::HasContext;
                            g.renderer.gl().enable(glow::SCISSOR_TEST);
                            g.renderer.gl().scissor(v.left_px, v.from_bottom_px, v.width_px, v.height_px);
                        }
                        if let Some(p) = &g.prepared[k] {
                            let _ =
                                g.renderer.draw(p, &scene, &values, v.width_px as u32, v.height_px as u32);
                        }
                    });
                });
                ui.painter().add(egui::PaintCallback { rect: *cell, callback: Arc::new(callback) });
            }
        }
        // Debug views, and the difference of A and B: read back, coloured, shown as pictures.
        let px = |r: egui::Rect| {
            ((r.width() * ppp).round().max(1.0) as u32, (r.height() * ppp).round().max(1.0) as u32)
        };
        let key = format!("{:?}{:?}{:?}{}{:?}", self.mode, scene.camera, scene.light, n, px(cells[0]));
        let wanted = self.mode != OutputMode::Color || n > 1;
        if wanted && self.pictures.as_ref().is_none_or(|p| p.key != key) {
            self.pictures = Some(self.pictures_for(ui.ctx(), &scene, px(cells[0]), key));
        }
        if let Some(pictures) = &self.pictures {
            if self.mode != OutputMode::Color {
                for (cell, texture) in cells.iter().zip(&pictures.textures) {
                    ui.painter().image(
                        texture.id(),
                        *cell,
                        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                        egui::Color32::WHITE,
                    );
                }
            } else if let Some((mean, texture)) = &pictures.difference {
                let below =
                    egui::Rect::from_min_max(egui::pos2(rect.min.x, rect.min.y + picture_h), rect.max);
                let side = below.height().min(below.width() / 2.0);
                let image = egui::Rect::from_center_size(
                    below.center(),
                    egui::vec2(side * cells[0].aspect_ratio(), side),
                );
                ui.painter().image(
                    texture.id(),
                    image,
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                    egui::Color32::WHITE,
                );
                ui.painter().text(
                    egui::pos2(image.max.x + 8.0, image.min.y),
                    egui::Align2::LEFT_TOP,
                    format!("|A − B| per pixel\n(heat scale, 0 to ≥ 0.25)\nmean {mean:.4}"),
                    egui::FontId::proportional(13.0),
                    egui::Color32::LIGHT_GRAY,
                );
            }
        }
        self.inspect(ui, &response, &cells, &scene, px(cells[0]), ppp);
        for (k, cell) in cells.iter().enumerate() {
            let title = format!("{} {}", ['A', 'B'][k], self.sides[k].effect.name);
            ui.painter().text(
                cell.left_top() + egui::vec2(6.0, 4.0),
                egui::Align2::LEFT_TOP,
                title,
                egui::FontId::proportional(15.0),
                egui::Color32::WHITE,
            );
        }
    }

    /// The inspector: a click picks the pixel (the same one in every panel, marked); its
    /// rays are probed again whenever the frame changes.
    #[allow(clippy::too_many_arguments)]
    fn inspect(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        cells: &[egui::Rect],
        scene: &Scene,
        size: (u32, u32),
        ppp: f32,
    ) {
        if !self.inspect_on {
            return;
        }
        if let (true, Some(p)) = (response.clicked(), response.interact_pointer_pos()) {
            if let Some(cell) = cells.iter().find(|c| c.contains(p)) {
                let local = (p - cell.min) * ppp;
                let pixel = ((local.x as u32).min(size.0 - 1), (local.y as u32).min(size.1 - 1));
                self.inspected = Some(Inspected { pixel, key: String::new(), inspections: Vec::new() });
            }
        }
        let Some(inspected) = &self.inspected else { return };
        let values: Vec<&Values> = self.sides.iter().map(|s| &s.values).collect();
        let key = format!("{:?}{:?}{size:?}{:?}{}", scene.camera, scene.light, values, self.sides.len());
        if inspected.key != key {
            let pixel = inspected.pixel;
            let (material, mesh) = (&self.material, &self.mesh);
            let probed: Vec<Result<relieflab::inspect::Inspection, String>> = self
                .sides
                .iter()
                .map(|side| {
                    with_gpu(|g| {
                        relieflab::inspect::inspect(
                            &mut g.renderer,
                            &side.effect,
                            material,
                            mesh,
                            scene,
                            &side.values,
                            size,
                            pixel,
                        )
                        .map_err(|e| e.to_string())
                    })
                    .unwrap_or_else(|| Err("the workspace has not started".into()))
                })
                .collect();
            let mut inspections = Vec::new();
            for r in probed {
                match r {
                    Ok(i) => inspections.push(i),
                    Err(e) => self.status = e,
                }
            }
            self.inspected = Some(Inspected { pixel, key, inspections });
        }
        // The pixel, marked in every panel.
        if let Some(inspected) = &self.inspected {
            let (x, y) = inspected.pixel;
            for cell in cells {
                let p = cell.min + egui::vec2(x as f32, y as f32) / ppp;
                ui.painter().circle_stroke(p, 6.0, (2.0, egui::Color32::YELLOW));
            }
        }
    }

    /// The debug views (each panel's, on one shared scale) or A's and B's colours and their
    /// difference, at `size` pixels.
    fn pictures_for(&self, ctx: &egui::Context, scene: &Scene, size: (u32, u32), key: String) -> Pictures {
        let values: Vec<Values> = self.sides.iter().map(|s| s.values.clone()).collect();
        let floats: Vec<FloatImage> = with_gpu(|g| {
            let gpu = &*g;
            gpu.prepared
                .iter()
                .zip(&values)
                .filter_map(|(p, v)| gpu.renderer.draw_float(p.as_ref()?, scene, v, size).ok())
                .collect()
        })
        .unwrap_or_default();
        let texture = |name: &str, image: &image::RgbaImage| {
            let color = egui::ColorImage::from_rgba_unmultiplied(
                [image.width() as usize, image.height() as usize],
                image.as_raw(),
            );
            ctx.load_texture(name, color, egui::TextureOptions::NEAREST)
        };
        let mut pictures = Pictures { key, textures: Vec::new(), difference: None };
        if self.mode != OutputMode::Color {
            let top = relieflab::picture::shared_top(self.mode, floats.iter());
            for (k, f) in floats.iter().enumerate() {
                let image = relieflab::picture::picture_on_scale(self.mode, f, self.mode.title(), top);
                pictures.textures.push(texture(&format!("debug{k}"), &image));
            }
        } else if let [a, b] = &floats[..] {
            let (mean, image) = difference(a, b);
            pictures.difference = Some((mean, texture("difference", &image)));
        }
        pictures
    }
}

/// The per-pixel difference of two colour pictures (read back in [0, 1], bottom row
/// first): the largest channel's, on the heat maps' scale from 0 to 0.25, and its mean.
fn difference(a: &FloatImage, b: &FloatImage) -> (f32, image::RgbaImage) {
    let (w, h) = (a.width, a.height);
    let mut image = image::RgbaImage::new(w, h);
    let mut sum = 0.0;
    for y in 0..h {
        for x in 0..w {
            let (p, q) = (a.pixel(x, y), b.pixel(x, y));
            let d = (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0, f32::max);
            sum += d;
            image.put_pixel(x, h - 1 - y, relieflab::picture::heat((d / 0.25).min(1.0)));
        }
    }
    (sum / (w * h).max(1) as f32, image)
}

impl eframe::App for App {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frames += 1;
        let ctx = ui.ctx().clone();
        // A dropped file is read asynchronously (as browsers do), then made a material.
        for file in ctx.input(|i| i.raw.dropped_files.clone()) {
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let name = file.path().to_string_lossy().into_owned();
                let read = file.bytes_async().await;
                DROPPED.with(|d| d.borrow_mut().push((name, read)));
                ctx.request_repaint();
            });
        }
        for (name, read) in DROPPED.with(|d| std::mem::take(&mut *d.borrow_mut())) {
            match read {
                Ok(bytes) => self.later(name.clone(), move |app| app.drop_height_map(&name, &bytes)),
                Err(e) => self.error = Some(format!("{name}: cannot read the dropped file: {e}")),
            }
        }
        self.run_pending(&ctx);
        crate::check::serve(self);
        egui::Panel::top("bar").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.toggle_value(&mut self.panel_open, "Workspace");
                ui.toggle_value(&mut self.inspect_on, "Inspect").on_hover_text(
                    "click a pixel: its ray as the shader traced it, every panel's on one plot",
                );
                ui.strong(&self.sides[0].effect.name);
                ui.label(format!("— {} on {} / {}", self.mode.title(), self.material.name, self.model));
                if !self.status.is_empty() {
                    ui.separator();
                    ui.small(&self.status);
                }
            });
        });
        if let (Some(message), false) = (&self.error, self.editor.open) {
            egui::Panel::bottom("errors").resizable(true).show(ui, |ui| {
                ui.colored_label(
                    egui::Color32::from_rgb(255, 110, 110),
                    "Error (the last good program keeps drawing):",
                );
                egui::ScrollArea::vertical().max_height(200.0).show(ui, |ui| {
                    ui.monospace(message);
                });
            });
        }
        if self.panel_open {
            egui::Panel::left("workspace").default_size(300.0).resizable(true).show(ui, |ui| self.panel(ui));
        }
        if self.editor.open {
            self.editor(&ctx);
        }
        if let (true, Some(inspected)) = (self.inspect_on, &self.inspected) {
            let title = relieflab::inspect::title(&inspected.inspections, Some(inspected.pixel));
            egui::Panel::bottom("inspector").resizable(true).default_size(300.0).show(ui, |ui| {
                crate::inspector::cross_section(ui, &inspected.inspections, &title, 220.0);
            });
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.view(ui));
    }
}

/// What the page's tests read of the app (see `check.rs`).
impl App {
    pub fn technique(&self) -> &str {
        &self.sides[0].effect.id
    }

    pub fn frames(&self) -> u64 {
        self.frames
    }

    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Opens a built-in technique in panel A by id.
    pub fn open_id(&mut self, id: &str) {
        match self.builtin(id) {
            Some(d) => self.open(0, &d),
            None => self.error = Some(format!("no built-in technique `{id}`")),
        }
    }

    /// B beside A: a built-in technique by id, or none (empty).
    pub fn split_id(&mut self, id: &str) {
        if id.is_empty() {
            self.unsplit();
            return;
        }
        match self.builtin(id) {
            Some(d) => self.open(1, &d),
            None => self.error = Some(format!("no built-in technique `{id}`")),
        }
    }

    /// A alone again.
    fn unsplit(&mut self) {
        self.sides.truncate(1);
        with_gpu(|g| g.prepared[1] = None);
        self.pictures = None;
    }

    /// A built-in technique's folder by id.
    fn builtin(&self, id: &str) -> Option<PathBuf> {
        self.menu.techniques.iter().map(|(_, d)| d.clone()).find(|d| d.ends_with(id))
    }

    /// The view's output mode by name.
    pub fn set_mode_name(&mut self, name: &str) {
        match OutputMode::ALL.into_iter().find(|m| m.name() == name) {
            Some(m) => {
                self.mode = m;
                self.prepare_all();
            }
            None => self.error = Some(format!("no output mode `{name}`")),
        }
    }

    /// Puts `text` in the editor as A's fragment shader and compiles it at once.
    pub fn edit_fragment(&mut self, text: &str) -> Option<String> {
        self.editor.open = true;
        self.editor.pass = 0;
        self.editor.fragment = true;
        self.editor.text = text.to_owned();
        self.apply_edit()
    }

    /// The ray inspector on at a pixel ("x,y" of the panels' pictures, from the top-left).
    pub fn inspect_at(&mut self, at: &str) {
        let parsed =
            at.split_once(',').and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)));
        match parsed {
            Some(pixel) => {
                self.inspect_on = true;
                self.inspected = Some(Inspected { pixel, key: String::new(), inspections: Vec::new() });
            }
            None => self.error = Some(format!("`{at}` is not a pixel (x,y)")),
        }
    }

    /// The fetches each panel's shader made at the inspected pixel.
    pub fn inspected_fetches(&self) -> Vec<usize> {
        let inspections = self.inspected.iter().flat_map(|i| &i.inspections);
        inspections.map(|i| i.probed.fetches.len()).collect()
    }

    /// A's fragment shader as it now draws.
    pub fn fragment_text(&self) -> String {
        self.sides[0].effect.passes[0].fragment.text.clone()
    }
}
