// Julia: z <- z^p + c from z = the point. Escape: first n >= 0 with |z_n| > bailout.
uniform vec2 f_c;
uniform float f_power;
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

#if F_POWER == 2
#define ESCAPE_STEP(w) (vec2(w.x * w.x - w.y * w.y, 2.0 * w.x * w.y) + f_c)
#elif F_POWER > 0
#define ESCAPE_STEP(w) (cpowi(w, F_POWER) + f_c)
#else
#define ESCAPE_STEP(w) (cpowf(w, f_power) + f_c)
#endif
#define ESCAPE_LOG_POWER log(f_power)

Channels fractal(vec2 point) {
  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);
  vec2 z = point;
  float r2 = dot(z, z);
#slot orbit_init
#slot orbit_step
  if (r2 > f_bailout2) {
    ch.count = 0.0;
    ch.cls = 0.0;
    ch.nu = -log(0.5 * log(r2) / f_logBailout) / log(f_power);
    return ch;
  }
#include <fractal/escapeLoop>
  return ch;
}
