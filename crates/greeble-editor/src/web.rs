//! The browser around the app: local storage for autosave, this tab's id,
//! and the URL fragment that carries share links (read on load and on every
//! `hashchange`, then cleared so a reload restores the autosave instead of
//! opening the link again).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;

use crate::autosave::Store;

/// `window.localStorage`.
pub struct LocalStore(Option<web_sys::Storage>);

impl LocalStore {
    pub fn new() -> LocalStore {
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

/// This tab's id: kept in session storage, which survives reloads but not a new tab.
pub fn tab_id() -> String {
    let session = web_sys::window().and_then(|w| w.session_storage().ok().flatten());
    if let Some(id) = session.as_ref().and_then(|s| s.get_item("greeble.tab").ok().flatten()) {
        return id;
    }
    let id = format!("{:x}{:x}", js_sys::Date::now() as u64, (js_sys::Math::random() * 1e12) as u64);
    if let Some(s) = session {
        let _ = s.set_item("greeble.tab", &id);
    }
    id
}

/// The page's URL without its fragment, to put a share link's fragment on.
pub fn page_url() -> String {
    let Some(location) = web_sys::window().map(|w| w.location()) else { return String::new() };
    format!("{}{}{}", location.origin().unwrap_or_default(), location.pathname().unwrap_or_default(), location.search().unwrap_or_default())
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
