// df64: float-float numbers in a vec2, value x + y with |y| ≤ ulp(x)/2 (about 48 significant bits); a
// complex df64 is a vec4 (re.hi, re.lo, im.hi, im.lo). Error-free transforms of Knuth (twoSum) and Dekker
// (split, twoProd), written without fma: WebGL2 has none. The CPU mirror is `precision/df64/arithmetic.ts`.
//
// d_one is a uniform set to 1.0. GPU compilers may treat float arithmetic as associative and rewrite
// (a + b) − a into b, which turns every error term into 0 and df64 into float32. A product with a value the
// compiler cannot know blocks that rewrite; if it fuses s·d_one − a into an fma, that still rounds once,
// exactly like the plain subtraction.
uniform float d_one;

// a + b = s + e exactly, given |a| ≥ |b| (or a = 0)
vec2 quickTwoSum(float a, float b) {
  float s = a + b;
  return vec2(s, b - (s * d_one - a));
}

// a + b = s + e exactly, any order of magnitude
vec2 twoSum(float a, float b) {
  float s = a + b;
  float bb = s * d_one - a;
  return vec2(s, (a - (s - bb)) + (b - bb));
}

// a = hi + lo with 12-bit halves (Dekker; 4097 = 2^12 + 1), so their products are exact in float32
vec2 df64Split(float a) {
  float c = 4097.0 * a;
  float hi = c - (c * d_one - a);
  return vec2(hi, a - hi);
}

// a · b = p + e exactly
vec2 twoProd(float a, float b) {
  float p = a * b;
  vec2 as = df64Split(a);
  vec2 bs = df64Split(b);
  return vec2(p, ((as.x * bs.x - p) + as.x * bs.y + as.y * bs.x) + as.y * bs.y);
}

// a² = p + e exactly
vec2 twoSqr(float a) {
  float p = a * a;
  vec2 as = df64Split(a);
  return vec2(p, ((as.x * as.x - p) + 2.0 * as.x * as.y) + as.y * as.y);
}

// accurate sum: both error terms are kept, so cancellation (z.re² − z.im²) loses nothing
vec2 df64Add(vec2 a, vec2 b) {
  vec2 s = twoSum(a.x, b.x);
  vec2 t = twoSum(a.y, b.y);
  s = quickTwoSum(s.x, s.y + t.x);
  return quickTwoSum(s.x, s.y + t.y);
}

vec2 df64Mul(vec2 a, vec2 b) {
  vec2 p = twoProd(a.x, b.x);
  return quickTwoSum(p.x, p.y + (a.x * b.y + a.y * b.x));
}

vec2 df64Sqr(vec2 a) {
  vec2 p = twoSqr(a.x);
  return quickTwoSum(p.x, p.y + 2.0 * a.x * a.y);
}

// a < b for normalized values
bool df64Less(vec2 a, vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

vec4 cdfAdd(vec4 a, vec4 b) { return vec4(df64Add(a.xy, b.xy), df64Add(a.zw, b.zw)); }

vec4 cdfMul(vec4 a, vec4 b) {
  vec2 re = df64Add(df64Mul(a.xy, b.xy), -df64Mul(a.zw, b.zw));
  vec2 im = df64Add(df64Mul(a.xy, b.zw), df64Mul(a.zw, b.xy));
  return vec4(re, im);
}

vec4 cdfSqr(vec4 a) {
  // doubling is exact, so 2·re·im costs one product
  return vec4(df64Add(df64Sqr(a.xy), -df64Sqr(a.zw)), 2.0 * df64Mul(a.xy, a.zw));
}

// z^n, integer n ≥ 1, by repeated squaring (the order of `complex/math`'s cpowi and of the CPU mirror)
vec4 cdfPowi(vec4 z, int n) {
  if (n == 2) return cdfSqr(z);
  vec4 r = vec4(1.0, 0.0, 0.0, 0.0);
  vec4 b = z;
  int k = n;
  while (k > 0) {
    if ((k & 1) == 1) r = cdfMul(r, b);
    k >>= 1;
    if (k > 0) b = cdfSqr(b);
  }
  return r;
}
