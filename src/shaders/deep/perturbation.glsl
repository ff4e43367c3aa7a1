// Perturbation: z_n = Z_m + δ_n, Z from the reference orbit texture, δ in extended-exponent float32.
// δ ← (Z + δ)^p − Z^p (+ δc for Mandelbrot). Rebasing (Zhuoran): when |z| < |δ| or the reference ends,
// continue from the rebase orbit's start with δ = z. A rebase that cancels more than D_LOSS_BITS bits marks
// the pixel unreliable; the renderer recomputes those on the CPU with double deltas.
// The iterations run in passes: each draw advances every pixel through iterations [d_passStart, d_passEnd)
// from the state the previous draw left in two RGBA32F textures (all values exact in float32), so no draw
// runs long enough to trip a GPU watchdog whatever the iteration count.
//   state 0: (δ.m, δ.e, m), m the orbit index, stored as −(m + 1) once on the rebase orbit
//   state 1: the raw channels so far (count, class + 2 if unreliable, nu, trap); count ≥ 0 once escaped
#include <deep/floatexp>
precision highp sampler2D;
uniform sampler2D d_orbit;  // RGBA32F (m.x, m.y, e, 0), D_ORBIT_WIDTH texels a row
uniform sampler2D d_state0; // the previous pass's state, tile-sized (ignored by the first pass)
uniform sampler2D d_state1;
uniform int d_mainLength;         // points of the main orbit, Z_0..Z_{len-1}
uniform int d_rebaseStart;        // first texel of the rebase orbit
uniform int d_rebaseLength;
uniform int d_passStart;          // first iteration of this pass; D_FIRST_N on the first pass
uniform int d_passEnd;            // one past its last iteration, at most f_iterations + 1
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;

layout(location = 1) out vec4 d_fragState;

#if D_JULIA
const int D_FIRST_N = 0;
#else
const int D_FIRST_N = 1;
#endif

FE orbitAt(int k) {
  vec4 t = texelFetch(d_orbit, ivec2(k % D_ORBIT_WIDTH, k / D_ORBIT_WIDTH), 0);
  return FE(t.xy, int(t.z));
}

FE perturbStep(FE Z, FE d, FE dc) {
#if F_POWER == 2
  FE t1 = FE(2.0 * vec2(Z.m.x * d.m.x - Z.m.y * d.m.y, Z.m.x * d.m.y + Z.m.y * d.m.x), Z.e + d.e);
  FE t2 = FE(vec2(d.m.x * d.m.x - d.m.y * d.m.y, 2.0 * d.m.x * d.m.y), 2 * d.e);
  int emax = max(t1.e, t2.e);
#if D_JULIA
  return fe_norm(t1.m * fe_pow2(t1.e - emax) + t2.m * fe_pow2(t2.e - emax), emax);
#else
  emax = max(emax, dc.e);
  return fe_norm(t1.m * fe_pow2(t1.e - emax) + t2.m * fe_pow2(t2.e - emax) + dc.m * fe_pow2(dc.e - emax), emax);
#endif
#else
  // Σ_k binom(p, k) Z^(p−k) δ^k by Horner in δ
  FE acc = FE(vec2(1.0, 0.0), 0);
  float coef = 1.0;
  for (int k = F_POWER - 1; k >= 1; k--) {
    coef = coef * float(k + 1) / float(F_POWER - k);
    FE zp = fe_norm(vec2(coef, 0.0), 0);
    for (int j = 0; j < F_POWER - k; j++) zp = fe_mul(zp, Z);
    acc = fe_add(zp, fe_mul(d, acc));
  }
  FE r = fe_mul(d, acc);
#if D_JULIA
  return r;
#else
  return fe_add(r, dc);
#endif
#endif
}

// One pass of one pixel: the state it leaves for the next pass (state 1 holds the raw channels).
void fractalPass(FE dc, out vec4 state0, out vec4 state1) {
  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);
  FE d = FE(vec2(0.0), FE_ZERO);
  int m = 0;
  bool onRebase = false;
  bool unreliable = false;
  if (d_passStart == D_FIRST_N) {
#slot orbit_init
#if D_JULIA
    d = dc;
#endif
  } else {
    ivec2 p = ivec2(gl_FragCoord.xy);
    state0 = texelFetch(d_state0, p, 0);
    state1 = texelFetch(d_state1, p, 0);
    if (state1.x >= 0.0) return;  // escaped in an earlier pass
    unreliable = state1.y >= 2.0;
    ch = Channels(state1.x, state1.y - (unreliable ? 2.0 : 0.0), state1.z, state1.w);
    d = FE(state0.xy, int(state0.z));
    onRebase = state0.w < 0.0;
    m = onRebase ? int(-state0.w) - 1 : int(state0.w);
  }
  int base = onRebase ? d_rebaseStart : 0;
  int len = onRebase ? d_rebaseLength : d_mainLength;
  for (int n = d_passStart; n < d_passEnd; n++) {
    if (n > 0) {
      d = perturbStep(orbitAt(base + m), d, dc);
      m++;
    }
    FE Z = orbitAt(base + m);
    FE w = fe_add(Z, d);
    vec2 z = fe_toVec2(w);
    float r2 = dot(z, z);
#slot orbit_step
    if (r2 > f_bailout2) {
      ch.count = float(n);
      ch.cls = 0.0;
      ch.nu = float(n) - log(0.5 * log(r2) / f_logBailout) / log(float(F_POWER));
      break;
    }
    bool end = m == len - 1;
    if (end || fe_less(w, d)) {
      if (!end && max(Z.e, d.e) - w.e > D_LOSS_BITS) unreliable = true;
      d = w;
      base = d_rebaseStart;
      len = d_rebaseLength;
      m = 0;
      onRebase = true;
    }
  }
  state0 = vec4(d.m, float(d.e), onRebase ? -float(m + 1) : float(m));
  state1 = vec4(ch.count, ch.cls + (unreliable ? 2.0 : 0.0), ch.nu, ch.trap);
}
