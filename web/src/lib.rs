//! relieflab in the browser: the workspace on WebGL2, drawn by the same core (effect model,
//! renderer, bakers) from the same GLSL files, which the harness translates to GLSL ES 3.00
//! (`relieflab::gl::es3`) as it compiles them. `web/build.sh` writes the static folder
//! `web/dist/`; `web/serve.sh` serves it.
//!
//! - `embed.rs`: `glsl/` and `media/` built into the `.wasm`, installed as the core's files;
//! - `app.rs`: the workspace (eframe): panel, views side by side, debug views, orbit, the
//!   shader editor, a dropped height map as a material;
//! - `inspector.rs`: the ray inspector's cross-section, drawn with egui;
//! - `check.rs`: what the page offers its tests (`.ci/web_check.py`): the golden cases
//!   rendered to PNG, the shader editor driven from JavaScript, the app's state.
#![cfg(target_arch = "wasm32")]

mod app;
mod check;
mod embed;
mod inspector;

pub use check::*;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// Starts the workspace on the page's `<canvas id="relieflab-canvas">`.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
    embed::install();
    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
        let Some(canvas) = document
            .get_element_by_id("relieflab-canvas")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            web_sys::console::error_1(&"relieflab: the page has no <canvas id=\"relieflab-canvas\">".into());
            return;
        };
        let options = eframe::WebOptions {
            webgl_context_option: eframe::WebGlContextOption::WebGl2,
            // The techniques draw with depth testing into the canvas itself.
            depth_buffer: 24,
            ..Default::default()
        };
        let started = eframe::WebRunner::new()
            .start(canvas, options, Box::new(|cc| Ok(Box::new(app::App::new(cc)?))))
            .await;
        if let Err(e) = started {
            check::fail(&format!("the workspace could not start: {e:?}"));
        }
    });
}
