//! The panels: the technique, material, model and view pickers, the variables' sliders,
//! the split view's controls, the light's marker.

use std::path::PathBuf;

use crate::effect::{Effect, VariableKind};
use crate::render::{OutputMode, Scene, Values};

use super::*;

/// Draws the workspace panel, noting what it asks for in `requests`.
#[allow(clippy::too_many_arguments)]
pub(super) fn panel(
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
    (panel_open, panels, inspect_on): (&mut bool, usize, &mut bool),
) {
    let label_of = |m: OutputMode| m.title();
    let screen = ui.ctx().content_rect();
    // The top bar: the panels open and close here, the split turns on and off.
    egui::Panel::top("bar").show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.toggle_value(panel_open, "Workspace");
            let mut on = panels > 1;
            if ui
                .toggle_value(&mut on, "Side by side")
                .on_hover_text("A | B; add C and D in the side panel")
                .changed()
            {
                requests.panels = Some(if on { vec![effect.dir()] } else { Vec::new() });
            }
            ui.toggle_value(inspect_on, "Inspect")
                .on_hover_text("click a pixel: its ray as the shader traced it, every panel's on one plot");
            ui.separator();
            ui.strong(&effect.name);
            ui.label(format!("— {} on {} / {}", label_of(mode), show.material.name, show.mesh.name));
        });
    });
    if let Some(message) = error {
        // Resizable (drag its top edge), scrolled to the marked line of the excerpt.
        egui::Panel::bottom("errors")
            .resizable(true)
            .default_size((screen.height() * 0.3).clamp(120.0, 320.0))
            .max_size(screen.height() * 0.6)
            .show(ui, |ui| {
                ui.colored_label(
                    egui::Color32::from_rgb(255, 110, 110),
                    "Shader or manifest error (the last good program keeps drawing):",
                );
                egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
                    for line in message.lines() {
                        let response = ui.monospace(line);
                        if line.starts_with('>') {
                            response.scroll_to_me(Some(egui::Align::Center));
                        }
                    }
                });
            });
    }
    if error.is_none() && !effect.warnings.is_empty() {
        // The student's mistakes that do not stop the program (a variable no shader
        // declares), shown after every reload until they are fixed.
        egui::Panel::bottom("warnings").resizable(true).show(ui, |ui| {
            ui.colored_label(egui::Color32::from_rgb(255, 200, 90), "Warnings:");
            egui::ScrollArea::vertical().max_height(screen.height() * 0.25).show(ui, |ui| {
                for w in &effect.warnings {
                    ui.monospace(w);
                }
            });
        });
    }
    if !*panel_open {
        return;
    }
    // At most a quarter of the window's width, so the 3D view keeps most of it.
    // A fixed share of the window (it does not grow with its contents, so the 3D view
    // keeps its size from frame to frame); ☰ closes it.
    let width = (screen.width() * 0.19).clamp(170.0, 250.0);
    egui::Panel::left("workspace").resizable(false).exact_size(width).show(ui, |ui| {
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
            // The short name when closed (the panel is narrow), the titles in the list.
            egui::ComboBox::from_label("view").selected_text(mode.name()).show_ui(ui, |ui| {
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
pub(super) fn light_marker(ui: &egui::Ui, scene: &Scene, view: egui::Rect) {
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

/// The side-by-side view: B's, C's and D's techniques (or A's again) each with its own
/// variables, a panel added or removed, and the FLIP difference of A and B.
pub(super) fn split_panel(
    ui: &mut egui::Ui,
    menu: &Menu,
    others: &[&Effect],
    split: &mut Split,
    requests: &mut Requests,
) {
    // Only while there is more than A (the top bar turns it on).
    if others.is_empty() {
        return;
    }
    let dirs: Vec<PathBuf> = others.iter().map(|e| e.dir()).collect();
    let screen = ui.ctx().content_rect();
    let width = (screen.width() * 0.15).clamp(160.0, 200.0);
    egui::Panel::right("split").resizable(false).exact_size(width).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.strong("Side by side: one camera and light");
            ui.small("Each panel starts as A's technique with its own variables: parameter sets, or pick another technique.");
            for (k, b) in others.iter().enumerate() {
                let letter = panel_letter(k + 1);
                ui.separator();
                // The picker as wide as the panel, the remove button on its own line.
                let picker = egui::ComboBox::from_id_salt(("panel", k))
                    .width(ui.available_width() - 8.0)
                    .selected_text(format!("{letter}: {}", b.id));
                picker.show_ui(ui, |ui| {
                    for (label, dir) in &menu.techniques {
                        if ui.selectable_label(*dir == dirs[k], label).clicked() && *dir != dirs[k] {
                            let mut wanted = dirs.clone();
                            wanted[k] = dir.clone();
                            requests.panels = Some(wanted);
                        }
                    }
                });
                let values = &mut split.values[k];
                egui::CollapsingHeader::new(format!("{letter}'s variables")).id_salt(("vars", k)).default_open(others.len() == 1).show(ui, |ui| {
                    for (name, editable) in b.editable() {
                        let mut value = values.get(name).cloned().unwrap_or_else(|| editable.default.clone());
                        if variable(ui, name, editable, &mut value).on_hover_text(&editable.doc).changed() {
                            values.insert(name.to_owned(), value);
                            requests.panel_values[k] = true;
                        }
                    }
                    if ui.button(format!("Reset {letter} to defaults")).clicked() {
                        values.clear();
                        requests.panel_values[k] = true;
                    }
                });
                if ui.small_button(format!("Remove {letter}")).clicked() {
                    let mut wanted = dirs.clone();
                    wanted.remove(k);
                    // The panels after it move up with their variables.
                    split.values.remove(k);
                    split.values.push(Values::new());
                    requests.panels = Some(wanted);
                }
            }
            if others.len() < MAX_PANELS - 1 {
                ui.separator();
                if ui.button(format!("Add panel {}", panel_letter(others.len() + 1))).clicked() {
                    let mut wanted = dirs.clone();
                    wanted.push(dirs[dirs.len() - 1].clone());
                    requests.panels = Some(wanted);
                }
            }
            ui.separator();
            ui.checkbox(&mut split.difference, "difference (FLIP, A vs B)");
            if let (true, Some((stats, texture))) = (split.difference, &split.flip) {
                ui.label(format!("FLIP mean {:.4}, p99 {:.4}", stats.mean, stats.p99));
                let width = ui.available_width();
                let size = texture.size_vec2();
                ui.image((texture.id(), egui::vec2(width, width * size.y / size.x.max(1.0))));
                flip_scale(ui, width);
            }
        });
    });
}

/// The FLIP map's colour scale under it: magma from 0 (same) to 1 (most different).
fn flip_scale(ui: &mut egui::Ui, width: f32) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 12.0), egui::Sense::hover());
    let painter = ui.painter();
    let steps = 64;
    for i in 0..steps {
        let t = (i as f32 + 0.5) / steps as f32;
        let c = crate::golden::magma(t);
        let x0 = rect.left() + rect.width() * i as f32 / steps as f32;
        let x1 = rect.left() + rect.width() * (i + 1) as f32 / steps as f32;
        let r = egui::Rect::from_min_max(egui::pos2(x0, rect.top()), egui::pos2(x1 + 0.5, rect.bottom()));
        painter.rect_filled(r, 0.0, egui::Color32::from_rgb(c[0], c[1], c[2]));
    }
    ui.horizontal(|ui| {
        ui.small("0 same");
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| ui.small("1 different"));
    });
}

/// What the panel asked for this frame, applied after it is drawn.
#[derive(Default)]
pub(super) struct Requests {
    pub(super) technique: Option<PathBuf>,
    /// The other panels' techniques (B, C, D) as they should now be: empty turns the
    /// side-by-side view off.
    pub(super) panels: Option<Vec<PathBuf>>,
    /// Which of B, C, D had a variable changed.
    pub(super) panel_values: [bool; MAX_PANELS - 1],
    pub(super) material: Option<String>,
    pub(super) model: Option<String>,
    pub(super) values: bool,
    pub(super) screenshot: bool,
    /// Another output mode for the 3D view.
    pub(super) mode: Option<OutputMode>,
    /// The material's files changed on disk and it was loaded again.
    pub(super) material_reloaded: bool,
}
