// Newton basin: z <- z - a f(z)/f'(z) from z = the point, for f = z^p + C or f = prod (z - r_k) (F_NEWTON_ROOTS).
// Classified by the distance to a known root (CPU-computed, ordered by argument): cls = root index, -1 none.
// NEWTON_LOG2_MAX, NEWTON_FAR, NEWTON_STALL2 and NEWTON_TINY2 are defines from fractals/escape/newton.ts.
uniform vec2 f_roots[F_ROOT_COUNT];     // distinct roots
uniform float f_rootTol2[F_ROOT_COUNT]; // converged within this squared distance
uniform float f_capture2[F_ROOT_COUNT]; // a stalled step this close (squared) still counts as converged
uniform vec2 f_a;                       // relaxation
uniform int f_iterations;
#if F_NEWTON_ROOTS
uniform float f_mult[F_ROOT_COUNT];     // multiplicities
#else
uniform float f_power;
uniform vec2 f_cUnit;     // C / |C|
uniform float f_log2AbsC; // log2 |C|, -1e30 for C = 0
#endif

// Nearest root and its squared distance; |z| < NEWTON_FAR keeps the squares finite.
int newtonNearest(vec2 z, out float d2) {
  int best = 0;
  vec2 w = z - f_roots[0];
  d2 = dot(w, w);
  for (int k = 1; k < F_ROOT_COUNT; k++) {
    w = z - f_roots[k];
    float dk = dot(w, w);
    if (dk < d2) { d2 = dk; best = k; }
  }
  return best;
}

// The step a f/f' at z; false where it is undefined (the derivative vanishes).
bool newtonStep(vec2 z, out vec2 delta) {
#if F_NEWTON_ROOTS
  // f'/f = sum m_k / (z - r_k): no powers, so nothing overflows and a multiple root converges to full
  // precision (the expanded polynomial would stall near sqrt(eps)). z is never on a root here.
  vec2 s = vec2(0.0);
  for (int k = 0; k < F_ROOT_COUNT; k++) {
    vec2 w = z - f_roots[k];
    s += f_mult[k] * vec2(w.x, -w.y) / dot(w, w);
  }
  if (s == vec2(0.0)) return false;
  delta = cdiv(f_a, s);
#else
  // f/f' = (z + C z^(1-p)) / p, with C z^(1-p) = |C| |z|^(1-p) (C/|C|) conj(z/|z|)^(p-1): the magnitude in
  // logs, clamped, so z^16 at |z| = 300 never overflows and z -> 0 gives a large finite step.
  float r2 = dot(z, z);
  if (r2 < NEWTON_TINY2) return false;
  float magnitude = exp2(min(f_log2AbsC + (1.0 - f_power) * 0.5 * log2(r2), NEWTON_LOG2_MAX));
  vec2 u = z * inversesqrt(r2);
  vec2 w = magnitude * cmul(f_cUnit, cpowi(vec2(u.x, -u.y), F_POWER - 1));
  delta = cmul(f_a, (z + w) / f_power);
#endif
  return true;
}

Channels fractal(vec2 point) {
  Channels ch = Channels(-1.0, -1.0, -1.0, 0.0);
  vec2 z = point;
  float r2 = dot(z, z);
#slot orbit_init
#slot orbit_step
  float d2;
  int k = newtonNearest(z, d2);
  if (d2 <= f_rootTol2[k]) {
    ch.count = 0.0;
    ch.cls = float(k);
    ch.nu = 0.0;
#if !F_ORBIT_TRAP
    ch.trap = sqrt(d2);
#endif
    return ch;
  }
  // Brent's cycle detection: an orbit that repeats exactly never converges, so stopping changes nothing.
  vec2 saved = z;
  int since = 0;
  int window = 8;
  for (int n = 1; n <= f_iterations; n++) {
    vec2 delta;
    if (!newtonStep(z, delta)) break;
    vec2 next = z - delta;
    // Diverged; the negated test also catches inf and NaN, so no NaN reaches a pixel.
    if (!(max(abs(next.x), abs(next.y)) < NEWTON_FAR)) break;
    vec2 prev = z;
    z = next;
    r2 = dot(z, z);
#slot orbit_step
    k = newtonNearest(z, d2);
    float tol2 = f_rootTol2[k];
    bool stalled = dot(delta, delta) <= NEWTON_STALL2 * max(1.0, r2);
    if (d2 <= tol2 || (stalled && d2 <= f_capture2[k])) {
      ch.count = float(n);
      ch.cls = float(k);
      ch.nu = float(n);
      if (d2 <= tol2) {
        // Continuous count: where log(distance) crosses log(tolerance) between the last two iterates.
        vec2 wp = prev - f_roots[k];
        float lp = log(dot(wp, wp));
        float den = lp - log(max(d2, NEWTON_TINY2));
        ch.nu = den > 0.0 ? float(n) - 1.0 + clamp((lp - log(tol2)) / den, 0.0, 1.0) : float(n);
      }
#if !F_ORBIT_TRAP
      ch.trap = sqrt(d2);
#endif
      return ch;
    }
    if (stalled || z == saved) break;
    since++;
    if (since == window) { saved = z; since = 0; window *= 2; }
  }
#if !F_ORBIT_TRAP
  ch.trap = min(sqrt(d2), NEWTON_FAR);
#endif
  return ch;
}
