// phongmix: the entry points of the seed's shaders (appendix A vertex, B
// fragment, section 2's modulated mode), and a per-vertex (Gouraud) variant of
// the two-material shading for the quality ladder. Appended to common.wgsl.

// ---- two-material per-fragment Phong (sections 3 and 4) ----

@vertex
fn vs_phong(v: VertexInput) -> PhongVarying {
    let ts = tangent_space(v);
    return phong_varying(frame.model_view_projection * vec4f(v.position, 1.0), texture_coordinate(v.tex_coord), ts);
}

@fragment
fn fs_phong(f: PhongVarying) -> @location(0) vec4f {
    return vec4f(phong_fragment(f), 1.0);
}

// The blend mask itself as grey.
@fragment
fn fs_blend_mask(f: PhongVarying) -> @location(0) vec4f {
    return vec4f(vec3f(sample_beta(f.tex_coord)), 1.0);
}

// ---- section 2: per-vertex lighting of material 0, modulated by the texel ----

struct ModulatedVarying {
    @builtin(position) clip: vec4f,
    @location(0) tex_coord: vec4f,
    @location(1) color: vec3f,
}

@vertex
fn vs_modulated(v: VertexInput) -> ModulatedVarying {
    let ts = tangent_space(v);
    let color = phong(frame.materials[0], ts.light_dirs, ts.view_dir, shadows_at(ts.position, ts.normal, v.tex_coord), vec3f(0.0, 0.0, 1.0));
    return ModulatedVarying(frame.model_view_projection * vec4f(v.position, 1.0), texture_coordinate(v.tex_coord), color);
}

@fragment
fn fs_modulated(f: ModulatedVarying) -> @location(0) vec4f {
    return vec4f(f.color * sample_beta(f.tex_coord), 1.0);
}

// ---- per-vertex lighting of both materials, mixed per fragment by beta ----
// (the seed's section 2 idea extended to two materials: the cheap end of the
// quality ladder)

struct GouraudVarying {
    @builtin(position) clip: vec4f,
    @location(0) tex_coord: vec4f,
    @location(1) color0: vec3f,
    @location(2) color1: vec3f,
}

@vertex
fn vs_gouraud(v: VertexInput) -> GouraudVarying {
    let ts = tangent_space(v);
    let shadow = shadows_at(ts.position, ts.normal, v.tex_coord);
    let flat = vec3f(0.0, 0.0, 1.0);
    let c0 = phong(frame.materials[0], ts.light_dirs, ts.view_dir, shadow, flat);
    var c1 = c0;
    if HAS_MIX {
        c1 = phong(frame.materials[1], ts.light_dirs, ts.view_dir, shadow, flat);
    }
    return GouraudVarying(frame.model_view_projection * vec4f(v.position, 1.0), texture_coordinate(v.tex_coord), c0, c1);
}

@fragment
fn fs_gouraud(f: GouraudVarying) -> @location(0) vec4f {
    if HAS_MIX {
        return vec4f(mix(f.color0, f.color1, sample_beta(f.tex_coord)), 1.0);
    }
    return vec4f(f.color0, 1.0);
}

// ---- the shadow cache (gpu::shadow_cache) ----
// The surface drawn at its own uv into the cache's layer `layer`: each
// texel holds lights 4 layer .. 4 layer + 3's visibility there, looked up
// in their maps exactly as a fragment on screen does.

struct ShadowBakeVarying {
    @builtin(position) clip: vec4f,
    // view space, as PhongVarying's
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) @interpolate(flat) layer: u32,
}

// Instance k of layer l is l * 9 + k: k < 8 draws the surface shifted a
// texel toward one of its eight neighbours (a gutter round a model's
// islands, so the frame's bilinear fetch at an island's edge reads the
// edge's visibility, not the clear colour); k = 8, drawn last, in place.
const GUTTER_SHIFTS = array(
    vec2f(-1.0, -1.0), vec2f(0.0, -1.0), vec2f(1.0, -1.0), vec2f(-1.0, 0.0),
    vec2f(1.0, 0.0), vec2f(-1.0, 1.0), vec2f(0.0, 1.0), vec2f(1.0, 1.0), vec2f(0.0, 0.0),
);

@vertex
fn vs_shadow_bake(v: VertexInput, @builtin(instance_index) instance: u32) -> ShadowBakeVarying {
    let p = (frame.model_view * vec4f(v.position, 1.0)).xyz;
    let uv = v.tex_coord + GUTTER_SHIFTS[instance % 9u] * frame.shadow_params.zw;
    let at = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.5, 1.0);
    return ShadowBakeVarying(at, p, frame.normal_matrix * v.normal, instance / 9u);
}

@fragment
fn fs_shadow_bake(f: ShadowBakeVarying) -> @location(0) vec4f {
    let s = shadows_direct(f.position, f.normal);
    let k = min(f.layer, 1u) * 4u;
    return vec4f(s[k], s[k + 1u], s[k + 2u], s[k + 3u]);
}
