// The view texture's copy of a finished frame into another pass (egui's):
// one triangle over the pass's viewport, one texel per pixel. A frame drawn
// into an sRGB texture reads back as linear colour, and is encoded here when
// the pass's target is not an sRGB format; a frame drawn into a plain 8-bit
// texture holds encoded colour, and is decoded here when the target is sRGB.

@group(0) @binding(0) var frame_texture: texture_2d<f32>;

struct PresentOut {
    @builtin(position) clip: vec4<f32>,
    // 0..1 over the viewport, y down (the texture's rows).
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_present(@builtin(vertex_index) index: u32) -> PresentOut {
    // Corners (0, 0), (2, 0), (0, 2): clip (-1, -1), (3, -1), (-1, 3).
    let corner = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    var out: PresentOut;
    out.clip = vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(corner.x, 1.0 - corner.y);
    return out;
}

fn frame_texel(uv: vec2<f32>) -> vec3<f32> {
    let size = textureDimensions(frame_texture);
    let at = min(vec2<u32>(max(uv, vec2<f32>(0.0)) * vec2<f32>(size)), size - vec2<u32>(1u));
    return textureLoad(frame_texture, at, 0).rgb;
}

@fragment
fn fs_present_encoded(in: PresentOut) -> @location(0) vec4<f32> {
    return vec4<f32>(srgb_from_linear(frame_texel(in.uv)), 1.0);
}

@fragment
fn fs_present_as_read(in: PresentOut) -> @location(0) vec4<f32> {
    return vec4<f32>(frame_texel(in.uv), 1.0);
}

@fragment
fn fs_present_decoded(in: PresentOut) -> @location(0) vec4<f32> {
    return vec4<f32>(linear_from_srgb(frame_texel(in.uv)), 1.0);
}
