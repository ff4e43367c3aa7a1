// Perturbation, the WGSL twin of `deep/perturbation.glsl` as a compute pass: z = Z_m + δ, Z from the
// reference orbit buffer, δ a Delta: plain float32 pairs (`deep/deltaPlain`) or extended-exponent ones
// (`deep/deltaFe`). δ ← (Z + δ)^p − Z^p (+ δc on the parameter plane), or a bilinear-approximation step
// δ ← A·δ + B·δc where the BLA table says it is valid (see `precision/bla/linearBla.ts`). Rebasing
// (Zhuoran): when |z| < |δ| or the reference ends, continue from the rebase orbit's start with δ = z.
// Reliability: D = dz/dc is iterated alongside, and every rounding η adds (η / |D|)² to β², the squared
// backward error in pixels; a pixel whose β reaches D_BACKWARD_LIMIT is flagged (class + 2) for the CPU to
// recompute with double deltas.
// Work is split into dispatches of at most d_passSteps loop steps per pixel (a BLA skip is one step), the
// state kept in three storage buffers of the tile, one vec4f a pixel, read and written in place:
//   state 0: (δ.m, δ.e, m), m the orbit index, stored as −(m + 1) once on the rebase orbit
//   state 1: (count, class + 2 if unreliable, nu, trap); count ≥ 0 escaped, −1 bounded, ≤ −2 still running
//            at iteration −count − 2
//   state 2: (D.m, D.e, β²)
// With D_KEEP (a frame whose limit may be raised), a fourth buffer holds a checkpoint per pixel, three vec4f
// in the same form: the state before the first BLA skip the limit refused (its count 1: none). A higher
// limit's path is the same up to there, so a raise continues the pixel from it; a pixel at the limit with none
// refused continues from its own state, marked class 4: its rebase test, which the last iteration leaves out,
// comes first.
#uniform d_mainLength: i32;   // points of the main orbit, Z_0..Z_{len-1}
#uniform d_rebaseStart: i32;  // first point of the rebase orbit in the orbit buffer
#uniform d_rebaseLength: i32;
#uniform d_blaLevels: i32;    // BLA levels of the main orbit, and of the rebase orbit (B)
#uniform d_blaLevelsB: i32;
#uniform d_firstPass: i32;    // 1 on the first pass of a tile
#uniform d_passSteps: i32;
#uniform f_iterations: i32;
#uniform f_bailout2: f32;
#uniform f_logBailout: f32;
#uniform r_pixelMant: f32;    // pixel size = r_pixelMant · 2^r_pixelExp
#uniform r_pixelExp: i32;

// (m.x, m.y, e, 0) per point: the main orbit, then (dynamical plane) the rebase orbit
@group(0) @binding(1) var<storage, read> d_orbit: array<vec4f>;
// two vec4f an entry: (A.m, B.m), (A.e, B.e, log2 R, min |Z|)
@group(0) @binding(2) var<storage, read> d_bla: array<vec4f>;
// per level of the main orbit its entry count, then its first entry; then the same for the rebase orbit
@group(0) @binding(3) var<storage, read> d_levels: array<i32>;
@group(0) @binding(4) var<storage, read_write> d_state0: array<vec4f>;
@group(0) @binding(5) var<storage, read_write> d_state1: array<vec4f>;
@group(0) @binding(6) var<storage, read_write> d_state2: array<vec4f>;
// pixels still iterating after this pass (the renderer clears it before each pass)
@group(0) @binding(7) var<storage, read_write> d_running: atomic<u32>;
#if D_KEEP
// three vec4f a pixel: the checkpoint a raise of the limit continues from
@group(0) @binding(8) var<storage, read_write> d_kept: array<vec4f>;
var<private> d_keep0: vec4f;
var<private> d_keep1: vec4f;
var<private> d_keep2: vec4f;
const D_NO_LANDING: i32 = 0x7fffffff;
// where the last lookup's refused skip would have landed (D_NO_LANDING: none)
var<private> d_landing: i32;

// A skip refused by the limit, the end of its table or its last level: a limit past its landing may take it
// (an entry a shorter orbit's table lacks ends past that orbit, so past the limit).
fn d_refuse(landing: i32) {
  if (landing > u.f_iterations) { d_landing = landing; }
}
#endif

// the delta arithmetic: plain float32 or extended exponent, chosen by the scene for the view's depth
#slot delta

const D_U: f32 = 5.9604645e-8;  // unit roundoff of float32, 2^-24

fn orbitAt(k: i32) -> Delta {
  let t = d_orbit[k];
  return dl_texel(t.xy, t.z);
}

// Adds a rounding of k·u·(|x| + |y|) to β², measured as a shift of c in pixels.
fn d_commit(beta2: f32, k: f32, x: Delta, y: Delta, D: Deriv) -> f32 {
  let b = k * D_U * dl_pixels2(x, y, D);
  return min(beta2 + b * b, 1e30);
}

// One perturbation step of δ; adds its roundings to β².
fn perturbStep(Z: Delta, d: Delta, dc: Delta, D: Deriv, beta2: ptr<function, f32>) -> Delta {
#if F_POWER == 2
  let s = dl_step2(Z, d, dc, !D_DYNAMICAL);
  *beta2 = d_commit(*beta2, f32(D_STEP_ROUNDINGS), s.t1, s.t2, D);
  return s.r;
#else
  // Σ_k binom(p, k) Z^(p−k) δ^k by Horner in δ
  var acc = dl_offset(vec2f(1.0, 0.0), 0);
  var coef = 1.0;
  for (var k = F_POWER - 1; k >= 1; k--) {
    coef = coef * f32(k + 1) / f32(F_POWER - k);
    var zp = dl_offset(vec2f(coef, 0.0), 0);
    for (var j = 0; j < F_POWER - k; j++) { zp = dl_mul(zp, Z); }
    acc = dl_add(zp, dl_mul(d, acc));
  }
  let r = dl_mul(d, acc);
  *beta2 = d_commit(*beta2, f32(D_STEP_ROUNDINGS * F_POWER), r, dl_zero(), D);
#if D_DYNAMICAL
  return r;
#else
  return dl_add(r, dc);
#endif
#endif
}

// D ← p z^(p−1) D (+ 1 on the parameter plane).
fn derivativeStep(z: vec2f, D: Deriv) -> Deriv {
  var t = dv_mulz(D, z * f32(F_POWER));
  for (var k = 2; k < F_POWER; k++) { t = dv_mulz(t, z); }
#if D_DYNAMICAL
  return t;
#else
  return dv_add1(t);
#endif
}

// The longest valid BLA skip from orbit index m at iteration it: its length (0: none) and entry.
struct BlaSkip {
  len: i32,
  entry: i32,
}
fn blaSkip(m: i32, it: i32, d: Delta, onRebase: bool) -> BlaSkip {
  var found = BlaSkip(0, -1);
#if D_KEEP
  d_landing = D_NO_LANDING;
#endif
  let s = m - 1;
  let levels = select(u.d_blaLevels, u.d_blaLevelsB, onRebase);
  // most steps start unaligned: leave before taking a logarithm
  if (m < 1 || (s & ((1 << D_BLA_MIN_LEVEL) - 1)) != 0) { return found; }
  if (levels == 0) {
#if D_KEEP
    d_refuse(it + (1 << D_BLA_MIN_LEVEL));
#endif
    return found;
  }
  let logD = dl_log2(d);
  let table = select(0, 2 * D_BLA_MAX_LEVELS, onRebase);
  for (var k = 0; k < D_BLA_MAX_LEVELS; k++) {
    let lev = u32(D_BLA_MIN_LEVEL + k);
    if ((s & ((1 << lev) - 1)) != 0) { break; }
    let j = s >> lev;
    if (k >= levels || j >= d_levels[table + k] || it + (1 << lev) > u.f_iterations) {
#if D_KEEP
      d_refuse(it + (1 << lev));
#endif
      break;
    }
    let q = d_levels[table + D_BLA_MAX_LEVELS + k] + j;
    if (!(logD < d_bla[2 * q + 1].z)) { break; }
    found = BlaSkip(1 << lev, q);
  }
  return found;
}

// Where the pixel is on the reference: orbit index, first point of its orbit, that orbit's length.
struct OrbitPlace {
  m: i32,
  base: i32,
  len: i32,
  onRebase: bool,
}

// Rebasing (Zhuoran) after a step: where |z| < |δ| or the reference ends, δ becomes z and the orbit goes on
// from the rebase orbit's start. Not after the last iteration: a rebase there would only add rounding.
fn rebaseTest(it: i32, D: Deriv, Z: ptr<function, Delta>, d: ptr<function, Delta>, w: ptr<function, Delta>,
              at: ptr<function, OrbitPlace>, beta2: ptr<function, f32>) {
  if (it < u.f_iterations && ((*at).m == (*at).len - 1 || dl_less(*w, *d))) {
    // δ becomes Z + δ: that sum rounds, and Z itself is stored rounded
    *beta2 = d_commit(*beta2, f32(D_REBASE_ROUNDINGS), *Z, *w, D);
    *d = *w;
    *at = OrbitPlace(0, u.d_rebaseStart, u.d_rebaseLength, true);
    *Z = orbitAt(u.d_rebaseStart);
    *w = dl_add(*Z, *d);
  }
}

struct PassState {
  s0: vec4f,
  s1: vec4f,
  s2: vec4f,
}

// One pass of pixel p of the tile: the state it leaves for the next pass (state 1 holds the raw channels).
fn fractalPass(dc: Delta, p: u32) -> PassState {
  var ch = Channels(-2.0, 1.0, -1.0, 0.0);
  var d = dl_zero();
  var D = dv_const(0.0);
  var m = 0;
  var it = 0;
  var onRebase = false;
  var beta2 = 0.0;
  var testFirst = false;
#if D_KEEP
  d_keep1 = vec4f(1.0, 0.0, 0.0, 0.0);
#endif
  if (u.d_firstPass != 0) {
#slot orbit_init
#if D_DYNAMICAL
    d = dc;
    D = dv_const(1.0);
#endif
  } else {
    let s0 = d_state0[p];
    var s1 = d_state1[p];
    let s2 = d_state2[p];
#if D_KEEP
    d_keep0 = d_kept[3u * p];
    d_keep1 = d_kept[3u * p + 1u];
    d_keep2 = d_kept[3u * p + 2u];
    testFirst = s1.y > 3.5;
    if (testFirst) { s1.y = 1.0; }
#endif
    if (s1.x > -1.5) { return PassState(s0, s1, s2); }  // finished in an earlier pass
    ch = Channels(s1.x, s1.y, s1.z, s1.w);
    it = i32(-s1.x) - 2;
    d = dl_unpack(s0);
    onRebase = s0.w < 0.0;
    m = select(i32(s0.w), i32(-s0.w) - 1, onRebase);
    D = dv_unpack(s2);
    beta2 = s2.w;
  }
  var at = OrbitPlace(
    m,
    select(0, u.d_rebaseStart, onRebase),
    select(u.d_mainLength, u.d_rebaseLength, onRebase),
    onRebase,
  );
  var Z = orbitAt(at.base + at.m);
  var w = dl_add(Z, d);
  if (testFirst) { rebaseTest(it, D, &Z, &d, &w, &at, &beta2); }
  var escaped = false;
  var r2 = 0.0;
#if D_DYNAMICAL
  if (u.d_firstPass != 0) {
    let z = dl_vec(w);
    r2 = dot(z, z);
#slot orbit_step
    escaped = r2 > u.f_bailout2;
  }
#endif
  for (var k = 0; k < u.d_passSteps; k++) {
    if (escaped || it >= u.f_iterations) { break; }
    let skip = blaSkip(at.m, it, d, at.onRebase);
#if D_KEEP
    if (d_landing != D_NO_LANDING && d_keep1.x > -1.5) {
      d_keep0 = dl_pack(d, select(f32(at.m), -f32(at.m + 1), at.onRebase));
      d_keep1 = vec4f(-f32(it) - 2.0, ch.cls, ch.nu, ch.trap);
      d_keep2 = dv_pack(D, beta2);
    }
#endif
    if (skip.len > 0) {
      let t0 = d_bla[2 * skip.entry];
      let t1 = d_bla[2 * skip.entry + 1];
      // β: the skip's roundings (3) and its dropped terms, u of each of its `skip` steps, in quadrature
      let Ad = dl_entryMul(t0.xy, t1.x, d);
      D = dv_entryMul(t0.xy, t1.x, D);
#if D_DYNAMICAL
      d = Ad;
      beta2 = d_commit(beta2, f32(D_BLA_ROUNDINGS) + sqrt(f32(skip.len)), Ad, dl_zero(), D);
#else
      let Bc = dl_entryMul(t0.zw, t1.y, dc);
      D = dv_entryAdd(D, t0.zw, t1.y);
      d = dl_add(Ad, Bc);
      beta2 = d_commit(beta2, f32(D_BLA_ROUNDINGS) + sqrt(f32(skip.len)), Ad, Bc, D);
#endif
      ch.trap = min(ch.trap, t1.w);
      at.m += skip.len;
      it += skip.len;
    } else {
      // z_0 = 0 on the parameter plane: D_1 = 1
      if (it == 0 && !D_DYNAMICAL) {
        D = dv_const(1.0);
      } else {
        D = derivativeStep(dl_vec(w), D);
      }
      d = perturbStep(Z, d, dc, D, &beta2);
      at.m++;
      it++;
    }
    Z = orbitAt(at.base + at.m);
    w = dl_add(Z, d);
    let z = dl_vec(w);
    r2 = dot(z, z);
#slot orbit_step
    if (r2 > u.f_bailout2) {
      escaped = true;
      break;
    }
    rebaseTest(it, D, &Z, &d, &w, &at, &beta2);
  }
  let unreliable = !(beta2 < D_BACKWARD_LIMIT * D_BACKWARD_LIMIT);
  if (escaped) {
    ch.count = f32(it);
    ch.cls = select(0.0, 2.0, unreliable);
    ch.nu = f32(it) - log(0.5 * log(r2) / u.f_logBailout) / log(f32(F_POWER));
  } else if (it >= u.f_iterations) {
    ch.count = -1.0;
    ch.cls = select(1.0, 3.0, unreliable);
  } else {
    ch.count = -f32(it) - 2.0;
  }
  return PassState(
    dl_pack(d, select(f32(at.m), -f32(at.m + 1), at.onRebase)),
    vec4f(ch.count, ch.cls, ch.nu, ch.trap),
    dv_pack(D, beta2),
  );
}
