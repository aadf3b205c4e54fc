enable f16;
// phongmix: the lighting precision of the f16 module (see lighting.wgsl).
alias real = f16;
alias real3 = vec3h;
// The smallest normal f16: squared lengths below it count as zero.
const LIGHTING_EPS_SQ: real = 6.104e-5;

