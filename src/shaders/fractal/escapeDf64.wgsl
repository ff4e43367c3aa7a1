// The df64 escape-time loop shared by the df64 fractals, included inside `fractalDf64()`. Expects a complex
// df64 `var z`, `var ch`, `c`, df64Step(z, c, n) (n the 1-based iteration number, by which a hybrid picks its
// map) and df64LogPower() and the f_iterations / f_bailout2 / f_logBailout uniforms. Same channels and
// conventions as `fractal/escapeLoop`: count is the first n in 1..f_iterations with |z_n| > bailout. |z|² is
// taken from the high parts: a relative 2^-23 on the bailout test only moves an escape that grazes the
// bailout circle. The loop leaves by `break` (see escapeLoop).
  var escapedAt = 0;
  var escapedR2 = 0.0;
#if F_PERIODICITY
  var saved = z;
  var since = 0;
  var window = 8;
#endif
  for (var n = 1; n <= u.f_iterations; n++) {
    z = df64Step(z, c, n);
    // An overflowed power gives inf, or NaN once inf − inf meets a twoSum: count it as the largest float,
    // so it escapes (a NaN would fail `r2 > b²` to the cap) and nu and the trap stay finite.
    let r2raw = z.x * z.x + z.z * z.z;
    let r2 = select(3.4e38, r2raw, r2raw <= 3.4e38);
#slot orbit_step
    if (r2 > u.f_bailout2) {
      escapedAt = n;
      escapedR2 = r2;
      break;
    }
#if F_PERIODICITY
    // exact repetition of the df64 state: the iteration is deterministic, so it cycles forever
    if (all(z == saved)) { break; }
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
#endif
  }
  if (escapedAt != 0) {
    ch.count = f32(escapedAt);
    ch.cls = 0.0;
    ch.nu = f32(escapedAt) - log(0.5 * log(escapedR2) / u.f_logBailout) / df64LogPower();
  }
