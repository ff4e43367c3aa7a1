// df64: float-float numbers in a vec2f, value x + y with |y| ≤ ulp(x)/2 (about 48 significant bits); a
// complex df64 is a vec4f (re.hi, re.lo, im.hi, im.lo). Error-free transforms of Knuth (twoSum) and Dekker
// (split, twoProd), written without fma: WGSL promises none. The CPU mirror is `precision/df64/arithmetic.ts`.
//
// d_one is a uniform set to 1.0. WGSL has no `precise`, and a compiler that treats float arithmetic as
// associative rewrites (a + b) − a into b, which turns every error term into 0 and df64 into float32. A
// product with a value the compiler cannot know blocks that rewrite; an fma of s·d_one − a still rounds
// once, exactly like the plain subtraction. Whether an adapter keeps the transforms exact is not assumed:
// the renderer draws df64 only after its self-test (`renderers/webgpu/df64SelfTest.ts`) passed there.
#uniform d_one: f32;

// a + b = s + e exactly, given |a| ≥ |b| (or a = 0)
fn quickTwoSum(a: f32, b: f32) -> vec2f {
  let s = a + b;
  return vec2f(s, b - (s * u.d_one - a));
}

// a + b = s + e exactly, any order of magnitude
fn twoSum(a: f32, b: f32) -> vec2f {
  let s = a + b;
  let bb = s * u.d_one - a;
  return vec2f(s, (a - (s - bb)) + (b - bb));
}

// a = hi + lo with 12-bit halves (Dekker; 4097 = 2^12 + 1), so their products are exact in float32
fn df64Split(a: f32) -> vec2f {
  let c = 4097.0 * a;
  let hi = c - (c * u.d_one - a);
  return vec2f(hi, a - hi);
}

// a · b = p + e exactly
fn twoProd(a: f32, b: f32) -> vec2f {
  let p = a * b;
  let as_ = df64Split(a);
  let bs = df64Split(b);
  return vec2f(p, ((as_.x * bs.x - p) + as_.x * bs.y + as_.y * bs.x) + as_.y * bs.y);
}

// a² = p + e exactly
fn twoSqr(a: f32) -> vec2f {
  let p = a * a;
  let as_ = df64Split(a);
  return vec2f(p, ((as_.x * as_.x - p) + 2.0 * as_.x * as_.y) + as_.y * as_.y);
}

// accurate sum: both error terms are kept, so cancellation (z.re² − z.im²) loses nothing
fn df64Add(a: vec2f, b: vec2f) -> vec2f {
  var s = twoSum(a.x, b.x);
  let t = twoSum(a.y, b.y);
  s = quickTwoSum(s.x, s.y + t.x);
  return quickTwoSum(s.x, s.y + t.y);
}

fn df64Mul(a: vec2f, b: vec2f) -> vec2f {
  let p = twoProd(a.x, b.x);
  return quickTwoSum(p.x, p.y + (a.x * b.y + a.y * b.x));
}

fn df64Sqr(a: vec2f) -> vec2f {
  let p = twoSqr(a.x);
  return quickTwoSum(p.x, p.y + 2.0 * a.x * a.y);
}

// a < b for normalized values
fn df64Less(a: vec2f, b: vec2f) -> bool { return a.x < b.x || (a.x == b.x && a.y < b.y); }

fn cdfAdd(a: vec4f, b: vec4f) -> vec4f { return vec4f(df64Add(a.xy, b.xy), df64Add(a.zw, b.zw)); }

fn cdfMul(a: vec4f, b: vec4f) -> vec4f {
  let re = df64Add(df64Mul(a.xy, b.xy), -df64Mul(a.zw, b.zw));
  let im = df64Add(df64Mul(a.xy, b.zw), df64Mul(a.zw, b.xy));
  return vec4f(re, im);
}

fn cdfSqr(a: vec4f) -> vec4f {
  // doubling is exact, so 2·re·im costs one product
  return vec4f(df64Add(df64Sqr(a.xy), -df64Sqr(a.zw)), 2.0 * df64Mul(a.xy, a.zw));
}

// z^n, integer n ≥ 1, by repeated squaring (the order of `complex/math`'s cpowi and of the CPU mirror)
fn cdfPowi(z: vec4f, n: i32) -> vec4f {
  if (n == 2) { return cdfSqr(z); }
  var r = vec4f(1.0, 0.0, 0.0, 0.0);
  var b = z;
  var k = n;
  while (k > 0) {
    if ((k & 1) == 1) { r = cdfMul(r, b); }
    k = k >> 1u;
    if (k > 0) { b = cdfSqr(b); }
  }
  return r;
}
