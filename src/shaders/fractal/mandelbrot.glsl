// Mandelbrot / multibrot: z <- z^F_POWER + c from z = 0. Escape: first n >= 1 with |z_n| > bailout.
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

#if F_POWER == 2
#define ESCAPE_STEP(w) (vec2(w.x * w.x - w.y * w.y, 2.0 * w.x * w.y) + c)
#else
#define ESCAPE_STEP(w) (cpowi(w, F_POWER) + c)
#endif
#define ESCAPE_LOG_POWER log(float(F_POWER))

Channels fractal(vec2 c) {
  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);
#if F_INTERIOR_CHECK
  // Main cardioid and period-2 bulb are bounded: no iteration needed.
  float xq = c.x - 0.25;
  float q = xq * xq + c.y * c.y;
  if (q * (q + xq) < 0.25 * c.y * c.y) return ch;
  if ((c.x + 1.0) * (c.x + 1.0) + c.y * c.y < 0.0625) return ch;
#endif
  vec2 z = vec2(0.0);
#slot orbit_init
#include <fractal/escapeLoop>
  return ch;
}
