// df64 division, for the programs whose map divides (the twin of df64Div.glsl; the CPU mirror is
// `precision/df64/arithmetic.ts`).
#include <complex/df64>

// a / b: the float32 quotient of the high parts, then one correction by the df64 remainder a − q·b. A zero
// b gives inf or NaN, as float32 division does; the df64 escape loop counts that as an escape.
fn df64Div(a: vec2f, b: vec2f) -> vec2f {
  let q1 = a.x / b.x;
  let r = df64Add(a, -df64Mul(vec2f(q1, 0.0), b));
  let q2 = r.x / b.x;
  return quickTwoSum(q1, q2);
}

// a / b = a·conj(b) / |b|², both scaled by a power of two near 1/max(|Re b|, |Im b|) so that |b|² neither
// overflows nor underflows (scaling by a power of two is exact, so which one the log2 picks changes
// nothing); b = 0 gives 0, as `cdiv` does in float32.
fn cdfDiv(a: vec4f, b: vec4f) -> vec4f {
  let s = max(abs(b.x), abs(b.z));
  if (s == 0.0) { return vec4f(0.0); }
  let k = exp2(-clamp(floor(log2(s)), -126.0, 126.0));
  let sa = a * k;
  let sb = b * k;
  let d = df64Add(df64Sqr(sb.xy), df64Sqr(sb.zw));
  let re = df64Add(df64Mul(sa.xy, sb.xy), df64Mul(sa.zw, sb.zw));
  let im = df64Add(df64Mul(sa.zw, sb.xy), -df64Mul(sa.xy, sb.zw));
  return vec4f(df64Div(re, d), df64Div(im, d));
}
