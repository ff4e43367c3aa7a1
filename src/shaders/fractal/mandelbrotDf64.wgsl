// Mandelbrot / multibrot in df64: z <- z^F_POWER + c from z = 0, c the pixel's point as complex df64.
#include <complex/df64>
#uniform f_iterations: i32;
#uniform f_bailout2: f32;
#uniform f_logBailout: f32;

fn df64Step(w: vec4f, c: vec4f, n: i32) -> vec4f { return cdfAdd(cdfPowi(w, F_POWER), c); }
fn df64LogPower() -> f32 { return log(f32(F_POWER)); }

fn fractalDf64(c: vec4f) -> Channels {
  var ch = Channels(-1.0, 1.0, -1.0, 0.0);
#if F_INTERIOR_CHECK
  // Main cardioid and period-2 bulb, tested in df64: a float32 test would call points near the boundary
  // (the cusp at 1/4, say) inside.
  let xq = df64Add(c.xy, vec2f(-0.25, 0.0));
  let y2 = df64Sqr(c.zw);
  let q = df64Add(df64Sqr(xq), y2);
  if (df64Less(df64Mul(q, df64Add(q, xq)), 0.25 * y2)) { return ch; }
  if (df64Less(df64Add(df64Sqr(df64Add(c.xy, vec2f(1.0, 0.0))), y2), vec2f(0.0625, 0.0))) { return ch; }
#endif
  var z = vec4f(0.0);
#slot orbit_init
#include <fractal/escapeDf64>
  return ch;
}
