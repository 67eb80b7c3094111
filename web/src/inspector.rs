//! The ray inspector in the page: one pixel's ray as the shaders traced it — every
//! height-map fetch the probe reported (`relieflab::inspect`), on the cross-section of the
//! relief along the ray's footprint (x in texels, depth downward), with the technique's
//! hit and the exact one. The desktop window and `relieflab inspect` draw the same
//! inspection with plotters.

use eframe::egui;
use relieflab::inspect::{kind_colour, Inspection};

/// Draws the cross-section of `inspections` (the first one's ray and relief; every one's
/// fetches, a marker shape each), `height` points tall.
pub fn cross_section(ui: &mut egui::Ui, inspections: &[Inspection], title: &str, height: f32) {
    ui.strong(title);
    for i in inspections {
        ui.small(i.summary());
    }
    let Some(first) = inspections.first() else { return };
    let Some(foot) = first.footprint() else {
        ui.label("Nothing was drawn at that pixel: no ray to show.");
        return;
    };
    let ((x0, x1), bottom) = relieflab::inspect::extent(inspections, &foot);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width(), height), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, egui::Color32::WHITE);
    let at = |x: f64, depth: f64| {
        egui::pos2(
            rect.left() + ((x - x0) / (x1 - x0)) as f32 * rect.width(),
            rect.top() + 6.0 + (depth / bottom) as f32 * (rect.height() - 12.0),
        )
    };
    // The polygon, and the relief below it: the exact bilinear depth along the footprint.
    painter.line_segment([at(x0, 0.0), at(x1, 0.0)], (1.0, egui::Color32::GRAY));
    if first.traces_material {
        let ground = egui::Color32::from_rgb(196, 170, 128);
        let n = rect.width().max(2.0) as usize;
        let profile: Vec<egui::Pos2> = (0..=n)
            .map(|k| {
                let x = x0 + (x1 - x0) * k as f64 / n as f64;
                at(x, first.field.sample(foot.uv_at(x)))
            })
            .collect();
        for p in profile.iter().step_by(2) {
            painter.line_segment([*p, egui::pos2(p.x, rect.bottom())], (2.0, ground.gamma_multiply(0.45)));
        }
        painter.add(egui::Shape::line(profile, (1.5, ground)));
    }
    // The view ray, from the polygon (depth 0) to depth 1 or the picture's edge.
    let end = (x1 / foot.length.max(1e-9)).min(bottom).min(1.0);
    painter.line_segment([at(0.0, 0.0), at(foot.length * end, end)], (2.0, egui::Color32::from_gray(40)));
    // The fetches, numbered in the first panel; a marker shape per panel.
    for (k, inspection) in inspections.iter().enumerate() {
        for (n, f) in inspection.probed.fetches.iter().enumerate() {
            let (r, g, b) = kind_colour(f.kind);
            let colour = egui::Color32::from_rgb(r, g, b);
            let p = at(foot.along(f.uv.as_dvec2()), f.ray_depth as f64);
            if k == 0 {
                painter.circle_filled(p, 4.0, colour);
            } else {
                painter.rect_filled(egui::Rect::from_center_size(p, egui::vec2(7.0, 7.0)), 0.0, colour);
            }
            if k == 0 && inspections.len() == 1 {
                let label = egui::FontId::proportional(10.0);
                painter.text(p + egui::vec2(4.0, -4.0), egui::Align2::LEFT_BOTTOM, n + 1, label, colour);
            }
        }
        // The technique's hit: a cross.
        if let Some((uv, depth)) = inspection.hit() {
            let p = at(foot.along(uv.as_dvec2()), depth as f64);
            let stroke = (2.0, egui::Color32::BLACK);
            painter.line_segment([p + egui::vec2(-6.0, -6.0), p + egui::vec2(6.0, 6.0)], stroke);
            painter.line_segment([p + egui::vec2(-6.0, 6.0), p + egui::vec2(6.0, -6.0)], stroke);
        }
    }
    // The exact first intersection: a ring.
    if let Some(t) = first.truth {
        let p = at(foot.along(t.uv), t.depth);
        painter.circle_stroke(p, 7.0, (2.0, egui::Color32::from_rgb(0, 150, 70)));
    }
    // The legend: each kind in its colour, then the hits.
    let mut x = rect.left() + 6.0;
    let y = rect.bottom() - 4.0;
    let font = egui::FontId::proportional(12.0);
    for kind in relieflab::render::FetchKind::ALL {
        let (r, g, b) = kind_colour(kind);
        let colour = egui::Color32::from_rgb(r, g, b);
        let drawn = painter.text(
            egui::pos2(x, y),
            egui::Align2::LEFT_BOTTOM,
            format!("● {}", kind.name()),
            font.clone(),
            colour,
        );
        x = drawn.right() + 12.0;
    }
    let shapes = if inspections.len() > 1 { "  (● A, ■ B)" } else { "" };
    let hits = format!("✕ the technique's hit   ○ the exact hit{shapes}");
    painter.text(egui::pos2(x, y), egui::Align2::LEFT_BOTTOM, hits, font, egui::Color32::DARK_GRAY);
}
