// phongmix: the two-material per-fragment Phong fragment stage in half
// precision (f16 arithmetic), for the quality ladder on adapters with
// `shader-f16`. Built as `enable f16;` + common.wgsl + this file; its vertex
// stage is vs_phong from phong.wgsl (same interface).

// Smallest normal f16: squared lengths below it count as zero.
const NORMALIZE_EPS_SQ_H: f16 = 6.104e-5h;

fn safe_normalize_h(v: vec3h, fallback: vec3h) -> vec3h {
    let len_sq = dot(v, v);
    if len_sq > NORMALIZE_EPS_SQ_H {
        return v * inverseSqrt(len_sq);
    }
    return fallback;
}

fn specular_term_h(r_dot_v: f16, shininess: f16) -> f16 {
    if shininess <= 0.0h {
        return 1.0h;
    }
    if r_dot_v <= 0.0h {
        return 0.0h;
    }
    return pow(r_dot_v, shininess);
}

fn phong_h(m: Material, light_dir: vec3f, view_dir: vec3f) -> vec3h {
    let l = safe_normalize_h(vec3h(light_dir), vec3h(0.0h, 0.0h, 1.0h));
    let v = safe_normalize_h(vec3h(view_dir), vec3h(0.0h, 0.0h, 1.0h));
    let r = vec3h(-l.x, -l.y, l.z);
    let light = vec3h(frame.light_color.rgb);
    var color = vec3h(m.diffuse.rgb) * light * max(l.z, 0.0h);
    if HAS_AMBIENT {
        color += vec3h(m.ambient.rgb) * vec3h(frame.ambient_light.rgb);
    }
    if HAS_SPECULAR && l.z > 0.0h {
        color += vec3h(m.specular.rgb) * light * specular_term_h(dot(v, r), f16(m.specular.w));
    }
    return color;
}

@fragment
fn fs_phong_f16(f: PhongVarying) -> @location(0) vec4f {
    return vec4f(vec3f(phong_h(material_at(sample_beta(f.tex_coord)), f.light_dir, f.view_dir)), 1.0);
}
