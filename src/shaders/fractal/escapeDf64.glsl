// The df64 escape-time loop shared by Mandelbrot and Julia, included inside `fractalDf64()`. Expects a
// complex df64 `z`, `ch`, DF64_STEP(z), ESCAPE_LOG_POWER and the f_iterations / f_bailout2 / f_logBailout
// uniforms. Same channels and conventions as `fractal/escapeLoop`: count is the first n in 1..f_iterations
// with |z_n| > bailout. |z|² is taken from the high parts: a relative 2^-23 on the bailout test only moves
// an escape that grazes the bailout circle.
  int escapedAt = 0;
  float escapedR2 = 0.0;
#if F_PERIODICITY
  vec4 saved = z;
  int since = 0;
  int window = 8;
#endif
  for (int n = 1; n <= f_iterations; n++) {
    z = DF64_STEP(z);
    float r2 = z.x * z.x + z.z * z.z;
    // An overflowed power gives inf, or NaN once inf − inf meets a twoSum: count it as the largest float,
    // so it escapes (a NaN would fail `r2 > b²` to the cap) and nu and the trap stay finite.
    r2 = r2 <= 3.4e38 ? r2 : 3.4e38;
#slot orbit_step
    if (r2 > f_bailout2) {
      escapedAt = n;
      escapedR2 = r2;
      break;
    }
#if F_PERIODICITY
    // exact repetition of the df64 state: the iteration is deterministic, so it cycles forever
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
  if (escapedAt != 0) {
    ch.count = float(escapedAt);
    ch.cls = 0.0;
    ch.nu = float(escapedAt) - log(0.5 * log(escapedR2) / f_logBailout) / ESCAPE_LOG_POWER;
  }
