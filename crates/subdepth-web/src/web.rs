//! The browser side: eframe's `WebRunner` in a canvas, the permalink in the URL fragment, file
//! downloads, and the functions behind `window.subdepth` (bound by `web/index.html`).

use std::cell::{Cell, RefCell};

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::app::CalcApp;

thread_local! {
    static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
    static FRAMES: Cell<u32> = const { Cell::new(0) };
}

/// `window.subdepth.constants(requestJson)`: the JSON of `subdepth constants --json`, or
/// `{"error": …}`.
#[wasm_bindgen]
pub fn constants(request: &str) -> String {
    crate::api::constants_json(request)
}

/// `window.subdepth.depth(requestJson)`: the JSON of `subdepth depth --json`, or `{"error": …}`.
#[wasm_bindgen]
pub fn depth(request: &str) -> String {
    crate::api::depth_json(request)
}

/// `window.subdepth.state()`: the tables the UI currently shows, as JSON.
#[wasm_bindgen]
pub fn state() -> String {
    crate::api::state_json()
}

/// `window.subdepth.engineStats()`: what the engine's `poll` cost the main thread
/// ([`crate::engine::PollStats`]) since the last call with `reset`.
#[wasm_bindgen]
pub fn engine_stats(reset: bool) -> String {
    let s = serde_json::to_string(&crate::engine::poll_stats()).unwrap_or_default();
    if reset {
        crate::engine::reset_poll_stats();
    }
    s
}

/// How many frames the app has drawn (the page's `ready` waits for the first).
#[wasm_bindgen]
pub fn frames() -> u32 {
    FRAMES.with(Cell::get)
}

/// Whether the app has panicked, with the message.
#[wasm_bindgen]
pub fn panic_message() -> Option<String> {
    RUNNER.with(|r| {
        r.borrow()
            .as_ref()
            .and_then(|r| r.panic_summary().map(|s| s.message()))
    })
}

/// Starts the app in `canvas`, with the state of the page's URL fragment.
#[wasm_bindgen]
pub async fn start(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    let runner = eframe::WebRunner::new();
    let hash = location_hash();
    prepare_webgl(&canvas);
    runner
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                crate::widgets::set_touch_screen(&cc.egui_ctx, touch_screen());
                Ok(Box::new(WebApp::new(&hash)))
            }),
        )
        .await?;
    RUNNER.with(|r| *r.borrow_mut() = Some(runner));
    crate::engine::set_pump(pump_soon);
    Ok(())
}

thread_local! {
    /// The zero-delay timer of the next [`pump`], and whether it is set.
    static PUMP: (Closure<dyn FnMut()>, Cell<bool>) = (
        Closure::new(|| {
            PUMP.with(|p| p.1.set(false));
            pump();
        }),
        Cell::new(false),
    );
}

/// Schedules a [`pump`] in a task of its own (once, however many messages arrive before it).
fn pump_soon() {
    PUMP.with(|(timer, set)| {
        if !set.get()
            && let Some(w) = web_sys::window()
            && w.set_timeout_with_callback_and_timeout_and_arguments_0(
                timer.as_ref().unchecked_ref(),
                0,
            )
            .is_ok()
        {
            set.set(true);
        }
    });
}

/// Between frames: the app's engine reads the workers' messages and takes the next steps
/// ([`crate::engine::Engine::pump`], at most [`crate::engine::PUMP_BUDGET`] per call); work left
/// goes on in another task, so no call holds the main thread for longer.
fn pump() {
    let more = RUNNER.with(|r| {
        let r = r.try_borrow().ok()?;
        // `None` while the app is borrowed (a frame): that frame's poll reads the messages.
        let mut app = r.as_ref()?.app_mut::<WebApp>()?;
        Some(app.app.pump())
    });
    if more == Some(true) {
        pump_soon();
    }
}

/// Creates the canvas's WebGL context before eframe asks for it, without multisampling, depth
/// or stencil buffers: a canvas keeps the first context made on it, and eframe asks with the
/// browser's defaults (`antialias: true`). egui antialiases its own shapes (feathered edges),
/// so multisampling adds nothing to the picture but it multiplies the fill work: with software
/// rendering (headless Chromium's `SwiftShader`, or a machine without a GPU) a frame of the
/// calculator at 1400 × 1000 took ~90 ms with it and ~50 ms without it, and every frame drawn
/// while the workers compute takes that CPU time from them.
fn prepare_webgl(canvas: &web_sys::HtmlCanvasElement) {
    let attributes = web_sys::WebGlContextAttributes::new();
    attributes.set_antialias(false);
    attributes.set_depth(false);
    attributes.set_stencil(false);
    // WebGL 2 first, as eframe (`WebGlContextOption::BestFirst`); either failing leaves the
    // canvas to eframe, which then reports what it could not create.
    for kind in ["webgl2", "webgl"] {
        if let Ok(Some(_)) = canvas.get_context_with_context_options(kind, &attributes) {
            return;
        }
    }
}

/// Whether the browser has a touch screen (`navigator.maxTouchPoints > 0`).
fn touch_screen() -> bool {
    web_sys::window().is_some_and(|w| w.navigator().max_touch_points() > 0)
}

fn location_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// The page's address without its fragment, followed by `fragment`.
pub fn page_url(fragment: &str) -> String {
    let base = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    let base = base.split('#').next().unwrap_or_default();
    format!("{base}{fragment}")
}

/// Offers `content` as a file download named `name`.
pub fn download(name: &str, mime: &str, content: &str) {
    let result = (|| -> Result<(), JsValue> {
        let parts = js_sys::Array::of1(&JsValue::from_str(content));
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type(mime);
        let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or("no document")?;
        let a: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        web_sys::Url::revoke_object_url(&url)?;
        Ok(())
    })();
    if let Err(e) = result {
        log::warn!("download failed: {e:?}");
    }
}

/// The app with the browser's URL fragment kept in step with its state.
struct WebApp {
    app: CalcApp,
    /// The fragment last written to (or read from) the address bar.
    written: String,
    /// The DOM mirror last written (`#subdepth-mirror`), and whether it was shown.
    mirror: (String, bool),
}

impl WebApp {
    fn new(hash: &str) -> Self {
        let app = CalcApp::from_fragment(hash);
        WebApp {
            app,
            written: hash.trim_start_matches('#').to_string(),
            mirror: (String::new(), false),
        }
    }
}

impl eframe::App for WebApp {
    /// For [`eframe::WebRunner::app_mut`] (the workers' messages reach the app between frames).
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        if FRAMES.with(Cell::get) == 0 {
            // The workers' messages wake the page; no repainting every frame while they compute.
            crate::engine::set_repaint_context(ui.ctx());
        }
        // A permalink pasted into the address bar of the open page.
        let hash = location_hash();
        let hash = hash.trim_start_matches('#');
        if hash != self.written && !hash.is_empty() {
            self.app = CalcApp::from_fragment(hash);
            self.written = hash.to_string();
        }
        self.app.ui(ui);
        let fragment = self.app.fragment();
        if fragment != self.written
            && let Some(history) = web_sys::window().and_then(|w| w.history().ok())
        {
            let _ =
                history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}")));
            self.written = fragment;
        }
        let mirror = (crate::mirror::html(&self.app), self.app.text_view);
        if mirror != self.mirror {
            write_mirror(&mirror.0, mirror.1);
            self.mirror = mirror;
        }
        FRAMES.with(|f| f.set(f.get().saturating_add(1)));
    }
}

/// Writes the results as HTML into `#subdepth-mirror` (created if the page has none): visually
/// hidden for screen readers and copying, or shown over the canvas in the text view.
fn write_mirror(html: &str, shown: bool) {
    let Some(doc) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let el = match doc.get_element_by_id("subdepth-mirror") {
        Some(e) => e,
        None => {
            let Ok(e) = doc.create_element("section") else {
                return;
            };
            e.set_id("subdepth-mirror");
            let _ = e.set_attribute("aria-live", "polite");
            let _ = e.set_attribute("aria-label", "subdepth results as text");
            if let Some(body) = doc.body() {
                let _ = body.append_child(&e);
            }
            e
        }
    };
    let style = if shown {
        "position:absolute;right:0;top:48px;bottom:0;width:min(640px,100%);overflow:auto;\
         background:#fff;color:#111;font:14px system-ui,sans-serif;padding:12px;\
         box-sizing:border-box;border-left:1px solid #888;z-index:2"
    } else {
        "position:absolute;width:1px;height:1px;overflow:hidden;clip:rect(0 0 0 0);\
         clip-path:inset(50%);white-space:nowrap"
    };
    let _ = el.set_attribute("style", style);
    el.set_inner_html(html);
}
