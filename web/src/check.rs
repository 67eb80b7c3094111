//! What the page offers its tests (`.ci/web_check.py`), as functions of the module the page
//! puts on `window.relieflab`:
//!
//! - `cases()`: the golden cases' names (`<id>_<model>_<view>`, the views at 0°, 45° and
//!   80°), the same cases as `tests/golden.rs` renders natively;
//! - `render_case(name)`: that case rendered offscreen on WebGL2 at 256², as a PNG data URL;
//! - `request(json)`: what the workspace does at its next frame — `{"open": "<id>"}` opens
//!   a technique in panel A, `{"edit": "<text>"}` compiles text as A's fragment shader,
//!   `{"split": "<id>"}` puts a technique beside A as B (`""`: none), `{"view": "steps"}`
//!   shows an output mode, `{"inspect": "x,y"}` turns the ray inspector on at that pixel,
//!   `{"frame": ""}` only draws a frame;
//! - `state()`: JSON `{ready, frames, technique, error, edited, fragment, inspected}`
//!   (`error` the message shown, `edited` whether the last edit compiled, `fragment` A's
//!   fragment shader as it draws, `inspected` the fetches each panel made at the inspected
//!   pixel).

use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::Cursor;
use std::rc::Rc;

use base64::Engine;
use relieflab::effect::{catalog, Effect};
use relieflab::render::case::BROWSER_VIEWS;
use relieflab::render::Case;
use wasm_bindgen::prelude::*;

use crate::app::{with_gpu, App};

enum Request {
    Open(String),
    Edit(String),
    /// B beside A (a technique's id), or no B (empty).
    Split(String),
    /// An output mode's name for the view (`color`, `steps`, …).
    View(String),
    /// The ray inspector at a pixel of the panels ("x,y" from the top-left).
    Inspect(String),
    /// Nothing but a frame drawn.
    Frame,
}

#[derive(Default)]
struct State {
    ready: bool,
    frames: u64,
    technique: String,
    error: Option<String>,
    edited: Option<bool>,
    fragment: String,
    /// The ray inspector: the fetches each panel's shader made at the pixel.
    inspected: Vec<usize>,
    /// Why the workspace did not start, if it did not.
    failed: Option<String>,
}

thread_local! {
    static REQUESTS: RefCell<VecDeque<Request>> = const { RefCell::new(VecDeque::new()) };
    static STATE: RefCell<State> = RefCell::new(State::default());
    static CATALOG: RefCell<Option<Rc<Vec<Effect>>>> = const { RefCell::new(None) };
    /// The workspace's egui context, to ask it for a frame (it draws only on events).
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// Notes the workspace's context, so that a request draws a frame.
pub(crate) fn started(ctx: &egui::Context) {
    CONTEXT.with(|c| *c.borrow_mut() = Some(ctx.clone()));
}

/// The workspace did not start: said in `state()` and on the console.
pub(crate) fn fail(message: &str) {
    web_sys::console::error_1(&message.into());
    STATE.with(|s| s.borrow_mut().failed = Some(message.to_owned()));
}

/// Runs the requests waiting and notes the app's state (each frame).
pub(crate) fn serve(app: &mut App) {
    while let Some(request) = REQUESTS.with(|r| r.borrow_mut().pop_front()) {
        match request {
            Request::Open(id) => app.open_id(&id),
            Request::Split(id) => app.split_id(&id),
            Request::View(name) => app.set_mode_name(&name),
            Request::Inspect(at) => app.inspect_at(&at),
            Request::Frame => {}
            Request::Edit(text) => {
                let failed = app.edit_fragment(&text).is_some();
                STATE.with(|s| s.borrow_mut().edited = Some(!failed));
            }
        }
    }
    STATE.with(|s| {
        let mut s = s.borrow_mut();
        s.ready = true;
        s.frames = app.frames();
        s.technique = app.technique().to_owned();
        s.error = app.error().map(str::to_owned);
        s.fragment = app.fragment_text();
        s.inspected = app.inspected_fetches();
    });
}

/// The catalog, loaded once.
fn effects() -> Result<Rc<Vec<Effect>>, JsValue> {
    CATALOG.with(|c| {
        if let Some(effects) = &*c.borrow() {
            return Ok(effects.clone());
        }
        let glsl = catalog::glsl_dir().map_err(|e| JsValue::from_str(&e.to_string()))?;
        let loaded = catalog::catalog(&glsl).map_err(|e| JsValue::from_str(&e.to_string()))?;
        if let Some(b) = loaded.broken.first() {
            return Err(JsValue::from_str(&format!("glsl/{}: {}", b.id, b.error)));
        }
        let effects = Rc::new(loaded.effects);
        *c.borrow_mut() = Some(effects.clone());
        Ok(effects)
    })
}

/// The golden cases' names.
#[wasm_bindgen]
pub fn cases() -> Result<Vec<String>, JsValue> {
    Ok(effects()?.iter().flat_map(|e| Case::of(e, &BROWSER_VIEWS)).map(|c| c.name()).collect())
}

/// One golden case rendered on WebGL2, as a PNG data URL.
#[wasm_bindgen]
pub fn render_case(name: &str) -> Result<String, JsValue> {
    let effects = effects()?;
    let found = effects
        .iter()
        .find_map(|e| Some((e, Case::of(e, &BROWSER_VIEWS).into_iter().find(|c| c.name() == name)?)));
    let (effect, case) = found.ok_or_else(|| JsValue::from_str(&format!("no golden case `{name}`")))?;
    let image = with_gpu(|g| case.render(&mut g.renderer, effect))
        .ok_or_else(|| JsValue::from_str("the workspace has not started"))?
        .map_err(|e| JsValue::from_str(&format!("{name}: {e}")))?;
    let mut png = Vec::new();
    image
        .write_to(&mut Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| JsValue::from_str(&format!("{name}: PNG: {e}")))?;
    Ok(format!("data:image/png;base64,{}", base64::engine::general_purpose::STANDARD.encode(png)))
}

/// Queues a request for the workspace's next frame (see the module's text).
#[wasm_bindgen]
pub fn request(json: &str) -> Result<(), JsValue> {
    let field = |key: &str| -> Option<String> {
        // A JSON object with one string field; parsed by the browser, not here.
        let value = js_sys::JSON::parse(json).ok()?;
        js_sys::Reflect::get(&value, &JsValue::from_str(key)).ok()?.as_string()
    };
    let request = if let Some(id) = field("open") {
        Request::Open(id)
    } else if let Some(text) = field("edit") {
        Request::Edit(text)
    } else if let Some(id) = field("split") {
        Request::Split(id)
    } else if let Some(name) = field("view") {
        Request::View(name)
    } else if let Some(at) = field("inspect") {
        Request::Inspect(at)
    } else if field("frame").is_some() {
        Request::Frame
    } else {
        return Err(JsValue::from_str(
            "a request is {\"open\": id}, {\"edit\": text}, {\"split\": id}, {\"view\": mode} or {\"frame\": \"\"}",
        ));
    };
    if matches!(request, Request::Edit(_)) {
        STATE.with(|s| s.borrow_mut().edited = None);
    }
    REQUESTS.with(|r| r.borrow_mut().push_back(request));
    CONTEXT.with(|c| c.borrow().as_ref().map(egui::Context::request_repaint));
    Ok(())
}

/// The workspace's state as JSON.
#[wasm_bindgen]
pub fn state() -> String {
    STATE.with(|s| {
        let s = s.borrow();
        let object = js_sys::Object::new();
        let set = |k: &str, v: JsValue| {
            let _ = js_sys::Reflect::set(&object, &JsValue::from_str(k), &v);
        };
        set("ready", s.ready.into());
        set("frames", (s.frames as f64).into());
        set("technique", s.technique.as_str().into());
        set("error", s.error.as_deref().map(JsValue::from_str).unwrap_or(JsValue::NULL));
        set("edited", s.edited.map(JsValue::from_bool).unwrap_or(JsValue::NULL));
        set("fragment", s.fragment.as_str().into());
        let inspected = js_sys::Array::new();
        for n in &s.inspected {
            inspected.push(&(*n as f64).into());
        }
        set("inspected", inspected.into());
        set("failed", s.failed.as_deref().map(JsValue::from_str).unwrap_or(JsValue::NULL));
        js_sys::JSON::stringify(&object).map(String::from).unwrap_or_default()
    })
}
