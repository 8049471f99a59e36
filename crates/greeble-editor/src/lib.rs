//! # greeble-editor: the Greeble editor
//!
//! An eframe app: the document's node graph (egui-snarl) beside a live 3D
//! viewport (greeble-render in an egui paint callback). Everything the
//! artist changes is an edit that [`editor::Editor`] applies to the one
//! document (through greeble-graph); the graph view, the panels and the
//! viewport only turn input into edits and draw the state. Evaluation runs
//! off the UI thread through [`evaluation::EvalClient`]. Runs in the
//! browser (WebGPU, or WebGL2) and natively. ARCHITECTURE.md has the map.

pub mod app;
pub mod autosave;
pub mod editor;
pub mod evaluation;
pub mod examples;
pub mod export;
pub mod files;
pub mod fonts;
pub mod gallery;
pub mod graph_view;
pub mod history;
pub mod layout;
pub mod library;
pub mod markers;
pub mod notices;
pub mod organisation;
pub mod properties;
pub mod rows;
pub mod selection;
#[cfg(all(target_arch = "wasm32", feature = "start-floor"))]
pub mod start_floor;
pub mod templates;
pub mod thumbnails;
pub mod viewport;
#[cfg(target_arch = "wasm32")]
pub mod web;

/// Browser entry point: starts the app on the canvas `greeble-canvas`.
/// `web/index.html` calls it once the module is instantiated. It is not the
/// module's start function because the evaluation worker instantiates the
/// same module (`web/worker.js`) and must not start an editor.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn start() {
    use wasm_bindgen::JsCast;
    console_error_panic_hook::set_once();
    let _ = eframe::WebLogger::init(log::LevelFilter::Info);
    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            log::error!("Greeble runs in a page with a document");
            return;
        };
        let canvas =
            document.get_element_by_id("greeble-canvas").and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let Some(canvas) = canvas else {
            log::error!("the page has no canvas #greeble-canvas to draw on");
            return;
        };
        // No depth buffer for egui's pass: the viewport draws into a view texture with its own.
        let options = eframe::WebOptions::default();
        #[cfg(not(feature = "start-floor"))]
        let app: eframe::AppCreator<'static> = Box::new(|cc| Ok(Box::new(app::App::new(cc))));
        #[cfg(feature = "start-floor")]
        let app: eframe::AppCreator<'static> = Box::new(|cc| Ok(Box::new(start_floor::StartFloor::new(cc))));
        let result = eframe::WebRunner::new().start(canvas, options, app).await;
        let loading = document.get_element_by_id("loading");
        match result {
            Ok(()) => {
                if let Some(l) = loading {
                    l.remove();
                }
            }
            Err(e) => {
                log::error!("the editor could not start: {e:?}");
                if let Some(l) = loading {
                    l.set_inner_html("<p>Greeble could not start: this browser offers neither WebGPU nor WebGL2.</p>");
                }
            }
        }
    });
}
