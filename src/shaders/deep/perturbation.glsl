// Perturbation: z = Z_m + δ, Z from the reference orbit texture, δ a Delta: plain float32 pairs
// (`deep/deltaPlain`) or extended-exponent ones (`deep/deltaFe`), whichever the scene includes first.
// δ ← (Z + δ)^p − Z^p (+ δc on the parameter plane), or a bilinear-approximation step δ ← A·δ + B·δc where the BLA
// table says it is valid (see `precision/bla/linearBla.ts`). Rebasing (Zhuoran): when |z| < |δ| or the reference ends,
// continue from the rebase orbit's start with δ = z. Mirrored by `precision/kernels/pixelMirror.ts`.
// Reliability: D = dz/dc is iterated alongside, and every rounding η adds (η / |D|)² to β², the squared
// backward error in pixels; a pixel whose β reaches D_BACKWARD_LIMIT is flagged (class + 2) for the CPU to
// recompute with double deltas.
// Work is split into passes of at most d_passSteps loop steps per pixel (a BLA skip is one step), with
// the state in three RGBA32F textures, so no draw runs long enough to trip a GPU watchdog:
//   state 0: (δ.m, δ.e, m), m the orbit index, stored as −(m + 1) once on the rebase orbit
//   state 1: (count, class + 2 if unreliable, nu, trap); count ≥ 0 escaped, −1 bounded, ≤ −2 still running
//            at iteration −count − 2
//   state 2: (D.m, D.e, β²)
// With D_KEEP (a frame whose limit may be raised), states 3–5 hold a checkpoint in the same form: the state
// before the first BLA skip the limit refused (state 3–5 count 1: none). A higher limit's path is the same up
// to there, so a raise continues the pixel from it; a pixel at the limit with none refused continues from its
// own state, marked class 4: its rebase test, which the last iteration leaves out, comes first.
precision highp sampler2D;
uniform sampler2D d_orbit;  // RGBA32F (m.x, m.y, e, 0), D_ORBIT_WIDTH texels a row
uniform sampler2D d_bla;    // RGBA32F, two texels an entry: (A.m, B.m), (A.e, B.e, log2 R, min |Z|)
uniform sampler2D d_state0; // the previous pass's state, tile-sized (ignored by the first pass)
uniform sampler2D d_state1;
uniform sampler2D d_state2;
#if D_KEEP
uniform sampler2D d_state3;
uniform sampler2D d_state4;
uniform sampler2D d_state5;
#endif
uniform int d_mainLength;   // points of the main orbit, Z_0..Z_{len-1}
uniform int d_rebaseStart;  // first texel of the rebase orbit
uniform int d_rebaseLength;
// BLA levels of the main orbit, and per level the entries and the first entry, four levels an ivec4
// (std140 packs int arrays one per 16 bytes); the same for the rebase orbit (dynamical plane; the main one on the
// parameter plane)
uniform int d_blaLevels;
uniform ivec4 d_blaCount[D_BLA_MAX_LEVELS / 4];
uniform ivec4 d_blaOffset[D_BLA_MAX_LEVELS / 4];
uniform int d_blaLevelsB;
uniform ivec4 d_blaCountB[D_BLA_MAX_LEVELS / 4];
uniform ivec4 d_blaOffsetB[D_BLA_MAX_LEVELS / 4];
uniform int d_firstPass;       // 1 on the first pass of a tile (an int: naga and std140 take no bools)
uniform int d_passSteps;
uniform int f_iterations;
uniform float f_bailout2;
uniform float f_logBailout;
uniform float r_pixelMant;  // pixel size = r_pixelMant · 2^r_pixelExp
uniform int r_pixelExp;

// the delta arithmetic: plain float32 or extended exponent, chosen by the scene for the view's depth
#slot delta

layout(location = 1) out vec4 d_fragState1;
layout(location = 2) out vec4 d_fragState2;
#if D_KEEP
layout(location = 3) out vec4 d_fragState3;
layout(location = 4) out vec4 d_fragState4;
layout(location = 5) out vec4 d_fragState5;
// the pixel's checkpoint, and where the last lookup's refused skip would have landed (D_NO_LANDING: none)
vec4 d_keep0;
vec4 d_keep1;
vec4 d_keep2;
const int D_NO_LANDING = 0x7fffffff;
int d_landing;

// A skip refused by the limit, the end of its table or its last level: a limit past its landing may take it
// (an entry a shorter orbit's table lacks ends past that orbit, so past the limit).
void d_refuse(int landing) {
  if (landing > f_iterations) d_landing = landing;
}
#endif

const float D_U = 5.9604645e-8;  // unit roundoff of float32, 2^-24

// the width is a power of two: masks and shifts, since integer division is slow on CPU-emulated GPUs
ivec2 d_texel(int k) {
  return ivec2(k & (D_ORBIT_WIDTH - 1), k >> D_ORBIT_SHIFT);
}

Delta orbitAt(int k) {
  vec4 t = texelFetch(d_orbit, d_texel(k), 0);
  return dl_texel(t.xy, t.z);
}

// Adds a rounding of k·u·(|x| + |y|) to β², measured as a shift of c in pixels.
float d_commit(float beta2, float k, Delta x, Delta y, Deriv D) {
  float b = k * D_U * dl_pixels2(x, y, D);
  return min(beta2 + b * b, 1e30);
}

// One perturbation step of δ; adds its roundings to β².
Delta perturbStep(Delta Z, Delta d, Delta dc, Deriv D, inout float beta2) {
#if F_POWER == 2
  Delta t1;
  Delta t2;
  Delta r = dl_step2(Z, d, dc, !bool(D_DYNAMICAL), t1, t2);
  beta2 = d_commit(beta2, float(D_STEP_ROUNDINGS), t1, t2, D);
  return r;
#else
  // Σ_k binom(p, k) Z^(p−k) δ^k by Horner in δ
  Delta acc = dl_offset(vec2(1.0, 0.0), 0);
  float coef = 1.0;
  for (int k = F_POWER - 1; k >= 1; k--) {
    coef = coef * float(k + 1) / float(F_POWER - k);
    Delta zp = dl_offset(vec2(coef, 0.0), 0);
    for (int j = 0; j < F_POWER - k; j++) zp = dl_mul(zp, Z);
    acc = dl_add(zp, dl_mul(d, acc));
  }
  Delta r = dl_mul(d, acc);
  beta2 = d_commit(beta2, float(D_STEP_ROUNDINGS * F_POWER), r, dl_zero(), D);
#if D_DYNAMICAL
  return r;
#else
  return dl_add(r, dc);
#endif
#endif
}

// D ← p z^(p−1) D (+ 1 on the parameter plane).
Deriv derivativeStep(vec2 z, Deriv D) {
  Deriv t = dv_mulz(D, z * float(F_POWER));
  for (int k = 2; k < F_POWER; k++) t = dv_mulz(t, z);
#if D_DYNAMICAL
  return t;
#else
  return dv_add1(t);
#endif
}

// The longest valid BLA skip from orbit index m at iteration it: its entry and length (0: none).
int blaSkip(int m, int it, Delta d, bool onRebase, out int entry) {
  entry = -1;
#if D_KEEP
  d_landing = D_NO_LANDING;
#endif
  int s = m - 1;
  int levels = onRebase ? d_blaLevelsB : d_blaLevels;
  // most steps start unaligned: leave before taking a logarithm
  if (m < 1 || (s & ((1 << D_BLA_MIN_LEVEL) - 1)) != 0) return 0;
  if (levels == 0) {
#if D_KEEP
    d_refuse(it + (1 << D_BLA_MIN_LEVEL));
#endif
    return 0;
  }
  float logD = dl_log2(d);
  int len = 0;
  for (int k = 0; k < D_BLA_MAX_LEVELS; k++) {
    int lev = D_BLA_MIN_LEVEL + k;
    if ((s & ((1 << lev) - 1)) != 0) break;
    int j = s >> lev;
    int count = onRebase ? d_blaCountB[k >> 2][k & 3] : d_blaCount[k >> 2][k & 3];
    if (k >= levels || j >= count || it + (1 << lev) > f_iterations) {
#if D_KEEP
      d_refuse(it + (1 << lev));
#endif
      break;
    }
    int q = (onRebase ? d_blaOffsetB[k >> 2][k & 3] : d_blaOffset[k >> 2][k & 3]) + j;
    if (!(logD < texelFetch(d_bla, d_texel(2 * q + 1), 0).z)) break;
    entry = q;
    len = 1 << lev;
  }
  return len;
}

// Rebasing (Zhuoran) after a step: where |z| < |δ| or the reference ends, δ becomes z and the orbit goes on
// from the rebase orbit's start. Not after the last iteration: a rebase there would only add rounding.
void rebaseTest(int it, Deriv D, inout Delta Z, inout Delta d, inout Delta w, inout int base, inout int len,
                inout int m, inout bool onRebase, inout float beta2) {
  if (it < f_iterations && (m == len - 1 || dl_less(w, d))) {
    // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
    beta2 = d_commit(beta2, float(D_REBASE_ROUNDINGS), Z, w, D);
    d = w;
    base = d_rebaseStart;
    len = d_rebaseLength;
    m = 0;
    onRebase = true;
    Z = orbitAt(base);
    w = dl_add(Z, d);
  }
}

// One pass of one pixel: the state it leaves for the next pass (state 1 holds the raw channels).
void fractalPass(Delta dc, out vec4 state0, out vec4 state1, out vec4 state2) {
  Channels ch = Channels(-2.0, 1.0, -1.0, 0.0);
  Delta d = dl_zero();
  Deriv D = dv_const(0.0);
  int m = 0;
  int it = 0;
  bool onRebase = false;
  float beta2 = 0.0;
  bool testFirst = false;
#if D_KEEP
  d_keep1 = vec4(1.0, 0.0, 0.0, 0.0);
#endif
  if (d_firstPass != 0) {
#slot orbit_init
#if D_DYNAMICAL
    d = dc;
    D = dv_const(1.0);
#endif
  } else {
    ivec2 p = ivec2(gl_FragCoord.xy);
    state0 = texelFetch(d_state0, p, 0);
    state1 = texelFetch(d_state1, p, 0);
    state2 = texelFetch(d_state2, p, 0);
#if D_KEEP
    d_keep0 = texelFetch(d_state3, p, 0);
    d_keep1 = texelFetch(d_state4, p, 0);
    d_keep2 = texelFetch(d_state5, p, 0);
    testFirst = state1.y > 3.5;
    if (testFirst) state1.y = 1.0;
#endif
    if (state1.x > -1.5) return;  // finished in an earlier pass
    ch = Channels(state1.x, state1.y, state1.z, state1.w);
    it = int(-state1.x) - 2;
    d = dl_unpack(state0);
    onRebase = state0.w < 0.0;
    m = onRebase ? int(-state0.w) - 1 : int(state0.w);
    D = dv_unpack(state2);
    beta2 = state2.w;
  }
  int base = onRebase ? d_rebaseStart : 0;
  int len = onRebase ? d_rebaseLength : d_mainLength;
  Delta Z = orbitAt(base + m);
  Delta w = dl_add(Z, d);
  if (testFirst) rebaseTest(it, D, Z, d, w, base, len, m, onRebase, beta2);
  bool escaped = false;
  float r2 = 0.0;
#if D_DYNAMICAL
  if (d_firstPass != 0) {
    vec2 z = dl_vec(w);
    r2 = dot(z, z);
#slot orbit_step
    escaped = r2 > f_bailout2;
  }
#endif
  for (int k = 0; k < d_passSteps; k++) {
    if (escaped || it >= f_iterations) break;
    int entry;
    int skip = blaSkip(m, it, d, onRebase, entry);
#if D_KEEP
    if (d_landing != D_NO_LANDING && d_keep1.x > -1.5) {
      d_keep0 = dl_pack(d, onRebase ? -float(m + 1) : float(m));
      d_keep1 = vec4(-float(it) - 2.0, ch.cls, ch.nu, ch.trap);
      d_keep2 = dv_pack(D, beta2);
    }
#endif
    if (skip > 0) {
      vec4 t0 = texelFetch(d_bla, d_texel(2 * entry), 0);
      vec4 t1 = texelFetch(d_bla, d_texel(2 * entry + 1), 0);
      // β: the skip's roundings (3) and its dropped terms, u of each of its `skip` steps, in quadrature
      Delta Ad = dl_entryMul(t0.xy, t1.x, d);
      D = dv_entryMul(t0.xy, t1.x, D);
#if D_DYNAMICAL
      d = Ad;
      beta2 = d_commit(beta2, float(D_BLA_ROUNDINGS) + sqrt(float(skip)), Ad, dl_zero(), D);
#else
      Delta Bc = dl_entryMul(t0.zw, t1.y, dc);
      D = dv_entryAdd(D, t0.zw, t1.y);
      d = dl_add(Ad, Bc);
      beta2 = d_commit(beta2, float(D_BLA_ROUNDINGS) + sqrt(float(skip)), Ad, Bc, D);
#endif
      ch.trap = min(ch.trap, t1.w);
      m += skip;
      it += skip;
    } else {
      // z_0 = 0 on the parameter plane: D_1 = 1
      if (it == 0 && !bool(D_DYNAMICAL)) D = dv_const(1.0);
      else D = derivativeStep(dl_vec(w), D);
      d = perturbStep(Z, d, dc, D, beta2);
      m++;
      it++;
    }
    Z = orbitAt(base + m);
    w = dl_add(Z, d);
    vec2 z = dl_vec(w);
    r2 = dot(z, z);
#slot orbit_step
    if (r2 > f_bailout2) {
      escaped = true;
      break;
    }
    rebaseTest(it, D, Z, d, w, base, len, m, onRebase, beta2);
  }
  bool unreliable = !(beta2 < D_BACKWARD_LIMIT * D_BACKWARD_LIMIT);
  if (escaped) {
    ch.count = float(it);
    ch.cls = unreliable ? 2.0 : 0.0;
    ch.nu = float(it) - log(0.5 * log(r2) / f_logBailout) / log(float(F_POWER));
  } else if (it >= f_iterations) {
    ch.count = -1.0;
    ch.cls = unreliable ? 3.0 : 1.0;
  } else {
    ch.count = -float(it) - 2.0;
  }
  state0 = dl_pack(d, onRebase ? -float(m + 1) : float(m));
  state1 = vec4(ch.count, ch.cls, ch.nu, ch.trap);
  state2 = dv_pack(D, beta2);
}
