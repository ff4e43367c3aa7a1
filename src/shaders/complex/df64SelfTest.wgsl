// The df64 self-test (`renderers/webgpu/df64SelfTest.ts`): each invocation runs the error-free transforms
// and a df64 multiply-add chain on one case, for the page to compare bit for bit with their exact values.
// A case is two vec4f: (a, b, 0, 0) floats, |a| ≥ |b|, and (x.hi, x.lo, y.hi, y.lo) two df64s; its results
// are four vec4f, in the order of `DF64_OPERATIONS`.
#include <complex/df64>
@group(0) @binding(1) var<storage, read> cases: array<vec4f>;
@group(0) @binding(2) var<storage, read_write> results: array<vec4f>;

const CHAIN_STEPS = 24;

@compute @workgroup_size(1)
fn selfTest(@builtin(global_invocation_id) id: vec3u) {
  let k = id.x;
  let a = cases[2u * k].x;
  let b = cases[2u * k].y;
  let xy = cases[2u * k + 1u];
  results[4u * k] = vec4f(twoSum(a, b), twoProd(a, b));
  results[4u * k + 1u] = vec4f(twoSqr(a), quickTwoSum(a, b));
  results[4u * k + 2u] = vec4f(df64Add(xy.xy, xy.zw), df64Mul(xy.xy, xy.zw));
  // z <- z² + c from z = c: the multiply-add chain of an escape-time step
  var z = xy;
  for (var n = 0; n < CHAIN_STEPS; n++) { z = cdfAdd(cdfSqr(z), xy); }
  results[4u * k + 3u] = z;
}
