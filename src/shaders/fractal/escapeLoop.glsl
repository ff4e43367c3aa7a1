// The escape-time loop shared by Mandelbrot and Julia, included inside `fractal()`. Expects `z`, `ch`,
// ESCAPE_STEP(z), ESCAPE_LOG_POWER and the f_iterations / f_bailout2 / f_logBailout uniforms.
// Count: the first n in 1..f_iterations with |z_n| > bailout.
// The loops leave by `break` and the result is written after them: a `return` inside a loop makes
// SwiftShader (and some GPU compilers) carry a per-lane exit mask through every iteration.
  int escapedAt = 0;
  float escapedR2 = 0.0;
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
      // one vector compare, not four short-circuit branches; an overflow to inf still compares greater
      if (any(greaterThan(vec4(r1, r2, r3, r4), vec4(f_bailout2)))) {
        int k = r1 > f_bailout2 ? 1 : r2 > f_bailout2 ? 2 : r3 > f_bailout2 ? 3 : 4;
        escapedAt = n + k;
        escapedR2 = k == 1 ? r1 : k == 2 ? r2 : k == 3 ? r3 : r4;
        break;
      }
      z = z4;
    }
    if (escapedAt != 0) break;
#if F_PERIODICITY
    // Exact repetition: the float iteration is deterministic, so it cycles forever; the count cannot change.
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
  // a block may run past the cap: an escape after it does not count
  if (escapedAt > f_iterations) escapedAt = 0;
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
      escapedAt = n;
      escapedR2 = r2;
      break;
    }
#if F_PERIODICITY
    if (z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
#endif
  if (escapedAt != 0) {
    ch.count = float(escapedAt);
    ch.cls = 0.0;
    ch.nu = float(escapedAt) - log(0.5 * log(escapedR2) / f_logBailout) / ESCAPE_LOG_POWER;
  }
