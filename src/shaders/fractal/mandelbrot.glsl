// Mandelbrot / multibrot: z <- z^F_POWER + c from z = 0. Escape: first n >= 1 with |z_n| > bailout.
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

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
#if F_PERIODICITY
  vec2 saved = z;
  int since = 0;
  int window = 8;
#endif
  for (int n = 1; n <= f_iterations; n++) {
#if F_POWER == 2
    z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
#else
    z = cpowi(z, F_POWER) + c;
#endif
    float r2 = dot(z, z);
#slot orbit_step
    if (r2 > f_bailout2) {
      ch.count = float(n);
      ch.cls = 0.0;
      ch.nu = float(n) - log(0.5 * log(r2) / f_logBailout) / log(float(F_POWER));
      return ch;
    }
#if F_PERIODICITY
    // Exact repetition: the float iteration is deterministic, so it cycles forever; the count cannot change.
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
  return ch;
}
