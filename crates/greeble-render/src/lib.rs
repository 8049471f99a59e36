//! # greeble-render: the instanced renderer
//!
//! One renderer for the editor's viewport and the command line: wgpu and
//! WGSL, one vertex/index buffer per primitive and level of detail, instance
//! buffers uploaded straight from the core's per-shape output, one instanced
//! draw per shape, lit shading, MSAA, a ground grid, per-shape or per-depth
//! colours and an outline around one program node's instances. It knows
//! nothing of any UI (like rerun's `re_renderer`): [`Renderer::paint`]
//! records into any pass of its target formats, [`ViewTexture`] draws a
//! view's frame into textures of its own and copies it into another pass
//! (the editor's viewport, into egui's), and [`Offscreen`] renders to pixels.

pub mod camera;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;
pub mod renderer;
pub mod view_texture;

pub use camera::OrbitCamera;
#[cfg(not(target_arch = "wasm32"))]
pub use offscreen::{Offscreen, RenderError};
pub use renderer::{
    BACKGROUND, ColorScheme, DEPTH_FORMAT, Renderer, TargetFormat, UploadError, UploadStats, ViewStyle,
};
pub use view_texture::ViewTexture;
