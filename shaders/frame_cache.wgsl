// phongmix: the editor's window kept between frames (gpu::FrameCache).
// `fs_copy` puts the kept window on screen; `fs_clear` empties an area of it
// before the area is drawn again.
//
// The copy is written for Mesa's llvmpipe (lavapipe), the "GPU" of many VMs
// and remote desktops: a six-vertex rectangle whose fragment shader only
// samples a B8G8R8A8 texture qualifies for its linear rasterizer, which
// copies rows with memcpy — 1.5 ms of CPU for 1280 × 800 against 4.6 ms
// for the same copy through the general path (examples/copy_cost.rs). The
// texture coordinate travels in a vec4: a vec2 varying used directly does
// not pass llvmpipe's shader analysis, a swizzle of a wider one does.

// egui's clear colour (premultiplied, gamma-space, as the target stores it).
override clear_r: f32 = 0.0;
override clear_g: f32 = 0.0;
override clear_b: f32 = 0.0;
override clear_a: f32 = 1.0;

@group(0) @binding(0) var kept: texture_2d<f32>;
@group(0) @binding(1) var kept_sampler: sampler;

struct Varying {
    @builtin(position) clip: vec4f,
    @location(0) uv: vec4f,
}

// Two triangles covering the viewport (the rectangle llvmpipe detects).
@vertex
fn vs_quad(@builtin(vertex_index) index: u32) -> Varying {
    var corners = array<vec2f, 6>(
        vec2f(0.0, 0.0), vec2f(1.0, 0.0), vec2f(0.0, 1.0),
        vec2f(0.0, 1.0), vec2f(1.0, 0.0), vec2f(1.0, 1.0),
    );
    let uv = corners[index];
    return Varying(vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0), vec4f(uv, 0.0, 1.0));
}

@fragment
fn fs_copy(v: Varying) -> @location(0) vec4f {
    return textureSample(kept, kept_sampler, v.uv.xy);
}

@fragment
fn fs_clear(v: Varying) -> @location(0) vec4f {
    return vec4f(clear_r, clear_g, clear_b, clear_a);
}
