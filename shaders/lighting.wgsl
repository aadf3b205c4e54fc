// phongmix: the seed's lighting (appendix B), written once for every
// precision: `real` and `real3` are f32 and vec3f in the f32 module and f16
// and vec3h in the f16 module (shaders/real_f32.wgsl, real_f16.wgsl). Inputs
// arrive as f32 (uniforms, varyings) and are converted once, here.
//
// Guards, as in src/shading/phong.rs: no zero vector is normalized (each has
// a fallback), pow(0, 0) is defined (shininess 0 gives a constant specular of
// 1), and the specular term is only added where the light is in front of the
// surface (Lz > 0; a deviation from the seed, whose formula lets a highlight
// shine through from behind).

fn safe_normalize_real(v: real3, fallback: real3) -> real3 {
    let len_sq = dot(v, v);
    if len_sq > LIGHTING_EPS_SQ {
        return v * inverseSqrt(len_sq);
    }
    return fallback;
}

fn specular_term(r_dot_v: real, shininess: real) -> real {
    if shininess <= 0.0 {
        return 1.0;
    }
    if r_dot_v <= 0.0 {
        return 0.0;
    }
    return pow(r_dot_v, shininess);
}

// One light's diffuse and specular terms (appendix B) for one blended
// material, about the shading normal n: the seed's formulas (n = +Z) unless
// a normal map bends it, then max(N.L, 0) and R = 2(N.L)N - L, the
// highlight only where the light is in front of the surface and of N.
fn light_terms(m: Material, light_dir: vec3f, v: real3, radiance: vec4f, normal: vec3f) -> real3 {
    let l = safe_normalize_real(real3(light_dir), real3(0.0, 0.0, 1.0));
    var n_dot_l = l.z;
    var r = real3(-l.x, -l.y, l.z);
    if HAS_NORMAL_MAP {
        let n = real3(normal);
        n_dot_l = dot(n, l);
        r = 2.0 * n_dot_l * n - l;
    }
    let light = real3(radiance.rgb);
    var color = real3(m.diffuse.rgb) * light * max(n_dot_l, 0.0);
    if HAS_SPECULAR && l.z > 0.0 && n_dot_l > 0.0 {
        color += real3(m.specular.rgb) * light * specular_term(dot(v, r), real(m.specular.w));
    }
    return color;
}

// Appendix B for one blended material: the ambient term, then each light's
// times how much of it reaches the point (shadow: 1 lit, 0 hidden), about
// the shading normal (+Z without normal maps).
fn phong(m: Material, light_dirs: array<vec3f, MAX_LIGHTS>, view_dir: vec3f, shadow: array<f32, MAX_LIGHTS>, normal: vec3f) -> real3 {
    let v = safe_normalize_real(real3(view_dir), real3(0.0, 0.0, 1.0));
    var color = real3(0.0);
    if HAS_AMBIENT {
        color = real3(m.ambient.rgb) * real3(frame.ambient_light.rgb);
    }
    var dirs = light_dirs;
    var reach = shadow;
    for (var i = 0u; i < light_count(); i++) {
        color += light_terms(m, dirs[i], v, frame.lights[i].radiance, normal) * real(reach[i]);
    }
    return color;
}
