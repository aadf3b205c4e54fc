// phongmix: draws egui's tessellated meshes (the editor's panels, text and
// widgets) with the arithmetic of egui's own shader and none of its unused
// paths. Software rasterizers such as Mesa's llvmpipe run both sides of a
// branch on a uniform, so egui's optional software filtering (integer
// modulo per fragment) costs them about 6× per pixel even when it is off;
// here there is no branch left to pay for, and fills that sample only
// egui's white texel skip the texture fetch.

struct Screen {
    // The target's size in egui points.
    size: vec2f,
}
@group(0) @binding(0) var<uniform> screen: Screen;

// egui's texture bind group: the same layout as egui-wgpu's (binding 2, its
// filtering flags, is unused here).
@group(1) @binding(0) var ui_texture: texture_2d<f32>;
@group(1) @binding(1) var ui_sampler: sampler;

struct Varying {
    @builtin(position) clip: vec4f,
    @location(0) tex_coord: vec2f,
    // sRGB-encoded, premultiplied.
    @location(1) color: vec4f,
}

@vertex
fn vs_main(@location(0) position: vec2f, @location(1) tex_coord: vec2f, @location(2) color: u32) -> Varying {
    let rgba = vec4f(f32(color & 255u), f32((color >> 8u) & 255u), f32((color >> 16u) & 255u), f32(color >> 24u)) / 255.0;
    let ndc = vec2f(2.0 * position.x / screen.size.x - 1.0, 1.0 - 2.0 * position.y / screen.size.y);
    return Varying(vec4f(ndc, 0.0, 1.0), tex_coord, rgba);
}

// A target without sRGB encoding (what egui asks for): blend in gamma space.
@fragment
fn fs_gamma_target(v: Varying) -> @location(0) vec4f {
    return v.color * textureSample(ui_texture, ui_sampler, v.tex_coord);
}

// Triangles that sample only egui's white texel (panel and frame fills):
// the colour alone, no texture fetch.
@fragment
fn fs_gamma_target_untextured(v: Varying) -> @location(0) vec4f {
    return v.color;
}

fn linear_from_gamma(srgb: vec3f) -> vec3f {
    let lower = srgb / 12.92;
    let higher = pow((srgb + 0.055) / 1.055, vec3f(2.4));
    return select(higher, lower, srgb < vec3f(0.04045));
}

// An sRGB target: egui's colours are gamma-space, so mix there and decode.
@fragment
fn fs_linear_target(v: Varying) -> @location(0) vec4f {
    // egui's textures hold gamma-space values too (not an sRGB format).
    let gamma = v.color * textureSample(ui_texture, ui_sampler, v.tex_coord);
    return vec4f(linear_from_gamma(gamma.rgb), gamma.a);
}

@fragment
fn fs_linear_target_untextured(v: Varying) -> @location(0) vec4f {
    return vec4f(linear_from_gamma(v.color.rgb), v.color.a);
}
