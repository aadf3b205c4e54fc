// phongmix: the two-material per-fragment Phong fragment stage in half
// precision (f16 arithmetic), for the quality ladder on adapters with
// `shader-f16`: lighting.wgsl with `real` = f16. Its vertex stage is
// vs_phong from phong.wgsl (same interface).

@fragment
fn fs_phong_f16(f: PhongVarying) -> @location(0) vec4f {
    return vec4f(vec3f(phong(material_at(sample_beta(f.tex_coord)), light_dirs(f), f.view_dir, shadows_at(f.position, f.normal))), 1.0);
}
