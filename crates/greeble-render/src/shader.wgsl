// Greeble's instanced primitives and ground grid. One WGSL source for every
// backend (Vulkan, GL/WebGL2, WebGPU): instance data arrives as vertex
// attributes (step mode instance), never storage buffers, which WebGL2 lacks.
// Compiled after srgb.wgsl (`SHADER_SOURCE`). Fragment colours are linear
// for sRGB targets; `fs_instance_encoded` and `fs_grid_encoded` serve the
// others.

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // Unit directions towards the key and fill lights.
    key_dir: vec4<f32>,
    fill_dir: vec4<f32>,
    // x: colour by shape (0), depth (1) or material (2); y: unused; z: grid
    // height; w: grid spacing.
    params: vec4<f32>,
    // x: grid half-extent; y: outline width in pixels; zw: the target's size in pixels.
    params2: vec4<f32>,
    // Cube, cylinder, sphere, then the five mesh tones.
    shape_colours: array<vec4<f32>, 8>,
    depth_colours: array<vec4<f32>, 8>,
    // As the target stores it (encoded when it is not an sRGB format).
    highlight_colour: vec4<f32>,
    // Encoded (sRGB), with the grid's opacity in w.
    grid_colour: vec4<f32>,
    // The colour the target is cleared to, encoded (sRGB) and linear.
    background: vec4<f32>,
    background_linear: vec4<f32>,
    // xy: metallic and roughness of everything when colouring by shape or depth.
    plain_finish: vec4<f32>,
};

// A material's base and emitted colour (linear), each with w = 1 when set,
// and its finish: metallic, roughness, and z, w = 1 when each is set.
struct Material {
    colour: vec4<f32>,
    emissive: vec4<f32>,
    finish: vec4<f32>,
};

struct Draw {
    // x: the colour index (0 cube, 1 cylinder, 2 sphere, 3 to 7 the mesh tones).
    shape: vec4<u32>,
    // The shape's own look: its mesh's material over the shape colour.
    base: Material,
};

// The program's material table (an instance's material k > 0 is entry k - 1).
struct Materials {
    entries: array<Material, 256>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> materials: Materials;
@group(1) @binding(0) var<uniform> draw: Draw;

struct InstanceIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    // x: origin (the program node that made it), y: depth, z: material (0 none).
    @location(6) info: vec3<u32>,
};

struct InstanceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) @interpolate(flat) colour: vec4<f32>,
    @location(2) world: vec3<f32>,
    @location(3) @interpolate(flat) emissive: vec3<f32>,
    // Metallic, roughness.
    @location(4) @interpolate(flat) finish: vec2<f32>,
};

// Instances drawn from both sides (imported meshes).
@vertex
fn vs_instance(v: InstanceIn) -> InstanceOut {
    return instance_out(v);
}

fn instance_out(v: InstanceIn) -> InstanceOut {
    let world = v.m0 * v.position.x + v.m1 * v.position.y + v.m2 * v.position.z + v.m3;
    // The normal matrix is the cofactor matrix of the 3x3 part: correct under
    // non-uniform scale and shear, with no inverse.
    let a = v.m0.xyz;
    let b = v.m1.xyz;
    let c = v.m2.xyz;
    let n = cross(b, c) * v.normal.x + cross(c, a) * v.normal.y + cross(a, b) * v.normal.z;
    var out: InstanceOut;
    out.clip = frame.view_proj * world;
    out.normal = n * sign(dot(a, cross(b, c)));
    out.world = world.xyz;
    var colour = frame.shape_colours[min(draw.shape.x, 7u)];
    var emissive = vec3<f32>(0.0);
    var finish = frame.plain_finish.xy;
    if frame.params.x > 1.5 {
        colour = vec4<f32>(draw.base.colour.rgb, 1.0);
        emissive = draw.base.emissive.rgb;
        finish = draw.base.finish.xy;
        if v.info.z > 0u {
            let m = materials.entries[min(v.info.z - 1u, 255u)];
            colour = select(colour, vec4<f32>(m.colour.rgb, 1.0), m.colour.w > 0.5);
            emissive = select(emissive, m.emissive.rgb, m.emissive.w > 0.5);
            finish = select(finish, m.finish.xy, m.finish.zw > vec2<f32>(0.5));
        }
    } else if frame.params.x > 0.5 {
        colour = frame.depth_colours[v.info.y % 8u];
    }
    out.colour = colour;
    out.emissive = emissive;
    out.finish = finish;
    return out;
}

// Culled draws of the primitives: each keeps the instances of one
// handedness (the sign of the matrix's determinant) and sends the others'
// vertices outside the clip volume, so they make no triangles there.
const DROPPED: vec4<f32> = vec4<f32>(0.0, 0.0, -2.0, 1.0);

@vertex
fn vs_instance_upright(v: InstanceIn) -> InstanceOut {
    var out = instance_out(v);
    if dot(v.m0.xyz, cross(v.m1.xyz, v.m2.xyz)) < 0.0 {
        out.clip = DROPPED;
    }
    return out;
}

@vertex
fn vs_instance_mirrored(v: InstanceIn) -> InstanceOut {
    var out = instance_out(v);
    if dot(v.m0.xyz, cross(v.m1.xyz, v.m2.xyz)) >= 0.0 {
        out.clip = DROPPED;
    }
    return out;
}

const PI: f32 = 3.14159265;

// The light arriving from direction `d`: a hemisphere, sky from above and a
// warm bounce from below. It is the ambient light and the environment that
// smooth and metallic surfaces reflect.
fn sky(d: vec3<f32>) -> vec3<f32> {
    return mix(vec3<f32>(0.10, 0.09, 0.08), vec3<f32>(0.22, 0.25, 0.30), d.y * 0.5 + 0.5);
}

// glTF's metallic-roughness BRDF (the one three.js and Blender's Principled
// BSDF follow) for one directional light of `intensity`: Lambert diffuse plus
// GGX specular with the height-correlated Smith visibility and Schlick's
// Fresnel. Intensities are the old Lambert-only ones, so pi is folded in.
//
// Written for software rasterisers too (SwiftShader shades every covered
// fragment, hidden or not, so this runs many times per pixel under overdraw):
// no branch (a lit side is selected at the end, which costs less there than
// masked control flow) and Schlick's fifth power as multiplications, not
// `pow` (an exp2 and a log2).
fn direct(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, intensity: f32, diffuse: vec3<f32>, f0: vec3<f32>, alpha: f32) -> vec3<f32> {
    let lit_side = dot(n, l) > 0.0;
    // Kept positive so that the unselected result stays finite.
    let n_dot_l = max(dot(n, l), 1e-4);
    let h = normalize(l + v);
    let n_dot_h = max(dot(n, h), 0.0);
    let v_dot_h = max(dot(v, h), 0.0);
    let n_dot_v = max(dot(n, v), 1e-4);
    let a2 = alpha * alpha;
    let t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    let distribution = a2 / (PI * t * t);
    let visibility = 0.5 / (n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2) + n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2));
    let schlick = 1.0 - v_dot_h;
    let schlick2 = schlick * schlick;
    let fresnel = f0 + (vec3<f32>(1.0) - f0) * (schlick2 * schlick2 * schlick);
    return select(vec3<f32>(0.0), (diffuse + PI * distribution * visibility * fresnel) * n_dot_l * intensity, lit_side);
}

// The share of the environment a surface reflects, averaged over the
// lobe: Karis' analytic fit of the split-sum table ("Physically Based
// Shading on Mobile", 2014), so no lookup texture is needed.
fn environment_brdf(f0: vec3<f32>, roughness: f32, n_dot_v: f32) -> vec3<f32> {
    let r = roughness * vec4<f32>(-1.0, -0.0275, -0.572, 0.022) + vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let a004 = min(r.x * r.x, exp2(-9.28 * n_dot_v)) * r.x + r.y;
    let ab = vec2<f32>(-1.04, 1.04) * a004 + r.zw;
    return f0 * ab.x + ab.y;
}

// The lit colour of an instance's fragment, linear.
fn shade(in: InstanceOut) -> vec3<f32> {
    let n = normalize(in.normal);
    let v = normalize(frame.eye.xyz - in.world);
    let metallic = clamp(in.finish.x, 0.0, 1.0);
    // Below about 0.08 the highlight of a directional light is a sub-pixel spark.
    let roughness = clamp(in.finish.y, 0.08, 1.0);
    let base = in.colour.rgb;
    let diffuse = base * (1.0 - metallic);
    let f0 = mix(vec3<f32>(0.04), base, metallic);
    let alpha = roughness * roughness;
    var lit = diffuse * sky(n) + in.emissive;
    lit += direct(n, v, frame.key_dir.xyz, 0.85, diffuse, f0, alpha);
    lit += direct(n, v, frame.fill_dir.xyz, 0.3, diffuse, f0, alpha);
    // The environment in the mirror direction, blurred towards the normal's as the surface roughens.
    let mirrored = sky(mix(reflect(-v, n), n, roughness));
    lit += mirrored * environment_brdf(f0, roughness, max(dot(n, v), 1e-4));
    return lit;
}

// For sRGB targets: the store encodes.
@fragment
fn fs_instance(in: InstanceOut) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(in), 1.0);
}

// For other targets, encoded here. Two entry points rather than a branch on
// a uniform: SwiftShader runs both sides of such a branch. The editor's
// viewport draws into an sRGB texture (`ViewTexture`), so that the encoding
// runs once per pixel (in its copy), not once per covered fragment.
@fragment
fn fs_instance_encoded(in: InstanceOut) -> @location(0) vec4<f32> {
    return vec4<f32>(srgb_from_linear(shade(in)), 1.0);
}

struct OutlineIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
};

// A highlighted instance once more, grown on screen by the outline width
// away from its projected centre (the primitives are convex, so this grows
// the silhouette evenly) and pushed back to the depth of its far side,
// behind all of its own front surface: only a ring outside the silhouette
// shows, hidden wherever something nearer covers it.
@vertex
fn vs_outline(v: OutlineIn) -> @builtin(position) vec4<f32> {
    let world = v.m0 * v.position.x + v.m1 * v.position.y + v.m2 * v.position.z + v.m3;
    var clip = frame.view_proj * world;
    let centre = frame.view_proj * v.m3;
    // A bound of the instance's radius, and the point that far behind its centre.
    let radius = length(v.m0.xyz) + length(v.m1.xyz) + length(v.m2.xyz);
    let away = normalize(v.m3.xyz - frame.eye.xyz);
    let far_side = frame.view_proj * vec4<f32>(v.m3.xyz + away * radius, 1.0);
    if clip.w <= 0.0 || centre.w <= 0.0 || far_side.w <= 0.0 {
        return clip;
    }
    let pixels = (clip.xy / clip.w - centre.xy / centre.w) * frame.params2.zw * 0.5;
    let length_px = length(pixels);
    if length_px > 1e-4 {
        let grown = pixels / length_px * frame.params2.y;
        clip = vec4<f32>(clip.xy + grown / (frame.params2.zw * 0.5) * clip.w, clip.zw);
    }
    clip.z = min(far_side.z / far_side.w, 1.0) * clip.w;
    return clip;
}

@fragment
fn fs_outline() -> @location(0) vec4<f32> {
    return vec4<f32>(frame.highlight_colour.rgb, 1.0);
}

struct GridOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_grid(@builtin(vertex_index) index: u32) -> GridOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[index] * frame.params2.x;
    let world = vec3<f32>(c.x, frame.params.z, c.y);
    var out: GridOut;
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

// How much of the grid covers a fragment (0 to 1, before the fade).
fn grid_alpha(in: GridOut) -> f32 {
    let coord = in.world.xz / frame.params.w;
    let width = fwidth(coord);
    let lines = abs(fract(coord - 0.5) - 0.5) / max(width, vec2<f32>(1e-6));
    let line = 1.0 - min(min(lines.x, lines.y), 1.0);
    // Major lines every 10 cells.
    let major_coord = coord / 10.0;
    let major_lines = abs(fract(major_coord - 0.5) - 0.5) / max(fwidth(major_coord), vec2<f32>(1e-6));
    let major = 1.0 - min(min(major_lines.x, major_lines.y), 1.0);
    let fade = 1.0 - smoothstep(0.6, 1.0, length(in.world.xz) / frame.params2.x);
    return max(line * 0.35, major * 0.7) * fade * frame.grid_colour.a;
}

// The grid is blended as encoded values blend (the look it was designed
// with, in egui's pass) whatever the target: over the background it shows
// mix(background, grid colour, alpha) in sRGB values. Both entry points
// give that as a premultiplied colour.

// For sRGB targets, which blend in linear light.
@fragment
fn fs_grid(in: GridOut) -> @location(0) vec4<f32> {
    let alpha = grid_alpha(in);
    if alpha <= 0.002 {
        discard;
    }
    let shown = linear_from_srgb(mix(frame.background.rgb, frame.grid_colour.rgb, alpha));
    return vec4<f32>(shown - frame.background_linear.rgb * (1.0 - alpha), alpha);
}

// For other targets, which blend the encoded values.
@fragment
fn fs_grid_encoded(in: GridOut) -> @location(0) vec4<f32> {
    let alpha = grid_alpha(in);
    if alpha <= 0.002 {
        discard;
    }
    return vec4<f32>(frame.grid_colour.rgb * alpha, alpha);
}
