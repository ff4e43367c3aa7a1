// Julia in df64: z <- z^F_POWER + c from z = the pixel's point, c as hi/lo pairs. Escape: first n ≥ 0.
#include <complex/df64>
uniform vec4 f_cDf;  // (re.hi, re.lo, im.hi, im.lo)
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

#define DF64_STEP(w) cdfAdd(cdfPowi(w, F_POWER), f_cDf)
#define ESCAPE_LOG_POWER log(float(F_POWER))

Channels fractalDf64(vec4 point) {
  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);
  vec4 z = point;
  float r2 = z.x * z.x + z.z * z.z;
#slot orbit_init
#slot orbit_step
  if (!(r2 <= f_bailout2)) {
    ch.count = 0.0;
    ch.cls = 0.0;
    ch.nu = -log(0.5 * log(r2) / f_logBailout) / ESCAPE_LOG_POWER;
    return ch;
  }
#include <fractal/escapeDf64>
  return ch;
}
