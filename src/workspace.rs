//! What the workspace offers and its widgets, shared by its two windows — the desktop viewer
//! (`relieflab show`) and the browser build (`web/`): the menu of techniques, materials and
//! models, and each editable variable's widget. egui only (feature `ui`), nothing native.

use std::path::PathBuf;

use crate::assets;
use crate::effect::{catalog, Effect, Value, ValueType};

/// One editable variable's widget, by its type, within its manifest range.
pub fn variable(
    ui: &mut egui::Ui,
    name: &str,
    e: &crate::effect::Editable,
    value: &mut Value,
) -> egui::Response {
    let range = |v: &Option<Value>, fallback: f32| v.as_ref().map(|v| v.as_f32()).unwrap_or(fallback);
    match (e.ty, value) {
        // The name above its slider, so that a narrow panel cuts neither.
        (ValueType::Float, Value::Float(f)) => {
            ui.label(name);
            ui.add(egui::Slider::new(f, range(&e.min, 0.0)..=range(&e.max, 1.0)))
        }
        (ValueType::Int, Value::Int(i)) => {
            let (lo, hi) = (range(&e.min, 0.0) as i32, range(&e.max, 64.0) as i32);
            ui.label(name);
            ui.add(egui::Slider::new(i, lo..=hi))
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

/// What the panel offers: the catalog in the thesis's order, the built-in media.
pub struct Menu {
    /// (label, technique folder).
    pub techniques: Vec<(String, PathBuf)>,
    pub materials: Vec<String>,
    pub models: Vec<String>,
}

/// The catalog in the thesis's order and the built-in media.
pub fn menu() -> Menu {
    let mut techniques = Vec::new();
    if let Ok(glsl) = crate::effect::catalog::glsl_dir() {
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
