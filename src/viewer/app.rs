//! The viewer's state: what it shows, the pointer, the clock, the split view and the
//! script, and what it does between frames (open, switch, apply what the panel asked).

use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::ModifiersState;
use winit::window::Window;

use crate::assets::{self, Material};
use crate::files::{Output, Wake, Watch};
use crate::gl::context::Windowed;
use crate::render::live::LiveEffect;
use crate::render::{OutputMode, Renderer, Values};
use script::Step;

use super::*;

pub(super) struct App {
    pub(super) show: Show,
    pub(super) live: Option<Live>,
    pub(super) menu: Menu,
    pub(super) error: Option<anyhow::Error>,
    /// A message for the status line (a reload, a screenshot, a failed switch).
    pub(super) status: String,
    pub(super) screenshots: u32,
    pub(super) requests: Requests,
    /// The 3D view's rectangle in window pixels (x, y from the bottom, width, height): what
    /// the panels left free last frame.
    pub(super) view_rect: Option<(u32, u32, u32, u32)>,
    /// The aspect the camera was last framed for and the camera that gave: while the
    /// camera is untouched since, a 3D view of another shape (the error pane opened, the
    /// split turned on, the window resized) is framed again.
    pub(super) fitted: Option<(f32, crate::render::Camera)>,
    /// What the 3D view shows.
    pub(super) mode: OutputMode,
    /// The debug pictures of this frame (float modes), painted by egui in the view.
    pub(super) debug_pictures: Vec<(egui::Rect, egui::TextureHandle)>,
    /// Wakes the event loop from notify's thread.
    pub(super) wake: Wake,
    /// Successful reloads of A.
    pub(super) reloads: u32,
    pub(super) pointer: Pointer,
    pub(super) timing: Timing,
    pub(super) split: Split,
    pub(super) script: Scripting,
    pub(super) inspecting: Inspecting,
    /// Last frame's panels (x, y from the bottom, width, height), for a click's pixel.
    pub(super) cells: Vec<(u32, u32, u32, u32)>,
}

/// The mouse and keyboard as the last events left them.
pub(super) struct Pointer {
    /// Where the left button went down (a click if it comes up there).
    pub(super) pressed_at: Option<(f64, f64)>,
    pub(super) dragging: Option<(f64, f64)>,
    pub(super) cursor: (f64, f64),
    pub(super) modifiers: ModifiersState,
    /// The left, middle and right mouse buttons held (RenderMonkey's mouse variables).
    pub(super) buttons: [bool; 3],
}

/// Frames drawn and how long they take.
pub(super) struct Timing {
    pub(super) frames: u32,
    pub(super) last_frame: Option<Instant>,
    /// The smoothed frame time.
    pub(super) frame_ms: f32,
    /// When the clock started (it gives `scene.time` while it runs).
    pub(super) started: Instant,
}

/// The side-by-side view's own state.
pub(super) struct Split {
    /// Whether the workspace panel (left) is open; the side-by-side panel (right) shows
    /// while more than one picture is.
    pub(super) panel_open: bool,
    /// The variables of B, C and D (always three, whether shown or not).
    pub(super) values: Vec<Values>,
    /// Show the FLIP difference of A and B, and its last result.
    pub(super) difference: bool,
    pub(super) flip: Option<(crate::golden::FlipStats, egui::TextureHandle)>,
}

impl Default for Split {
    fn default() -> Split {
        Split { panel_open: true, values: vec![Values::new(); MAX_PANELS - 1], difference: false, flip: None }
    }
}

/// Where the script is.
#[derive(Default)]
pub(super) struct Scripting {
    /// The commands still to run, and whether there was a script at all.
    pub(super) steps: VecDeque<Step>,
    pub(super) scripted: bool,
    /// Frames drawn for the current `frames` command.
    pub(super) frames: u32,
    /// When the current `wait` began.
    pub(super) wait_started: Option<Instant>,
    /// A screenshot the script asked for (the whole window?): taken this frame, then the
    /// command is done.
    pub(super) shot: Option<(Output, bool)>,
    /// The count of reloads when the last command finished.
    pub(super) reload_mark: u32,
}

/// The window's size unless told or the screen is smaller.
pub(super) const DEFAULT_WIDTH: u32 = 1280;
pub(super) const DEFAULT_HEIGHT: u32 = 720;

/// Where each of `panels` pictures goes in a 3D view at `x`, `y` (from the bottom), `w` ×
/// `h`, as (x, y from the bottom, width, height): the whole view for one, two halves side
/// by side for two, a 2 × 2 grid (A B over C D) for three or four. All have one size (an
/// odd row or column is left out), so one camera frames them all alike.
pub(super) fn cells((x, y, w, h): (u32, u32, u32, u32), panels: usize) -> Vec<(u32, u32, u32, u32)> {
    match panels {
        0 | 1 => vec![(x, y, w, h)],
        // Even widths and heights, so that every panel starts on an even pixel as the
        // view does (see the view's rectangle in `draw`).
        2 => {
            let cw = (w / 2) & !1;
            vec![(x, y, cw, h), (x + cw, y, cw, h)]
        }
        n => {
            // Rows from the top edge: an odd row left out is the bottom one.
            let (cw, ch) = ((w / 2) & !1, (h / 2) & !1);
            let (top, bottom) = (y + h - ch, y + h - 2 * ch);
            [(x, top), (x + cw, top), (x, bottom), (x + cw, bottom)]
                .into_iter()
                .take(n.min(MAX_PANELS))
                .map(|(cx, cy)| (cx, cy, cw, ch))
                .collect()
        }
    }
}

/// The shape (width / height) of one picture in a 3D view `w` × `h` showing `panels`.
pub(super) fn picture_aspect((w, h): (u32, u32), panels: usize) -> f32 {
    let (_, _, cw, ch) = cells((0, 0, w, h), panels)[0];
    cw as f32 / ch.max(1) as f32
}

/// The panels' techniques with their variables, A first: A's are the workspace panel's,
/// the others' the side panel's.
pub(super) fn panels<'a>(
    a: &'a LiveEffect,
    others: &'a [LiveEffect],
    values: &'a Values,
    split: &'a Split,
) -> impl Iterator<Item = (&'a LiveEffect, &'a Values)> {
    std::iter::once((a, values)).chain(others.iter().zip(&split.values))
}

/// A panel's letter: A for the workspace panel's technique, then B, C, D.
pub(super) fn panel_letter(k: usize) -> char {
    crate::picture::letter(k.min(MAX_PANELS - 1))
}

impl App {
    /// [`picture_aspect`] of the 3D view as the last frame measured it (1 before that).
    pub(super) fn view_aspect(&self) -> f32 {
        let panels = self.live.as_ref().map_or(1, |l| 1 + l.others.len());
        self.view_rect.map_or(1.0, |(_, _, w, h)| picture_aspect((w, h), panels))
    }

    pub(super) fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    pub(super) fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let (width, height) = match self.show.size {
            Some(n) => (n, n),
            None => {
                // 1280 × 720, or the screen less room for its bars when that is smaller.
                let screen = event_loop.primary_monitor().map(|m| m.size());
                let fit = |want: u32, have: Option<u32>| {
                    have.map_or(want, |h| want.min(h.saturating_sub(80).max(320)))
                };
                (fit(DEFAULT_WIDTH, screen.map(|s| s.width)), fit(DEFAULT_HEIGHT, screen.map(|s| s.height)))
            }
        };
        let attributes = Window::default_attributes()
            .with_title(title(&self.show.effect))
            .with_inner_size(PhysicalSize::new(width, height));
        let windowed = Windowed::open(event_loop, attributes)?;
        let mut renderer = Renderer::new(windowed.gl.clone());
        let s = &self.show;
        let opened = s.effect.origin.as_ref().map(PathBuf::from).unwrap_or_else(|| s.effect.dir());
        let mut effect =
            LiveEffect::open_mode(&mut renderer, &opened, &s.material, &s.mesh, &s.values, self.mode)?;
        effect.on_change(self.wake.clone());
        if let Some(e) = effect.watch_error() {
            eprintln!("relieflab show: {}", crate::files::shown(e));
        }
        let egui = egui_glow::EguiGlow::new(event_loop, windowed.gl.glow(), None, None, true);
        windowed.window().request_redraw();
        let others = s
            .split
            .iter()
            .take(MAX_PANELS - 1)
            .map(|dir| self.open(&mut renderer, dir, &Values::new()))
            .collect::<Result<Vec<_>>>()?;
        let material_watch = Watch::new(&s.material.files(), Some(self.wake.clone()));
        self.live = Some(Live { effect, others, material_watch, egui, renderer, windowed });
        Ok(())
    }

    /// Opens a technique folder in the current output mode, following its files.
    pub(super) fn open(
        &self,
        renderer: &mut Renderer,
        dir: &std::path::Path,
        values: &Values,
    ) -> Result<LiveEffect> {
        let s = &self.show;
        let mut live = LiveEffect::open_mode(renderer, dir, &s.material, &s.mesh, values, self.mode)?;
        live.on_change(self.wake.clone());
        Ok(live)
    }

    /// Carries out what the panel (or the script) asked for.
    pub(super) fn apply(&mut self) -> Result<()> {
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
        // The other panels (B, C, D): opened on request, and again when the scene's
        // material, model or output mode changed; their values refreshed like A's.
        let current: Vec<PathBuf> = live.others.iter().map(|o| o.dir().to_owned()).collect();
        let listed = r.panels.is_some();
        let wanted = r.panels.unwrap_or_else(|| current.clone());
        let mut old: Vec<Option<LiveEffect>> =
            std::mem::take(&mut live.others).into_iter().map(Some).collect();
        for (k, dir) in wanted.into_iter().take(MAX_PANELS - 1).enumerate() {
            let values = &self.split.values[k];
            let kept =
                old.get_mut(k).filter(|o| o.as_ref().is_some_and(|o| o.dir() == dir) && !scene_changed);
            let panel = match kept.and_then(Option::take) {
                Some(mut o) => {
                    if r.panel_values[k] || listed {
                        if let Err(e) = live.renderer.refresh(&mut o.prepared, &self.show.material, values) {
                            self.status = e.to_string();
                        }
                    }
                    Ok(o)
                }
                None => self.open(&mut live.renderer, &dir, values),
            };
            match panel {
                Ok(o) => {
                    self.split.values[k] = LiveEffect::keep_values(o.effect(), values);
                    live.others.push(o);
                }
                // What did not open keeps its old picture where it had one.
                Err(e) => {
                    self.status = e.to_string();
                    if let Some(o) = old.get_mut(k).and_then(Option::take) {
                        live.others.push(o);
                    }
                }
            }
        }
        for (k, o) in live.others.iter_mut().enumerate() {
            let s = &self.show;
            if let Some(Err(m)) = o.poll(&mut live.renderer, &s.material, &s.mesh, &self.split.values[k]) {
                eprintln!(
                    "relieflab show ({}): {}",
                    panel_letter(k + 1),
                    crate::files::shown(&m.to_string())
                );
            }
        }
        self.live = Some(live);
        Ok(())
    }

    pub(super) fn redraw_soon(&self) {
        if let Some(live) = &self.live {
            live.windowed.window().request_redraw();
        }
    }
}
