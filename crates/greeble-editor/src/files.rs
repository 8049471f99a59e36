//! Getting documents in and out: downloads and file pickers in the browser,
//! the working directory natively. Files that arrive (picked or dropped)
//! land in an [`Inbox`] that the app drains every frame.

use std::cell::RefCell;
use std::rc::Rc;

/// Files as (name, contents).
type Files = Vec<(String, Vec<u8>)>;

/// Files that arrived since the last frame.
#[derive(Clone, Default)]
pub struct Inbox(Rc<RefCell<Files>>);

impl Inbox {
    pub fn push(&self, name: String, bytes: Vec<u8>) {
        self.0.borrow_mut().push((name, bytes));
    }
    pub fn take(&self) -> Files {
        std::mem::take(&mut self.0.borrow_mut())
    }
}

/// Milliseconds from an arbitrary start, for timings.
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1e3
    }
}

/// Offers bytes to the user as a file: a download in the browser, a file in
/// the working directory natively. Returns a message saying where it went.
pub fn save(name: &str, mime: &str, bytes: &[u8]) -> Result<String, String> {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast;
        let array = js_sys::Uint8Array::from(bytes);
        let parts = js_sys::Array::of1(&array);
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(mime);
        let blob =
            web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(|e| format!("{e:?}"))?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(|e| format!("{e:?}"))?;
        let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
        let anchor: web_sys::HtmlAnchorElement =
            document.create_element("a").map_err(|e| format!("{e:?}"))?.dyn_into().map_err(|_| "not an anchor")?;
        anchor.set_href(&url);
        anchor.set_download(name);
        anchor.click();
        let _ = web_sys::Url::revoke_object_url(&url);
        Ok(format!("downloaded {name}"))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = mime;
        std::fs::write(name, bytes).map_err(|e| format!("cannot write {name}: {e}"))?;
        Ok(format!(
            "saved {}",
            std::path::Path::new(name).canonicalize().map_or(name.to_owned(), |p| p.display().to_string())
        ))
    }
}

/// Opens the browser's file picker for the file types `accept` lists; the
/// chosen file arrives in `inbox`.
#[cfg(target_arch = "wasm32")]
pub fn pick(inbox: &Inbox, ctx: &eframe::egui::Context, accept: &str) {
    use wasm_bindgen::JsCast;
    use wasm_bindgen::closure::Closure;
    let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
    let Ok(element) = document.create_element("input") else { return };
    let Ok(input) = element.dyn_into::<web_sys::HtmlInputElement>() else { return };
    input.set_type("file");
    input.set_accept(accept);
    let (inbox, ctx, picked) = (inbox.clone(), ctx.clone(), input.clone());
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(file) = picked.files().and_then(|f| f.get(0)) else { return };
        let (inbox, ctx, name) = (inbox.clone(), ctx.clone(), file.name());
        wasm_bindgen_futures::spawn_local(async move {
            if let Ok(buffer) = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
                inbox.push(name, js_sys::Uint8Array::new(&buffer).to_vec());
                ctx.request_repaint();
            }
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
    input.click();
}
