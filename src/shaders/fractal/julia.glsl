// Julia: z <- z^p + c from z = the point. Escape: first n >= 0 with |z_n| > bailout.
uniform vec2 f_c;
uniform float f_power;
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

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
#if F_PERIODICITY
  vec2 saved = z;
  int since = 0;
  int window = 8;
#endif
  for (int n = 1; n <= f_iterations; n++) {
#if F_POWER == 2
    z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + f_c;
#elif F_POWER > 0
    z = cpowi(z, F_POWER) + f_c;
#else
    z = cpowf(z, f_power) + f_c;
#endif
    r2 = dot(z, z);
#slot orbit_step
    if (r2 > f_bailout2) {
      ch.count = float(n);
      ch.cls = 0.0;
      ch.nu = float(n) - log(0.5 * log(r2) / f_logBailout) / log(f_power);
      return ch;
    }
#if F_PERIODICITY
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
  return ch;
}
