//! The ray inspector in the window: in inspect mode (the top bar's *Inspect*, or the
//! script's `inspect X,Y`) a click on the 3D view picks a pixel; the plot of that pixel's
//! ray — every panel's technique on one plot, as `relieflab inspect --with` draws it —
//! shows in a panel of its own and is drawn again whenever what it depends on changes (a
//! slider, the camera, the light, a technique, a reload).

use anyhow::Result;

use super::*;
use crate::inspect::Inspection;

/// The inspector's state.
#[derive(Default)]
pub(super) struct Inspecting {
    /// Whether clicks pick a pixel (orbiting is a drag, so both still work).
    pub(super) on: bool,
    /// The pixel picked, from the top-left corner of a panel (all panels share it).
    pub(super) pixel: Option<(u32, u32)>,
    /// What the last plot was drawn for; a new one is drawn when it changes.
    key: String,
    /// The plot as a texture, its summary lines, or why there is none.
    pub(super) plot: Option<(egui::TextureHandle, Vec<String>)>,
    pub(super) message: Option<String>,
}

impl App {
    /// A click at `cursor` (window pixels from the top-left): the pixel under it in its
    /// panel, when inspecting.
    pub(super) fn pick(&mut self, (cx, cy): (f64, f64)) {
        if !self.inspecting.on {
            return;
        }
        let Some(live) = &self.live else { return };
        let h = live.windowed.window().inner_size().height;
        let (cx, cy) = (cx.max(0.0) as u32, cy.max(0.0) as u32);
        for &(x, y, w, ch) in &self.cells {
            let top = h.saturating_sub(y + ch);
            if (x..x + w).contains(&cx) && (top..top + ch).contains(&cy) {
                self.inspecting.pixel = Some((cx - x, cy - top));
                self.redraw_soon();
                return;
            }
        }
    }

    /// Draws the plot again when the pixel or anything that changes its ray changed.
    pub(super) fn update_inspection(&mut self) {
        let (Some(pixel), true) = (self.inspecting.pixel, self.inspecting.on) else {
            self.inspecting.plot = None;
            self.inspecting.message = None;
            return;
        };
        let Some(&(_, _, w, h)) = self.cells.first() else { return };
        // The float views draw their picture above a legend.
        let h = if self.mode.is_float() { h.saturating_sub(crate::picture::LEGEND) } else { h };
        let live = self.live.as_ref().expect("open");
        let s = &self.show;
        let key = format!(
            "{pixel:?} {w}x{h} {:?} {:?} {} {:?} {:?} {} {} {} {}",
            s.scene.camera,
            s.scene.light,
            s.scene.time,
            s.values,
            self.split.values,
            live.effect.dir().display(),
            live.others.iter().map(|o| o.dir().display().to_string()).collect::<Vec<_>>().join(","),
            s.material.revision,
            self.reloads
        );
        if key == self.inspecting.key {
            return;
        }
        self.inspecting.key = key;
        match self.inspect_now(pixel, (w, h)) {
            Ok((image, lines)) => {
                let live = self.live.as_ref().expect("open");
                let size = [image.width() as usize, image.height() as usize];
                let colours = egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw());
                let texture = live.egui.egui_ctx.load_texture("ray", colours, egui::TextureOptions::LINEAR);
                self.inspecting.plot = Some((texture, lines));
                self.inspecting.message = None;
            }
            Err(e) => {
                self.inspecting.plot = None;
                self.inspecting.message = Some(e.to_string());
            }
        }
    }

    /// Probes every panel's technique at `pixel` of a picture `size` and plots them.
    fn inspect_now(
        &mut self,
        pixel: (u32, u32),
        size: (u32, u32),
    ) -> Result<(image::RgbaImage, Vec<String>)> {
        if pixel.0 >= size.0 || pixel.1 >= size.1 {
            anyhow::bail!("the pixel {},{} is outside the picture ({}x{})", pixel.0, pixel.1, size.0, size.1);
        }
        let live = self.live.as_mut().expect("open");
        let s = &self.show;
        let mut inspections: Vec<Inspection> = Vec::new();
        for (panel, values) in super::app::panels(&live.effect, &live.others, &s.values, &self.split) {
            let effect = panel.effect();
            // Only the techniques that report their fetches (bump mapping has none).
            if !crate::render::probe::probed_by(effect) {
                continue;
            }
            let i = crate::inspect::inspect(
                &mut live.renderer,
                effect,
                &s.material,
                &s.mesh,
                &s.scene,
                values,
                size,
                pixel,
            )?;
            inspections.push(i);
        }
        if inspections.is_empty() {
            anyhow::bail!("no technique shown reports its fetches (the ray tracers do; bump and texture mapping trace none)");
        }
        if inspections[0].probed.ray.is_none() {
            anyhow::bail!("nothing is drawn at pixel {},{}: click on the surface", pixel.0, pixel.1);
        }
        let title = crate::inspect::title(&inspections, Some(pixel));
        let image = crate::inspect::plot(&inspections, &title, (900, 420))?;
        let lines = inspections.iter().map(|i| i.summary()).collect();
        Ok((image, lines))
    }
}

/// The inspector's panel at the bottom: the plot, its summary, or why there is none.
pub(super) fn inspect_panel(ui: &mut egui::Ui, inspecting: &Inspecting) {
    if !inspecting.on {
        return;
    }
    let screen = ui.ctx().content_rect();
    egui::Panel::bottom("inspect")
        .resizable(true)
        .default_size((screen.height() * 0.35).clamp(140.0, 420.0))
        .show(ui, |ui| {
            match (&inspecting.plot, &inspecting.message, inspecting.pixel) {
                (Some((texture, lines)), _, _) => {
                    for line in lines {
                        ui.small(line);
                    }
                    let size = texture.size_vec2();
                    let avail = ui.available_size();
                    let k = (avail.x / size.x).min(avail.y / size.y).clamp(0.1, 2.0);
                    ui.image((texture.id(), size * k));
                }
                (None, Some(message), _) => {
                    ui.colored_label(egui::Color32::from_rgb(255, 180, 90), message);
                }
                (None, None, _) => {
                    ui.label("Inspect: click a pixel of the 3D view to see its ray as the shader traced it (drag still orbits).");
                }
            }
        });
}
