// phongmix: the lighting precision of the f32 modules (see lighting.wgsl).
alias real = f32;
alias real3 = vec3f;
// Squared lengths below this count as zero.
const LIGHTING_EPS_SQ: real = 1e-24;

