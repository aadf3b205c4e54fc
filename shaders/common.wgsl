// phongmix: what every phongmix shader module shares: the uniforms, the
// bindings, the override switches and the seed's vertex math (appendix A).
// The lighting (appendix B) is shaders/lighting.wgsl, written once for every
// precision. A module is real_f32.wgsl or real_f16.wgsl (the precision of
// `real`), then this file, lighting.wgsl, and phong.wgsl or phong_f16.wgsl
// (the entry points); see gpu::PHONG_WGSL.
//
// Line for line the same math as src/shading/phong.rs (the f64 reference),
// including its guards: no zero vector is normalized (each has a defined
// fallback), pow(0, 0) is defined (shininess 0 gives a constant specular of 1),
// beta is clamped to [0, 1], and the specular term is only added where the
// light is in front of the surface (Lz > 0; the seed's formula lets a
// highlight shine through from behind). The output is written unconverted into a
// non-sRGB target, as the seed's WebGL canvas does.
//
// Pipeline-overridable constants switch off the effects a scene does not call
// for (`shading::Features`); with all of them true this is the full shader.

// Sample beta from the mask (else it is constant: frame.ambient_light.w).
override HAS_MASK: bool = true;
// Blend two materials by beta (else material 0, premixed on the CPU).
override HAS_MIX: bool = true;
// Evaluate the specular term.
override HAS_SPECULAR: bool = true;
// Add the ambient term.
override HAS_AMBIENT: bool = true;
// Combine beta with the surface's paint layer (sampled at the untiled uv).
override HAS_PAINT: bool = true;
// Look each light's shadow map up (lights with one: LightUniform.shadow.x >= 0).
override HAS_SHADOW: bool = true;
// Bend the shading normal by the materials' normal maps (shading::normal_map).
override HAS_NORMAL_MAP: bool = true;
// Shadow lookups per light: 1 (one bilinear comparison) or 9 (PCF 3 x 3).
override SHADOW_TAPS: u32 = 9u;
// Read each light's visibility from the surface's shadow cache (baked from
// the maps by fs_shadow_bake at the surface's uv) instead of looking the
// maps up: one filtered fetch per four lights (gpu::shadow_cache).
override SHADOW_CACHE: bool = false;
// The lights each fragment looks up in their shadow maps (bit i: light i):
// those with maps, or, where the frame reads the shadow cache, those looked
// up beside it, whose maps are drawn again frame after frame. A constant,
// so the unrolled light loop drops the others' lookups: a lavapipe lane
// runs every branch its neighbours take, and a uniform's flag would leave
// each light looked up only to be ignored.
override SHADOW_LOOKUPS: u32 = 255u;
// Project the light and view directions on the tangent frame interpolated
// to each fragment (scene::Lighting::PerFragmentFrame), not per vertex.
override FRAGMENT_FRAME: bool = false;
// How many lights shine (shading::Features::lights): the light loop's length.
override LIGHT_COUNT: u32 = 8u;

// The length of the light array (scene::MAX_LIGHTS).
const MAX_LIGHTS: u32 = 8u;
// Shadow-map layers at most (shading::shadows::MAX_SHADOW_VIEWS).
const MAX_SHADOW_VIEWS: u32 = 48u;

struct Material {
    // w = the normal map's strength
    ambient: vec4f,
    // w = the normal map's green sign (+1 OpenGL, -1 DirectX)
    diffuse: vec4f,
    // rgb = specular, w = shininess
    specular: vec4f,
}

struct LightUniform {
    // view space: a position (w = 1) or the direction toward the light (w = 0)
    position: vec4f,
    // rgb = colour * intensity
    radiance: vec4f,
    // x: first shadow-map layer (-1: none), y: layers (1, or 6 cube faces),
    // z: a texel's world size (at distance 1 where w = 1: perspective)
    shadow: vec4f,
}

struct Frame {
    model_view_projection: mat4x4f,
    model_view: mat4x4f,
    normal_matrix: mat3x3f,
    // uv -> (texture_matrix * vec3(uv, 1)).xy
    texture_matrix: mat3x3f,
    // w = beta where the mask is constant (HAS_MASK off)
    ambient_light: vec4f,
    materials: array<Material, 2>,
    // the shining lights, in scene order; the first LIGHT_COUNT are set
    lights: array<LightUniform, MAX_LIGHTS>,
    // x: a shadow layer's texels per side; y: factor on the normal offset (1);
    // zw: a shadow cache texel's size in uv (the bake's gutter step)
    shadow_params: vec4f,
    // the camera's view -> world rotation (picks a cube face)
    view_to_world: mat3x3f,
}

struct ShadowViews {
    // view space -> each layer's clip space
    view_to_clip: array<mat4x4f, MAX_SHADOW_VIEWS>,
}

// The light loop's length.
fn light_count() -> u32 {
    return min(LIGHT_COUNT, MAX_LIGHTS);
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var blend_mask: texture_2d<f32>;
@group(0) @binding(2) var mask_sampler: sampler;
// The paint layer, premultiplied: value * coverage, and coverage (mask::PaintLayer).
@group(0) @binding(3) var paint_value: texture_2d<f32>;
@group(0) @binding(4) var paint_coverage: texture_2d<f32>;
// Repeats along the surface's closed axes, clamps along its open ones.
@group(0) @binding(5) var paint_sampler: sampler;
// The lights' shadow maps (depth from the light, 0 near .. 1 far).
@group(0) @binding(6) var shadow_maps: texture_depth_2d_array;
@group(0) @binding(7) var shadow_sampler: sampler_comparison;
@group(0) @binding(8) var<uniform> shadow_views: ShadowViews;
// Each material's normal map (channels as stored; flat where it has none),
// tiled like the pattern and filtered by its sampler.
@group(0) @binding(9) var normal_map0: texture_2d<f32>;
@group(0) @binding(10) var normal_map1: texture_2d<f32>;
// The shadow cache: lights 4k .. 4k + 3's visibility in layer k's channels,
// at the surface's own uv; bilinear, addressed like the paint layer.
@group(0) @binding(11) var shadow_cache: texture_2d_array<f32>;
@group(0) @binding(12) var shadow_cache_sampler: sampler;

struct VertexInput {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) tangent: vec3f,
    @location(3) tex_coord: vec2f,
    // +1 where normal x tangent points up the texture, -1 where mirrored
    @location(4) handedness: f32,
}

const NORMALIZE_EPS_SQ: f32 = 1e-24;

fn safe_normalize(v: vec3f, fallback: vec3f) -> vec3f {
    let len_sq = dot(v, v);
    if len_sq > NORMALIZE_EPS_SQ {
        return v * inverseSqrt(len_sq);
    }
    return fallback;
}

// A unit vector perpendicular to unit n (Duff et al. 2017).
fn any_perpendicular(n: vec3f) -> vec3f {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    return vec3f(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
}

struct TangentSpace {
    light_dirs: array<vec3f, MAX_LIGHTS>,
    view_dir: vec3f,
    // view space, for the shadow lookups and the per-fragment frame
    position: vec3f,
    normal: vec3f,
    tangent: vec3f,
    handedness: f32,
}

// Appendix A: the TBN frame in view space; each light's direction and the
// view direction projected onto it.
fn tangent_space(v: VertexInput) -> TangentSpace {
    let p = (frame.model_view * vec4f(v.position, 1.0)).xyz;
    let n = frame.normal_matrix * v.normal;
    return frame_space(p, n, (frame.model_view * vec4f(v.tangent, 0.0)).xyz, v.handedness);
}

// The frame at view-space point p with normal n and tangent t (neither
// unit): each light's direction and the view direction projected onto it.
// A point light shines from its position, a directional one from its
// direction; a zero vector comes along the normal.
fn frame_space(p: vec3f, normal: vec3f, tangent: vec3f, handedness: f32) -> TangentSpace {
    let n = safe_normalize(normal, vec3f(0.0, 0.0, 1.0));
    let t0 = safe_normalize(tangent, any_perpendicular(n));
    let b = safe_normalize(cross(n, t0), any_perpendicular(n));
    let t = cross(b, n);
    var dirs: array<vec3f, MAX_LIGHTS>;
    for (var i = 0u; i < light_count(); i++) {
        let light = frame.lights[i].position;
        let l = safe_normalize(select(light.xyz, light.xyz - p, light.w > 0.0), n);
        dirs[i] = vec3f(dot(l, t), dot(l, b), dot(l, n));
    }
    let e = safe_normalize(-p, n);
    return TangentSpace(dirs, vec3f(dot(e, t), dot(e, b), dot(e, n)), p, n, t0, handedness);
}

// 3 x 3 bilinear comparisons around uv (PCF), or one.
//
// The nine taps at whole-texel offsets weigh the 4 x 4 texels under them
// (1 - f, 1, 1, f) / 3 along each axis (f: uv's fraction between texel
// centres), and the same weights come from two bilinear taps per axis:
// one over the first two texels, placed where its own weights are in the
// ratio (1 - f) : 1, scaled by 2 - f; one over the last two, ratio 1 : f,
// scaled by 1 + f. So four taps give the nine's result (to the filter's
// sub-texel precision) at under half the lookups.
fn shadow_lookup(uv: vec2f, layer: u32, depth: f32) -> f32 {
    if SHADOW_TAPS < 9u {
        return textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, depth);
    }
    let size = frame.shadow_params.x;
    let t = uv * size - 0.5;
    let base = floor(t);
    let f = t - base;
    // Per axis: the two taps' positions (texel space, centres at k + 0.5) and weights.
    let first = base - 1.0 + 1.0 / (2.0 - f) + 0.5;
    let second = base + 1.0 + f / (1.0 + f) + 0.5;
    let w_first = 2.0 - f;
    let w_second = 1.0 + f;
    var sum = 0.0;
    sum += w_first.x * w_first.y * shadow_tap(vec2f(first.x, first.y) / size, layer, depth);
    sum += w_second.x * w_first.y * shadow_tap(vec2f(second.x, first.y) / size, layer, depth);
    sum += w_first.x * w_second.y * shadow_tap(vec2f(first.x, second.y) / size, layer, depth);
    sum += w_second.x * w_second.y * shadow_tap(vec2f(second.x, second.y) / size, layer, depth);
    return sum / 9.0;
}

fn shadow_tap(uv: vec2f, layer: u32, depth: f32) -> f32 {
    return textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, depth);
}

// How much of light i reaches view-space point p with unit normal n: 1 lit,
// 0 in its shadow. The point is moved off the surface along the normal by
// a texel's size there, more as the light grazes (no acne), before it is
// looked up in the light's layer (its cube face, for six).
fn shadow_visibility(i: u32, p: vec3f, n: vec3f) -> f32 {
    let s = frame.lights[i].shadow;
    if !HAS_SHADOW || s.x < 0.0 {
        return 1.0;
    }
    let light = frame.lights[i].position;
    let toward = select(light.xyz, light.xyz - p, light.w > 0.0);
    let l = safe_normalize(toward, n);
    let cos_theta = dot(n, l);
    if cos_theta <= 0.0 {
        return 1.0;
    }
    let texel = select(s.z, s.z * length(toward), s.w > 0.5);
    let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    let offset = texel * min(1.0 + 1.5 * sin_theta / max(cos_theta, 0.1), 16.0);
    let biased = vec4f(p + n * offset * frame.shadow_params.y, 1.0);
    // One view, or the cube face of the direction's major axis in the
    // world (+X, -X, +Y, -Y, +Z, -Z: shading::shadows::shadow_views).
    var layer = u32(s.x);
    if s.y > 1.5 {
        let d = frame.view_to_world * (biased.xyz - light.xyz);
        let a = abs(d);
        var face = select(5u, 4u, d.z > 0.0);
        if a.x >= a.y && a.x >= a.z {
            face = select(1u, 0u, d.x > 0.0);
        } else if a.y >= a.z {
            face = select(3u, 2u, d.y > 0.0);
        }
        layer += face;
    }
    let clip = shadow_views.view_to_clip[layer] * biased;
    let ndc = clip.xyz / clip.w;
    if clip.w <= 0.0 || abs(ndc.x) > 1.0 || abs(ndc.y) > 1.0 || ndc.z < 0.0 || ndc.z > 1.0 {
        return 1.0;
    }
    return shadow_lookup(vec2f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5), layer, ndc.z);
}

// Every light's visibility at view-space point p with normal n and surface
// uv (1 where shadows are off): from the shadow cache where the frame has
// one (but for the lights marked to be looked up), else from the maps.
fn shadows_at(p: vec3f, n: vec3f, uv: vec2f) -> array<f32, MAX_LIGHTS> {
    if HAS_SHADOW && SHADOW_CACHE {
        let low = textureSampleLevel(shadow_cache, shadow_cache_sampler, uv, 0, 0.0);
        var high = vec4f(1.0);
        if light_count() > 4u {
            high = textureSampleLevel(shadow_cache, shadow_cache_sampler, uv, 1, 0.0);
        }
        let cached = array(low.x, low.y, low.z, low.w, high.x, high.y, high.z, high.w);
        return looked_up(cached, p, n);
    }
    return shadows_direct(p, n);
}

// `shadows` with the lights of SHADOW_LOOKUPS looked up in their maps at
// view-space point p with normal n.
fn looked_up(shadows: array<f32, MAX_LIGHTS>, p: vec3f, n: vec3f) -> array<f32, MAX_LIGHTS> {
    var out = shadows;
    let unit = safe_normalize(n, vec3f(0.0, 0.0, 1.0));
    for (var i = 0u; i < light_count(); i++) {
        if (SHADOW_LOOKUPS & (1u << i)) != 0u {
            out[i] = shadow_visibility(i, p, unit);
        }
    }
    return out;
}

// Every light's visibility at view-space point p with normal n, looked up
// in its shadow map (1 where shadows are off or it has none).
fn shadows_direct(p: vec3f, n: vec3f) -> array<f32, MAX_LIGHTS> {
    var out: array<f32, MAX_LIGHTS>;
    for (var i = 0u; i < MAX_LIGHTS; i++) {
        out[i] = 1.0;
    }
    if HAS_SHADOW {
        return looked_up(out, p, n);
    }
    return out;
}

// xy: the tiled pattern's texcoord (the texture matrix applied); zw: the
// surface's own uv, where the paint layer is addressed.
fn texture_coordinate(uv: vec2f) -> vec4f {
    return vec4f((frame.texture_matrix * vec3f(uv, 1.0)).xy, uv);
}

fn blend(beta: f32) -> Material {
    let m0 = frame.materials[0];
    let m1 = frame.materials[1];
    return Material(mix(m0.ambient, m1.ambient, beta), mix(m0.diffuse, m1.diffuse, beta), mix(m0.specular, m1.specular, beta));
}

// beta = mix(pattern, painted value, coverage) = pattern * (1 - c) + value * c,
// as mask::over_pattern computes it in f64.
fn sample_beta(tex_coord: vec4f) -> f32 {
    var beta = frame.ambient_light.w;
    if HAS_MASK {
        beta = clamp(textureSample(blend_mask, mask_sampler, tex_coord.xy).r, 0.0, 1.0);
    }
    if HAS_PAINT {
        let paint = textureSample(paint_value, paint_sampler, tex_coord.zw).r;
        let coverage = textureSample(paint_coverage, paint_sampler, tex_coord.zw).r;
        beta = clamp(beta * (1.0 - coverage) + paint, 0.0, 1.0);
    }
    return beta;
}

// One material's normal from its map texel c: 2c - 1 in (T, B, N), green
// read up the image (its convention's sign, the surface's handedness), the
// tangential part times the strength (shading::normal_map::mapped_normal).
fn mapped_normal(c: vec3f, m: Material, handedness: f32) -> vec3f {
    let e = c * 2.0 - 1.0;
    let s = m.ambient.w;
    let y = e.y * m.diffuse.w * select(-1.0, 1.0, handedness >= 0.0);
    return safe_normalize(vec3f(s * e.x, s * y, e.z), vec3f(0.0, 0.0, 1.0));
}

// The shading normal in tangent space: +Z (the seed's), or both materials'
// mapped normals mixed by beta and normalized (shading::normal_map::surface_normal).
fn shading_normal(tex_coord: vec4f, beta: f32, handedness: f32) -> vec3f {
    if !HAS_NORMAL_MAP {
        return vec3f(0.0, 0.0, 1.0);
    }
    let n0 = mapped_normal(textureSample(normal_map0, mask_sampler, tex_coord.xy).rgb, frame.materials[0], handedness);
    let n1 = mapped_normal(textureSample(normal_map1, mask_sampler, tex_coord.xy).rgb, frame.materials[1], handedness);
    return safe_normalize(mix(n0, n1, beta), vec3f(0.0, 0.0, 1.0));
}

fn material_at(beta: f32) -> Material {
    if HAS_MIX {
        return blend(beta);
    }
    return frame.materials[0];
}

// The per-fragment Phong stages' interface: the tangent-space view direction
// and one light direction per light (stage IO cannot be an array; only the
// first LIGHT_COUNT are written and read).
struct PhongVarying {
    @builtin(position) clip: vec4f,
    @location(0) tex_coord: vec4f,
    @location(1) view_dir: vec3f,
    @location(2) light_dir0: vec3f,
    @location(3) light_dir1: vec3f,
    @location(4) light_dir2: vec3f,
    @location(5) light_dir3: vec3f,
    @location(6) light_dir4: vec3f,
    @location(7) light_dir5: vec3f,
    @location(8) light_dir6: vec3f,
    @location(9) light_dir7: vec3f,
    // view space, for the shadow lookups
    @location(10) position: vec3f,
    @location(11) normal: vec3f,
    @location(12) handedness: f32,
    @location(13) tangent: vec3f,
}

fn phong_varying(clip: vec4f, tex_coord: vec4f, ts: TangentSpace) -> PhongVarying {
    let l = ts.light_dirs;
    return PhongVarying(clip, tex_coord, ts.view_dir, l[0], l[1], l[2], l[3], l[4], l[5], l[6], l[7], ts.position, ts.normal, ts.handedness, ts.tangent);
}

// The seed's fragment stage (appendix B) at one fragment: beta, the
// material there, each light's direction, the shading normal, the shadows.
fn phong_fragment(f: PhongVarying) -> real3 {
    let beta = sample_beta(f.tex_coord);
    let n = shading_normal(f.tex_coord, beta, f.handedness);
    var dirs = light_dirs(f);
    var view = f.view_dir;
    if FRAGMENT_FRAME {
        let ts = frame_space(f.position, f.normal, f.tangent, f.handedness);
        dirs = ts.light_dirs;
        view = ts.view_dir;
    }
    return phong(material_at(beta), dirs, view, shadows_at(f.position, f.normal, f.tex_coord.zw), n);
}

fn light_dirs(f: PhongVarying) -> array<vec3f, MAX_LIGHTS> {
    return array(f.light_dir0, f.light_dir1, f.light_dir2, f.light_dir3, f.light_dir4, f.light_dir5, f.light_dir6, f.light_dir7);
}
