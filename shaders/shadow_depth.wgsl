// phongmix: the surface's depth as a light sees it, for its shadow map
// (src/gpu/shadow_maps.rs). One pass per layer; the instance index picks the
// layer's model -> light clip matrix. Depth only: no fragment stage.

struct ShadowDepthViews {
    model_to_clip: array<mat4x4f, 48>,
}

@group(0) @binding(0) var<uniform> views: ShadowDepthViews;

@vertex
fn vs_shadow_depth(@location(0) position: vec3f, @builtin(instance_index) layer: u32) -> @builtin(position) vec4f {
    return views.model_to_clip[layer] * vec4f(position, 1.0);
}
