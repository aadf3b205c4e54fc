// phongmix: the two-material per-fragment Phong fragment stage in half
// precision (f16 arithmetic), for the quality ladder on adapters with
// `shader-f16`: lighting.wgsl with `real` = f16. Its vertex stage is
// vs_phong from phong.wgsl (same interface).

@fragment
fn fs_phong_f16(f: PhongVarying) -> @location(0) vec4f {
    return vec4f(vec3f(phong_fragment(f)), 1.0);
}
