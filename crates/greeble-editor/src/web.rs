//! The browser around the app: local storage for autosave, this tab's id,
//! the URL fragment that carries share links (read on load and on every
//! `hashchange`, then cleared so a reload restores the autosave instead of
//! opening the link again), and the evaluation worker, which runs this same
//! module (the one the page started, or a fresh one after a restart).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;

use crate::autosave::Store;

/// `window.localStorage` (none when the browser gives none: writes then fail with a message).
pub struct LocalStore(Option<web_sys::Storage>);

impl Default for LocalStore {
    fn default() -> LocalStore {
        LocalStore(web_sys::window().and_then(|w| w.local_storage().ok().flatten()))
    }
}

impl Store for LocalStore {
    fn get(&self, key: &str) -> Option<String> {
        self.0.as_ref()?.get_item(key).ok().flatten()
    }
    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let storage = self.0.as_ref().ok_or("this browser gives no local storage")?;
        storage.set_item(key, value).map_err(|_| "the browser's storage is full or disabled".to_owned())
    }
    fn remove(&mut self, key: &str) {
        if let Some(s) = &self.0 {
            let _ = s.remove_item(key);
        }
    }
    fn keys(&self) -> Vec<String> {
        let Some(s) = &self.0 else { return Vec::new() };
        (0..s.length().unwrap_or(0)).filter_map(|i| s.key(i).ok().flatten()).collect()
    }
}

/// The autosave slot this page restores (the one its tab wrote before a
/// reload, kept in session storage), and a fresh one it writes from now on.
/// A fresh id per page load means a duplicated tab, which copies session
/// storage, never writes into the same slot as its original.
pub fn tab_ids() -> (Option<String>, String) {
    let session = web_sys::window().and_then(|w| w.session_storage().ok().flatten());
    let previous = session.as_ref().and_then(|s| s.get_item("greeble.tab").ok().flatten());
    let id = format!("{:x}{:x}", js_sys::Date::now() as u64, (js_sys::Math::random() * 1e12) as u64);
    if let Some(s) = session {
        let _ = s.set_item("greeble.tab", &id);
    }
    (previous, id)
}

/// The page's URL without its fragment, to put a share link's fragment on.
pub fn page_url() -> String {
    let Some(location) = web_sys::window().map(|w| w.location()) else { return String::new() };
    format!(
        "{}{}{}",
        location.origin().unwrap_or_default(),
        location.pathname().unwrap_or_default(),
        location.search().unwrap_or_default()
    )
}

/// Takes the URL fragment (without `#`), if any, and removes it from the address bar.
pub fn take_fragment() -> Option<String> {
    let window = web_sys::window()?;
    let hash = window.location().hash().ok()?;
    let fragment = hash.strip_prefix('#').unwrap_or(&hash).to_owned();
    if fragment.is_empty() {
        return None;
    }
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(&page_url()));
    }
    Some(fragment)
}

/// Fragments that arrived through `hashchange` (a link pasted into this tab's address bar).
#[derive(Clone, Default)]
pub struct FragmentInbox(Rc<RefCell<Option<String>>>);

impl FragmentInbox {
    /// Starts listening; `ctx` is repainted when a fragment arrives.
    pub fn listen(ctx: &eframe::egui::Context) -> FragmentInbox {
        let inbox = FragmentInbox::default();
        let (target, ctx) = (inbox.clone(), ctx.clone());
        let on_change = Closure::<dyn FnMut()>::new(move || {
            if let Some(fragment) = take_fragment() {
                *target.0.borrow_mut() = Some(fragment);
                ctx.request_repaint();
            }
        });
        if let Some(window) = web_sys::window() {
            let _ = window.add_event_listener_with_callback("hashchange", on_change.as_ref().unchecked_ref());
        }
        on_change.forget();
        inbox
    }

    pub fn take(&self) -> Option<String> {
        self.0.borrow_mut().take()
    }
}

/// The evaluation worker (`worker.js`): documents go in as JSON with their
/// limits, outcomes come back as greeble-worker messages. One job at a time
/// ([`crate::evaluation::EvalClient`] keeps the order and the watchdog).
pub struct EvalWorker {
    worker: web_sys::Worker,
    /// The answer's buffer (transferred from the worker), once it arrived.
    answer: Rc<RefCell<Option<js_sys::Uint8Array>>>,
    /// Set when the worker failed (it could not load, or threw): evaluate elsewhere.
    failed: Rc<RefCell<Option<String>>>,
}

/// The evaluation worker `index.html` starts while the editor's module
/// compiles (`window.greebleEvalWorker`), with the reason it failed to load if it did
/// before the editor listened; taken once, so that a restart starts afresh.
fn prestarted_worker() -> Option<(web_sys::Worker, Option<String>)> {
    let window = web_sys::window()?;
    let key = wasm_bindgen::JsValue::from_str("greebleEvalWorker");
    let worker = js_sys::Reflect::get(&window, &key).ok()?.dyn_into::<web_sys::Worker>().ok()?;
    let _ = js_sys::Reflect::delete_property(&window, &key);
    let start_error = js_sys::Reflect::get(&worker, &"greebleStartError".into()).ok().and_then(|e| e.as_string());
    Some((worker, start_error))
}

/// A message from the worker, in JavaScript memory.
struct JsMessage(js_sys::Uint8Array);

impl greeble_worker::MessageSource for JsMessage {
    fn size(&self) -> usize {
        self.0.length() as usize
    }
    fn read(&self, at: usize, into: &mut [u8]) {
        self.0.subarray(at as u32, (at + into.len()) as u32).copy_to(into);
    }
}

impl EvalWorker {
    /// Takes the worker the page started (the page sends it this module as
    /// soon as it is compiled), or starts `worker.js` next to the page and
    /// sends it this module; `None` when the browser cannot.
    pub fn start(ctx: &eframe::egui::Context) -> Option<EvalWorker> {
        let (worker, start_error) = match prestarted_worker() {
            Some(prestarted) => prestarted,
            None => {
                let options = web_sys::WorkerOptions::new();
                options.set_type(web_sys::WorkerType::Module);
                let worker = web_sys::Worker::new_with_options("./worker.js", &options).ok()?;
                // The worker runs this module, compiled once: it waits for it.
                let message = js_sys::Object::new();
                let _ = js_sys::Reflect::set(&message, &"module".into(), &wasm_bindgen::module());
                if worker.post_message(&message).is_err() {
                    // Without the module it would wait for ever: let it go.
                    worker.terminate();
                    return None;
                }
                (worker, None)
            }
        };
        let answer: Rc<RefCell<Option<js_sys::Uint8Array>>> = Rc::default();
        let failed: Rc<RefCell<Option<String>>> = Rc::new(RefCell::new(start_error));
        let (inbox, failure, repaint) = (answer.clone(), failed.clone(), ctx.clone());
        let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |event: web_sys::MessageEvent| {
            let data = event.data();
            match js_sys::Reflect::get(&data, &"bytes".into())
                .ok()
                .and_then(|b| b.dyn_into::<js_sys::Uint8Array>().ok())
            {
                Some(bytes) => *inbox.borrow_mut() = Some(bytes),
                None => {
                    let error = js_sys::Reflect::get(&data, &"error".into()).ok().and_then(|e| e.as_string());
                    *failure.borrow_mut() = Some(error.unwrap_or_else(|| "it answered without a result".into()));
                }
            }
            repaint.request_repaint();
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
        let (flag, repaint) = (failed.clone(), ctx.clone());
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |event: web_sys::Event| {
            let message =
                event.dyn_ref::<web_sys::ErrorEvent>().map_or_else(|| "it could not start".to_owned(), |e| e.message());
            *flag.borrow_mut() = Some(message);
            repaint.request_repaint();
        });
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        on_error.forget();
        Some(EvalWorker { worker, answer, failed })
    }

    /// Why the worker cannot be used, once it failed.
    pub fn failure(&self) -> Option<String> {
        self.failed.borrow().clone()
    }

    /// Sends a document and its limits (both JSON) to evaluate.
    pub fn post(&mut self, document_json: &str, limits_json: &str) -> Result<(), String> {
        let message = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&message, &"document".into(), &document_json.into());
        let _ = js_sys::Reflect::set(&message, &"limits".into(), &limits_json.into());
        self.worker.post_message(&message).map_err(|e| format!("{e:?}"))
    }

    /// The answer, once it arrived, read straight from the worker's buffer
    /// into the lists it holds (one copy). The buffer then goes back to the
    /// worker, which writes its next answer into it rather than into new
    /// memory (`worker.js`).
    pub fn take(&mut self) -> Option<Result<greeble_worker::Outcome, String>> {
        let message = self.answer.borrow_mut().take()?;
        let outcome = greeble_worker::decode_from(&JsMessage(message.clone()));
        let buffer = message.buffer();
        let handed_back = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&handed_back, &"spare".into(), &buffer);
        // A buffer that does not go back is garbage, and the next answer is
        // written into new memory: nothing is lost.
        let _ = self.worker.post_message_with_transfer(&handed_back, &js_sys::Array::of1(&buffer));
        Some(outcome)
    }

    /// Terminates the worker (a job ran past its deadline) and starts a fresh
    /// one; if that cannot start, the next post fails and evaluation moves here.
    pub fn restart(&mut self, ctx: &eframe::egui::Context) {
        self.worker.terminate();
        match EvalWorker::start(ctx) {
            Some(fresh) => *self = fresh,
            None => *self.failed.borrow_mut() = Some("a fresh worker could not start".into()),
        }
    }
}
