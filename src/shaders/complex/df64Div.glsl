// df64 division, for the programs whose map divides (the CPU mirror is `precision/df64/arithmetic.ts`).
#include <complex/df64>

// a / b: the float32 quotient of the high parts, then one correction by the df64 remainder a − q·b. A zero
// b gives inf or NaN, as float32 division does; the df64 escape loop counts that as an escape.
vec2 df64Div(vec2 a, vec2 b) {
  float q1 = a.x / b.x;
  vec2 r = df64Add(a, -df64Mul(vec2(q1, 0.0), b));
  float q2 = r.x / b.x;
  return quickTwoSum(q1, q2);
}

// a / b = a·conj(b) / |b|², both scaled by a power of two near 1/max(|Re b|, |Im b|) so that |b|² neither
// overflows nor underflows (scaling by a power of two is exact, so which one the log2 picks changes
// nothing); b = 0 gives 0, as `cdiv` does in float32.
vec4 cdfDiv(vec4 a, vec4 b) {
  float s = max(abs(b.x), abs(b.z));
  if (s == 0.0) return vec4(0.0);
  float k = exp2(-clamp(floor(log2(s)), -126.0, 126.0));
  vec4 sa = a * k;
  vec4 sb = b * k;
  vec2 d = df64Add(df64Sqr(sb.xy), df64Sqr(sb.zw));
  vec2 re = df64Add(df64Mul(sa.xy, sb.xy), df64Mul(sa.zw, sb.zw));
  vec2 im = df64Add(df64Mul(sa.zw, sb.xy), -df64Mul(sa.xy, sb.zw));
  return vec4(df64Div(re, d), df64Div(im, d));
}
