// Deltas with an extended exponent (FE: float32 mantissa pair, int exponent), for views whose pixels or
// deltas leave float32's range (below ~1e-31): the perturbation loop's arithmetic, one implementation of
// the interface `deep/deltaPlain` also provides. D = dz/dc is an FE too.
#include <deep/floatexp>
#define Delta FE
#define Deriv FE

Delta dl_zero() { return FE(vec2(0.0), FE_ZERO); }
Delta dl_offset(vec2 m, int e) { return fe_norm(m, e); }
// a texel (m.x, m.y, e) of the orbit or of a BLA entry
Delta dl_texel(vec2 m, float e) { return fe_norm(m, int(e)); }
Delta dl_add(Delta a, Delta b) { return fe_add(a, b); }
Delta dl_mul(Delta a, Delta b) { return fe_mul(a, b); }
vec2 dl_vec(Delta a) { return fe_toVec2(a); }
bool dl_less(Delta a, Delta b) { return fe_less(a, b); }
float dl_log2(Delta a) { return float(a.e) + 0.5 * log2(dot(a.m, a.m)); }
vec4 dl_pack(Delta a, float w) { return vec4(a.m, float(a.e), w); }
Delta dl_unpack(vec4 t) { return FE(t.xy, int(t.z)); }

// 2Zδ + δ² (+ δc), each term at its own exponent, summed at the largest; t1 and t2 return the terms
// (for the rounding estimate)
Delta dl_step2(Delta Z, Delta d, Delta dc, bool addC, out Delta t1, out Delta t2) {
  t1 = FE(2.0 * vec2(Z.m.x * d.m.x - Z.m.y * d.m.y, Z.m.x * d.m.y + Z.m.y * d.m.x), Z.e + d.e);
  t2 = FE(vec2(d.m.x * d.m.x - d.m.y * d.m.y, 2.0 * d.m.x * d.m.y), 2 * d.e);
  int emax = max(t1.e, t2.e);
  if (!addC) return fe_norm(t1.m * fe_pow2(t1.e - emax) + t2.m * fe_pow2(t2.e - emax), emax);
  emax = max(emax, dc.e);
  return fe_norm(t1.m * fe_pow2(t1.e - emax) + t2.m * fe_pow2(t2.e - emax) + dc.m * fe_pow2(dc.e - emax), emax);
}

Deriv dv_const(float v) { return fe_norm(vec2(v, 0.0), 0); }
Deriv dv_mulz(Deriv D, vec2 s) { return fe_norm(vec2(s.x * D.m.x - s.y * D.m.y, s.x * D.m.y + s.y * D.m.x), D.e); }
// BLA coefficients arrive as (mantissa pair, exponent) texels
Delta dl_entryMul(vec2 m, float e, Delta d) { return fe_mul(fe_norm(m, int(e)), d); }
Deriv dv_entryMul(vec2 m, float e, Deriv D) { return fe_mul(fe_norm(m, int(e)), D); }
Deriv dv_entryAdd(Deriv D, vec2 m, float e) { return fe_add(D, fe_norm(m, int(e))); }
Deriv dv_add1(Deriv a) { return fe_add(a, FE(vec2(1.0, 0.0), 0)); }
vec4 dv_pack(Deriv D, float w) { return vec4(D.m, float(D.e), w); }
Deriv dv_unpack(vec4 t) { return FE(t.xy, int(t.z)); }

// (|x| + |y|) / (|D| · pixel), bounded from above through max-norms (|v| ≤ √2 |v|∞): the backward error
// of two rounded terms in pixels
float dl_pixels2(Delta x, Delta y, Deriv D) {
  float dm = max(abs(D.m.x), abs(D.m.y));
  float sx = max(abs(x.m.x), abs(x.m.y)) * fe_pow2(x.e - D.e - r_pixelExp);
  float sy = max(abs(y.m.x), abs(y.m.y)) * fe_pow2(y.e - D.e - r_pixelExp);
  if (dm == 0.0) return sx + sy == 0.0 ? 0.0 : 1e30;
  return 1.4142135 * (sx + sy) / (dm * r_pixelMant);
}
