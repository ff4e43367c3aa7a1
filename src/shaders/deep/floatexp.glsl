// Extended-exponent complex numbers: value = m · 2^e with max(|m.x|, |m.y|) in [1, 2), or m = 0 and
// e = FE_ZERO. float32 mantissas, int exponents: deltas far below 1e-38 (and 1e-300) keep 24 bits.
// Mirrored operation by operation by `precision/kernels/pixelMirror.ts` (f32).
const int FE_ZERO = -268435456;

struct FE {
  vec2 m;
  int e;
};

// 2^d as a float built from its bits; 0 below the smallest normal (GPUs flush subnormals anyway).
float fe_pow2(int d) {
  return d < -126 ? 0.0 : intBitsToFloat((min(d, 127) + 127) << 23);
}

FE fe_norm(vec2 m, int e) {
  float t = max(abs(m.x), abs(m.y));
  if (t == 0.0) return FE(vec2(0.0), FE_ZERO);
  int k = ((floatBitsToInt(t) >> 23) & 255) - 127;
  return FE(m * fe_pow2(-k), e + k);
}

FE fe_add(FE a, FE b) {
  if (a.e >= b.e) return fe_norm(a.m + b.m * fe_pow2(b.e - a.e), a.e);
  return fe_norm(b.m + a.m * fe_pow2(a.e - b.e), b.e);
}

FE fe_mul(FE a, FE b) {
  return fe_norm(vec2(a.m.x * b.m.x - a.m.y * b.m.y, a.m.x * b.m.y + a.m.y * b.m.x), a.e + b.e);
}

// |a| < |b| for normalized values.
bool fe_less(FE a, FE b) {
  int d = a.e - b.e;
  if (d < -3) return true;
  if (d > 3) return false;
  return dot(a.m, a.m) * fe_pow2(2 * d) < dot(b.m, b.m);
}

vec2 fe_toVec2(FE a) {
  return a.m * fe_pow2(a.e);
}
