// phongmix: copies the scene's offscreen color target into egui's render pass
// (the viewport rectangle), one texel per pixel, over the chosen background
// where nothing was drawn (the target's alpha is 0 there, and partial at
// antialiased edges).

// 0: the scene's own background (dark), 1: light grey, 2: a checkerboard.
override background_kind: u32 = 0u;
// The colour the scene target is cleared to (scene::BACKGROUND).
override clear_r: f32 = 0.055;
override clear_g: f32 = 0.06;
override clear_b: f32 = 0.07;

@group(0) @binding(0) var scene_color: texture_2d<f32>;
@group(0) @binding(1) var scene_sampler: sampler;

struct Varying {
    @builtin(position) clip: vec4f,
    @location(0) uv: vec2f,
}

// One triangle that covers the viewport.
@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> Varying {
    let uv = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
    return Varying(vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), uv);
}

fn background(pixel: vec2f) -> vec3f {
    if background_kind == 1u {
        return vec3f(0.82, 0.83, 0.85);
    }
    let cell = vec2u(floor(pixel / 16.0));
    return select(vec3f(0.62), vec3f(0.42), ((cell.x + cell.y) & 1u) == 1u);
}

@fragment
fn fs_main(v: Varying) -> @location(0) vec4f {
    let scene = textureSample(scene_color, scene_sampler, v.uv);
    if background_kind == 0u {
        return vec4f(scene.rgb, 1.0);
    }
    // The resolved colour is premultiplied by coverage over the dark clear colour:
    // take the clear colour's share out and put the background's in.
    let clear = vec3f(clear_r, clear_g, clear_b);
    let rgb = scene.rgb - (1.0 - scene.a) * clear + (1.0 - scene.a) * background(v.clip.xy);
    return vec4f(rgb, 1.0);
}
