//! Native entry point: `cargo run -p greeble-editor`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    let options = eframe::NativeOptions {
        // No depth buffer for egui's pass: the viewport draws into a view texture with its own.
        renderer: eframe::Renderer::Wgpu,
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1400.0, 860.0]).with_title("Greeble"),
        ..Default::default()
    };
    eframe::run_native("Greeble", options, Box::new(|cc| Ok(Box::new(greeble_editor::app::App::new(cc)))))
}

#[cfg(target_arch = "wasm32")]
fn main() {}
