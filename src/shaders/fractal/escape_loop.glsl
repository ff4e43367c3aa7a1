// The escape-time loop shared by Mandelbrot and Julia, included inside `fractal()`. Expects `z`, `ch`,
// ESCAPE_STEP(z), ESCAPE_LOG_POWER and the f_iterations / f_bailout2 / f_logBailout uniforms.
// Count: the first n in 1..f_iterations with |z_n| > bailout.
#if F_UNROLL
  // Four iterations per pass and one branch: the first escaping step is picked afterwards, so the count is
  // the one a step-by-step loop gives (an overflow past the escape cannot matter: comparisons are in order).
  // Periodicity is checked between chunks of 32 iterations, so the hot loop carries none of it.
#if F_PERIODICITY
  vec2 saved = z;
  int window = 1;
  int since = 0;
#endif
  for (int n = 0; n < f_iterations;) {
    int chunkEnd = min(n + 32, f_iterations);
    for (; n < chunkEnd; n += 4) {
      vec2 z1 = ESCAPE_STEP(z);
      float r1 = dot(z1, z1);
      vec2 z2 = ESCAPE_STEP(z1);
      float r2 = dot(z2, z2);
      vec2 z3 = ESCAPE_STEP(z2);
      float r3 = dot(z3, z3);
      vec2 z4 = ESCAPE_STEP(z3);
      float r4 = dot(z4, z4);
      if (r1 > f_bailout2 || r2 > f_bailout2 || r3 > f_bailout2 || r4 > f_bailout2) {
        int k = r1 > f_bailout2 ? 1 : r2 > f_bailout2 ? 2 : r3 > f_bailout2 ? 3 : 4;
        if (n + k > f_iterations) return ch;
        float r = k == 1 ? r1 : k == 2 ? r2 : k == 3 ? r3 : r4;
        ch.count = float(n + k);
        ch.cls = 0.0;
        ch.nu = float(n + k) - log(0.5 * log(r) / f_logBailout) / ESCAPE_LOG_POWER;
        return ch;
      }
      z = z4;
    }
#if F_PERIODICITY
    // Exact repetition: the float iteration is deterministic, so it cycles forever; the count cannot change.
    if (z == saved) return ch;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
#else
#if F_PERIODICITY
  vec2 saved = z;
  int since = 0;
  int window = 8;
#endif
  for (int n = 1; n <= f_iterations; n++) {
    z = ESCAPE_STEP(z);
    float r2 = dot(z, z);
#slot orbit_step
    if (r2 > f_bailout2) {
      ch.count = float(n);
      ch.cls = 0.0;
      ch.nu = float(n) - log(0.5 * log(r2) / f_logBailout) / ESCAPE_LOG_POWER;
      return ch;
    }
#if F_PERIODICITY
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
#endif
