//! # greeble-render: the instanced renderer
//!
//! One renderer for the editor's viewport and the command line: wgpu and
//! WGSL, one vertex/index buffer per primitive and level of detail, instance
//! buffers uploaded straight from the core's per-shape output, one instanced
//! draw per shape, lit shading, MSAA, a ground grid, per-shape or per-depth
//! colours and an outline around one program node's instances. It knows
//! nothing of any UI (like rerun's `re_renderer`): the editor records
//! [`Renderer::paint`] into its own pass; [`Offscreen`] renders to pixels.

pub mod camera;
#[cfg(not(target_arch = "wasm32"))]
pub mod offscreen;
pub mod renderer;

pub use camera::OrbitCamera;
#[cfg(not(target_arch = "wasm32"))]
pub use offscreen::{Offscreen, RenderError};
pub use renderer::{BACKGROUND, ColorScheme, Renderer, TargetFormat, UploadError, UploadStats, ViewStyle};
