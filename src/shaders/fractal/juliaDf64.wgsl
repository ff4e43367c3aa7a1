// Julia in df64: z <- z^F_POWER + c from z = the pixel's point, c as hi/lo pairs. Escape: first n ≥ 0.
#include <complex/df64>
#uniform f_cDf: vec4f; // (re.hi, re.lo, im.hi, im.lo)
#uniform f_iterations: i32;
#uniform f_bailout2: f32;
#uniform f_logBailout: f32;

fn df64Step(w: vec4f, c: vec4f, n: i32) -> vec4f { return cdfAdd(cdfPowi(w, F_POWER), c); }
fn df64LogPower() -> f32 { return log(f32(F_POWER)); }

fn fractalDf64(point: vec4f) -> Channels {
  var ch = Channels(-1.0, 1.0, -1.0, 0.0);
  let c = u.f_cDf;
  var z = point;
  let r2 = z.x * z.x + z.z * z.z;
#slot orbit_init
#slot orbit_step
  if (!(r2 <= u.f_bailout2)) {
    ch.count = 0.0;
    ch.cls = 0.0;
    ch.nu = -log(0.5 * log(r2) / u.f_logBailout) / df64LogPower();
    return ch;
  }
#include <fractal/escapeDf64>
  return ch;
}
