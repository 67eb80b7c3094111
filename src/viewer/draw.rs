//! One frame of the window, in stages: the frame's inputs (the clock, files changed on
//! disk, the mouse), the 3D view (one technique, or A | B with one camera and light), what
//! is read back of it (screenshots, the FLIP difference), the panel, and the end of the
//! frame (the window screenshot, the swap, the next redraw).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use image::RgbaImage;
use winit::event_loop::ActiveEventLoop;

use super::*;
use crate::assets::Material;
use crate::effect::{Effect, VariableKind};
use crate::files::{Format, Output};
use crate::gl::framebuffer::read_default_rgba8;

/// The window and the 3D view's place in it this frame.
struct Layout {
    /// The window's size in pixels.
    w: u32,
    h: u32,
    /// The 3D view: x, y from the bottom, width, height.
    view: (u32, u32, u32, u32),
    /// Each panel's place (x, y from the bottom, width, height): A, then B, C, D.
    cells: Vec<(u32, u32, u32, u32)>,
}

impl App {
    pub(super) fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        // The script's commands for this frame, carried out before it is drawn.
        self.step_script()?;
        self.apply()?;
        let Some(animating) = self.begin_frame() else {
            return Ok(());
        };
        let layout = self.layout();
        let debug = self.draw_view(&layout);
        self.cells = layout.cells.clone();
        self.update_inspection();
        self.timing.tick();
        let s = &self.show;
        let last = (s.frames > 0 && self.timing.frames >= s.frames)
            || (self.script.scripted && self.script.steps.is_empty());
        let wanted = std::mem::take(&mut self.requests.screenshot);
        let script_view = matches!(self.script.shot, Some((_, false)));
        let shot = (last && s.screenshot.is_some()) || wanted || script_view;
        // What each half shows, as images: for the difference map and the screenshots
        // (the 3D view alone: read before the panel is painted).
        let pictures = if (self.split.difference && layout.cells.len() >= 2) || shot {
            self.pictures(&layout, &debug)
        } else {
            Vec::new()
        };
        self.difference(&pictures);
        if shot {
            self.screenshot(&layout, &pictures, last, script_view)?;
        }
        self.debug_pictures(&layout, &debug);
        let requests = self.paint_panel(&layout);
        self.end_frame(&layout, last, requests)?;
        let live = self.live.as_ref().expect("live");
        if last {
            event_loop.exit();
        } else if self.show.frames > 0
            || self.script.scripted
            || animating
            || live.egui.egui_ctx.has_requested_repaint()
        {
            live.windowed.window().request_redraw();
        }
        Ok(())
    }

    /// The frame's inputs: the clock, a material or a shader changed on disk, the title.
    /// None before the window is open; else whether the picture animates.
    fn begin_frame(&mut self) -> Option<bool> {
        let live = self.live.as_mut()?;
        let s = &mut self.show;
        // The clock, for techniques that read Time0_X (they animate: redraw continuously).
        let animated = |e: &Effect| {
            e.variables.iter().any(|v| matches!(v.kind, VariableKind::Predefined(s) if s.follows_clock()))
        };
        let animating =
            s.clock && (animated(live.effect.effect()) || live.others.iter().any(|o| animated(o.effect())));
        if s.clock {
            s.scene.time = self.timing.started.elapsed().as_secs_f32();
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
                println!("relieflab show: {}", crate::files::shown(&self.status));
            }
            Some(Err(message)) => {
                eprintln!(
                    "relieflab show: {}\n(the last good program keeps drawing)",
                    crate::files::shown(&message.to_string())
                )
            }
            None => {}
        }
        live.windowed.window().set_title(&title(live.effect.effect()));
        Some(animating)
    }

    /// Where the 3D view goes: what the panels left free last frame (the whole window
    /// until then), halved for the split view; and RenderMonkey's mouse and frame-time
    /// variables for it.
    fn layout(&mut self) -> Layout {
        let live = self.live.as_ref().expect("open");
        let size = live.windowed.window().inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        let (rx, ry, rw, rh) =
            self.view_rect.filter(|r| r.0 + r.2 <= w && r.1 + r.3 <= h).unwrap_or((0, 0, w, h));
        let s = &mut self.show;
        // The first frame measured the 3D view: frame the model for its shape (the
        // direction kept; a given distance kept), and again when the shape changes while
        // the camera is untouched.
        if self.view_rect.is_some() {
            let aspect = super::app::picture_aspect((rw, rh), 1 + live.others.len());
            let refit = match self.fitted {
                None => true,
                Some((a, c)) => c == s.scene.camera && (a - aspect).abs() > 1e-4 * aspect,
            };
            if refit {
                let distance = s.scene.camera.distance;
                let mut fitted = s.scene.camera.fit(&s.mesh, aspect);
                if s.distance_given {
                    fitted.distance = distance;
                }
                s.scene.camera = fitted;
                self.fitted = Some((aspect, fitted));
            }
        }
        // The cursor from the picture's top-left corner, the buttons held, the smoothed
        // frame time.
        let (cx, cy) = self.pointer.cursor;
        s.scene.mouse = crate::render::Mouse {
            x: cx as f32 - rx as f32,
            y: cy as f32 - h.saturating_sub(ry + rh) as f32,
            buttons: self.pointer.buttons,
        };
        if self.timing.frame_ms > 0.0 {
            s.scene.frame_time = self.timing.frame_ms / 1000.0;
        }
        let cells = super::app::cells((rx, ry, rw, rh), 1 + live.others.len());
        Layout { w, h, view: (rx, ry, rw, rh), cells }
    }

    /// Draws each half. Float debug views (steps, hit depth) are drawn offscreen and come
    /// back as pictures with their scale; the others draw straight into the window.
    fn draw_view(&mut self, layout: &Layout) -> Vec<RgbaImage> {
        let live = self.live.as_mut().expect("open");
        let (w, h) = (layout.w, layout.h);
        let gl = live.windowed.gl.clone();
        // SAFETY: drawing into the window's own framebuffer.
        unsafe {
            use glow::HasContext;
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.viewport(0, 0, w as i32, h as i32);
            gl.clear_color(0.1, 0.1, 0.11, 1.0);
            gl.stencil_mask(0xff);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
        }
        let mut debug = Vec::new();
        // The debug outputs of every panel, drawn first and then pictured on one scale.
        let mut floats: Vec<(String, crate::render::FloatImage)> = Vec::new();
        let shown = super::app::panels(&live.effect, &live.others, &self.show.values, &self.split);
        for (k, (&(x, y, cw, ch), (l, values))) in layout.cells.iter().zip(shown).enumerate() {
            let cw = cw.max(1);
            let scene = &self.show.scene;
            let drawn = if self.mode.is_float() {
                let height = ch.saturating_sub(crate::picture::LEGEND).max(1);
                live.renderer.draw_float(&l.prepared, scene, values, (cw, height)).map(|image| {
                    let letter = if layout.cells.len() > 1 {
                        format!("{}: ", super::app::panel_letter(k))
                    } else {
                        String::new()
                    };
                    floats.push((format!("{letter}{}: {}", l.effect().id, self.mode.quantity()), image));
                })
            } else {
                // SAFETY: viewport and scissor on the window's framebuffer.
                unsafe {
                    use glow::HasContext;
                    gl.viewport(x as i32, y as i32, cw as i32, ch as i32);
                    gl.scissor(x as i32, y as i32, cw as i32, ch as i32);
                    gl.enable(glow::SCISSOR_TEST);
                }
                live.renderer.draw(&l.prepared, scene, values, cw, ch)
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
        let top = crate::picture::shared_top(self.mode, floats.iter().map(|(_, i)| i));
        for (title, image) in &floats {
            debug.push(crate::picture::picture_on_scale(self.mode, image, title, top));
        }
        debug
    }

    /// What each panel shows as an image: the debug pictures, or the window's pixels.
    fn pictures(&self, layout: &Layout, debug: &[RgbaImage]) -> Vec<RgbaImage> {
        if debug.len() == layout.cells.len() {
            return debug.to_vec();
        }
        let live = self.live.as_ref().expect("open");
        let (w, h) = (layout.w, layout.h);
        let pixels = read_default_rgba8(&live.windowed.gl, w, h);
        let full = RgbaImage::from_raw(w, h, pixels).expect("size matches");
        layout
            .cells
            .iter()
            .map(|&(x, y, cw, ch)| image::imageops::crop_imm(&full, x, h - (y + ch), cw, ch).to_image())
            .collect()
    }

    /// The FLIP difference of A and B, when asked for, as a texture for the panel.
    fn difference(&mut self, pictures: &[RgbaImage]) {
        let live = self.live.as_ref().expect("open");
        if let ([a, b, ..], true) = (pictures, self.split.difference) {
            let b = if b.dimensions() == a.dimensions() {
                b.clone()
            } else {
                image::imageops::resize(b, a.width(), a.height(), image::imageops::FilterType::Nearest)
            };
            let (stats, map) = crate::golden::flip(a, &b);
            let size = [map.width() as usize, map.height() as usize];
            let image = egui::ColorImage::from_rgb(size, map.as_raw());
            let texture = live.egui.egui_ctx.load_texture("flip", image, egui::TextureOptions::LINEAR);
            self.split.flip = Some((stats, texture));
        } else if !self.split.difference || live.others.is_empty() {
            self.split.flip = None;
        }
    }

    /// Writes the 3D view (every panel) where the command line, the script or the panel
    /// asked. A failed write ends the run when it was the last frame's or the script's.
    fn screenshot(
        &mut self,
        layout: &Layout,
        pictures: &[RgbaImage],
        last: bool,
        script_view: bool,
    ) -> Result<()> {
        let (rx, ry, rw, rh) = layout.view;
        let mut view = RgbaImage::new(rw, rh);
        for (picture, &(x, y, _, ch)) in pictures.iter().zip(&layout.cells) {
            image::imageops::replace(&mut view, picture, (x - rx) as i64, ((ry + rh) - (y + ch)) as i64);
        }
        let output = match (&self.show.screenshot, last, &self.script.shot) {
            (_, _, Some((o, false))) => Ok(o.clone()),
            (Some(o), true, _) => Ok(o.clone()),
            _ => {
                self.screenshots += 1;
                Output::check(&PathBuf::from(format!("screenshot-{}.png", self.screenshots)), &[Format::Png])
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
        Ok(())
    }

    /// The debug pictures as egui textures, each in its panel's place.
    fn debug_pictures(&mut self, layout: &Layout, debug: &[RgbaImage]) {
        let live = self.live.as_ref().expect("open");
        let ppp = live.egui.egui_ctx.pixels_per_point();
        self.debug_pictures = debug
            .iter()
            .zip(&layout.cells)
            .enumerate()
            .map(|(k, (picture, &(x, y, cw, ch)))| {
                let size = [picture.width() as usize, picture.height() as usize];
                let image = egui::ColorImage::from_rgba_unmultiplied(size, picture.as_raw());
                let texture = live.egui.egui_ctx.load_texture(
                    format!("debug-{k}"),
                    image,
                    egui::TextureOptions::NEAREST,
                );
                let min = egui::pos2(x as f32 / ppp, (layout.h - (y + ch)) as f32 / ppp);
                (egui::Rect::from_min_size(min, egui::vec2(cw as f32 / ppp, ch as f32 / ppp)), texture)
            })
            .collect();
    }

    /// Paints the panels over the window and measures what they leave for the 3D view;
    /// returns what they asked for.
    fn paint_panel(&mut self, layout: &Layout) -> Requests {
        let live = self.live.as_mut().expect("open");
        let (_, _, rw, rh) = layout.view;
        let mut requests = Requests::default();
        let (menu, status, frame_ms, mode) = (&self.menu, &self.status, self.timing.frame_ms, self.mode);
        let window = live.windowed.window();
        let error = live.effect.error.clone().or_else(|| live.others.iter().find_map(|o| o.error.clone()));
        let effect = live.effect.effect();
        let others: Vec<&Effect> = live.others.iter().map(|o| o.effect()).collect();
        let split = &mut self.split;
        let debug_pictures = &self.debug_pictures;
        let inspecting = &self.inspecting;
        let mut inspect_on = inspecting.on;
        let s = &mut self.show;
        let mut central = egui::Rect::NOTHING;
        let mut ppp = 1.0;
        live.egui.run(window, |ui| {
            let open = (&mut split.panel_open, 1 + others.len(), &mut inspect_on);
            panel(
                ui,
                menu,
                effect,
                s,
                &mut requests,
                status,
                frame_ms,
                error.as_deref(),
                (rw, rh),
                mode,
                open,
            );
            split_panel(ui, menu, &others, split, &mut requests);
            inspect_panel(ui, inspecting);
            central = ui.available_rect_before_wrap();
            ppp = ui.ctx().pixels_per_point();
            let painter = ui.ctx().layer_painter(egui::LayerId::background());
            for (rect, texture) in debug_pictures {
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(texture.id(), *rect, uv, egui::Color32::WHITE);
            }
            light_marker(ui, &s.scene, central);
            // The inspector's pixel, marked in every panel.
            if let (true, Some((px, py))) = (inspecting.on, inspecting.pixel) {
                for &(x, y, _, ch) in &layout.cells {
                    let top = layout.h.saturating_sub(y + ch);
                    let centre = egui::pos2((x + px) as f32 / ppp + 0.5, (top + py) as f32 / ppp + 0.5);
                    let stroke = egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 230, 60));
                    for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
                        let from = centre + egui::vec2(dx * 5.0, dy * 5.0);
                        let to = centre + egui::vec2(dx * 14.0, dy * 14.0);
                        painter.line_segment([from, to], stroke);
                    }
                }
            }
            // Each panel named in its corner: A is the workspace panel's, B, C, D the side
            // panel's.
            if layout.cells.len() > 1 {
                for (k, &(x, y, _, ch)) in layout.cells.iter().enumerate() {
                    let id = if k == 0 { &effect.id } else { &others[k - 1].id };
                    let top = (layout.h - (y + ch)) as f32 / ppp;
                    let pos = egui::pos2(x as f32 / ppp + 8.0, top + 6.0);
                    let text = format!("{}: {id}", super::app::panel_letter(k));
                    let font = egui::FontId::proportional(18.0);
                    let galley = painter.layout_no_wrap(text, font, egui::Color32::WHITE);
                    let rect = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
                    painter.rect_filled(rect, 4.0, egui::Color32::from_black_alpha(160));
                    painter.galley(pos, galley, egui::Color32::WHITE);
                }
            }
        });
        live.egui.paint(window);
        if inspect_on != self.inspecting.on {
            self.inspecting.on = inspect_on;
            self.status = if inspect_on { "inspect: click a pixel".into() } else { String::new() };
        }
        let (w, h) = (layout.w, layout.h);
        if central.is_positive() {
            let x0 = (central.min.x * ppp).round().max(0.0) as u32;
            let x1 = ((central.max.x * ppp).round() as u32).min(w);
            let y0 = (central.min.y * ppp).round().max(0.0) as u32;
            let y1 = ((central.max.y * ppp).round() as u32).min(h);
            // The left and bottom edges on even pixels: llvmpipe shades in 2 × 2 quads
            // aligned to the window, so a picture that starts on an odd pixel takes its
            // derivatives (the texture's level of detail) from other pixel pairs than the
            // same picture offscreen.
            let x0 = (x0 + 1) & !1;
            let bottom = (h.saturating_sub(y1) + 1) & !1;
            if x1 > x0 + 16 && h.saturating_sub(bottom) > y0 + 16 {
                // Even sizes too, so that every panel of a split or grid starts on an
                // even pixel (an odd row or column at the top or right stays background).
                let (vw, vh) = ((x1 - x0) & !1, (h - bottom - y0) & !1);
                self.view_rect = Some((x0, bottom, vw, vh));
            }
        }
        requests
    }

    /// The whole window's screenshot when asked for, the swap, and what the panel asked.
    fn end_frame(&mut self, layout: &Layout, last: bool, mut requests: Requests) -> Result<()> {
        let live = self.live.as_ref().expect("open");
        let whole = match (&self.script.shot, last, &self.show.window_screenshot) {
            (Some((o, true)), _, _) => Some(o.clone()),
            (_, true, Some(o)) => Some(o.clone()),
            _ => None,
        };
        if let Some(o) = whole {
            let pixels = read_default_rgba8(&live.windowed.gl, layout.w, layout.h);
            o.write_png(&RgbaImage::from_raw(layout.w, layout.h, pixels).expect("size matches"))?;
            println!("wrote {}", o.path().display());
        }
        live.windowed.swap()?;
        if self.script.shot.take().is_some() {
            self.finish_step();
        }
        requests.material_reloaded = self.requests.material_reloaded;
        requests.screenshot |= self.requests.screenshot;
        self.requests = requests;
        self.apply()
    }
}

impl Timing {
    /// One more frame drawn: its count, and the smoothed frame time.
    fn tick(&mut self) {
        self.frames += 1;
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.frame_ms = 0.9 * self.frame_ms + 0.1 * (now - t).as_secs_f32() * 1000.0;
        }
        self.last_frame = Some(now);
    }
}
