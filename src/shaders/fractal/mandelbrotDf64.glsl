// Mandelbrot / multibrot in df64: z <- z^F_POWER + c from z = 0, c the pixel's point as complex df64.
#include <complex/df64>
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

#define DF64_STEP(w) cdfAdd(cdfPowi(w, F_POWER), c)
#define ESCAPE_LOG_POWER log(float(F_POWER))

Channels fractalDf64(vec4 c) {
  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);
#if F_INTERIOR_CHECK
  // Main cardioid and period-2 bulb, tested in df64: a float32 test would call points near the boundary
  // (the cusp at 1/4, say) inside.
  vec2 xq = df64Add(c.xy, vec2(-0.25, 0.0));
  vec2 y2 = df64Sqr(c.zw);
  vec2 q = df64Add(df64Sqr(xq), y2);
  if (df64Less(df64Mul(q, df64Add(q, xq)), 0.25 * y2)) return ch;
  if (df64Less(df64Add(df64Sqr(df64Add(c.xy, vec2(1.0, 0.0))), y2), vec2(0.0625, 0.0))) return ch;
#endif
  vec4 z = vec4(0.0);
#slot orbit_init
#include <fractal/escapeDf64>
  return ch;
}
