//! Getting documents in and out: downloads and file pickers in the browser,
//! the working directory natively. Files that arrive (picked or dropped)
//! land in an [`Inbox`] that the app drains every frame.

use std::cell::RefCell;
use std::io::{self, Seek, SeekFrom, Write};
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

/// A file's bytes as written, in chunks of a fixed size. A large export (a
/// million placements as nodes is 300 MB of GLB) grows by adding a chunk
/// instead of reallocating and copying one buffer (in WebAssembly that
/// copying took a fifth of the export), and reaches the browser's `Blob`
/// chunk by chunk. Seekable like a `Cursor`: the GLB writer goes back to
/// fill in its lengths.
#[derive(Debug)]
pub struct FileBytes {
    chunks: Vec<Vec<u8>>,
    chunk_size: usize,
    position: u64,
    len: u64,
}

impl Default for FileBytes {
    fn default() -> Self {
        Self::with_chunk_size(8 << 20)
    }
}

impl FileBytes {
    /// Empty, growing by chunks of `chunk_size` bytes (at least one).
    pub fn with_chunk_size(chunk_size: usize) -> Self {
        FileBytes { chunks: Vec::new(), chunk_size: chunk_size.max(1), position: 0, len: 0 }
    }

    /// The bytes, in order: every chunk but the last is full.
    pub fn chunks(&self) -> impl Iterator<Item = &[u8]> {
        self.chunks.iter().map(Vec::as_slice)
    }

    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The bytes in one buffer (for tests and small files).
    pub fn to_vec(&self) -> Vec<u8> {
        self.chunks.concat()
    }

    /// Writes at the position, within one chunk: how many bytes were taken.
    fn write_in_chunk(&mut self, buf: &[u8]) -> usize {
        let size = self.chunk_size as u64;
        let (index, offset) = ((self.position / size) as usize, (self.position % size) as usize);
        if index == self.chunks.len() {
            self.chunks.push(Vec::with_capacity(self.chunk_size));
        }
        let chunk = &mut self.chunks[index];
        let taken = buf.len().min(self.chunk_size - offset);
        let overwritten = taken.min(chunk.len().saturating_sub(offset));
        chunk[offset..offset + overwritten].copy_from_slice(&buf[..overwritten]);
        chunk.extend_from_slice(&buf[overwritten..taken]);
        self.position += taken as u64;
        self.len = self.len.max(self.position);
        taken
    }
}

impl Write for FileBytes {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        // A seek past the end leaves a gap of zeros, as with a `Cursor`.
        while self.len < self.position {
            let target = self.position;
            self.position = self.len;
            let gap = vec![0; (target - self.len).min(self.chunk_size as u64) as usize];
            self.write_in_chunk(&gap);
            self.position = target;
        }
        Ok(if buf.is_empty() { 0 } else { self.write_in_chunk(buf) })
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Seek for FileBytes {
    fn seek(&mut self, to: SeekFrom) -> io::Result<u64> {
        let target = match to {
            SeekFrom::Start(at) => Some(at),
            SeekFrom::End(by) => self.len.checked_add_signed(by),
            SeekFrom::Current(by) => self.position.checked_add_signed(by),
        };
        self.position = target.ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "seek before the start"))?;
        Ok(self.position)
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
    save_chunks(name, mime, std::iter::once(bytes))
}

/// [`save`] for a file in chunks (see [`FileBytes`]), without joining them.
pub fn save_chunks<'b>(name: &str, mime: &str, chunks: impl IntoIterator<Item = &'b [u8]>) -> Result<String, String> {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast;
        // Each chunk is copied out of WebAssembly's memory on its own, so
        // that a large file needs no second copy of itself at once.
        let parts = js_sys::Array::new();
        for chunk in chunks {
            parts.push(&js_sys::Uint8Array::from(chunk));
        }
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
        let write = || -> io::Result<()> {
            let mut file = io::BufWriter::new(std::fs::File::create(name)?);
            for chunk in chunks {
                file.write_all(chunk)?;
            }
            file.flush()
        };
        write().map_err(|e| format!("cannot write {name}: {e}"))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes and seeks (back over chunk boundaries, past the end) give a
    /// `Cursor`'s bytes, chunk size aside.
    #[test]
    fn file_bytes_write_and_seek_like_a_cursor() {
        let mut state = 0x2545_f491_u32;
        let mut next = |below: u32| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) % below
        };
        for chunk_size in [1, 7, 64] {
            let (mut chunks, mut cursor) = (FileBytes::with_chunk_size(chunk_size), io::Cursor::new(Vec::new()));
            for step in 0..400u32 {
                if next(4) == 0 {
                    let to = match next(3) {
                        0 => SeekFrom::Start(u64::from(next(300))),
                        1 => SeekFrom::End(i64::from(next(40)) - 30),
                        _ => SeekFrom::Current(i64::from(next(40)) - 20),
                    };
                    let (a, b) = (chunks.seek(to), cursor.seek(to));
                    assert_eq!(a.ok(), b.ok(), "seek {to:?} at step {step}");
                } else {
                    let data: Vec<u8> = (0..next(30)).map(|k| (k + step) as u8).collect();
                    chunks.write_all(&data).unwrap_or_else(|e| panic!("{e}"));
                    cursor.write_all(&data).unwrap_or_else(|e| panic!("{e}"));
                }
            }
            assert_eq!(chunks.to_vec(), cursor.get_ref().clone(), "chunk size {chunk_size}");
            assert_eq!(chunks.len(), cursor.get_ref().len() as u64);
            let sizes: Vec<usize> = chunks.chunks().map(<[u8]>::len).collect();
            assert!(sizes.iter().rev().skip(1).all(|&n| n == chunk_size), "{sizes:?}");
        }
    }
}
