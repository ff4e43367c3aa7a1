// Iteration fraction, the paper's "percent" (§5.1): count / iterations through a curve, in [0, 1].
// Bounded pixels (count < 0, NaN included) give 1. Call: float t = iterationFraction(ch);
uniform float c_iterations; // the fractal's iteration cap, >= 1
uniform int c_curve;        // 0 linear, 1 sqrt, 2 log

float iterationFraction(Channels ch) {
  if (!(ch.count >= 0.0)) return 1.0;
  float k = min(ch.count, c_iterations);
  if (c_curve == 1) return clamp(sqrt(k / c_iterations), 0.0, 1.0);
  if (c_curve == 2) return clamp(log(1.0 + k) / log(1.0 + c_iterations), 0.0, 1.0);
  return clamp(k / c_iterations, 0.0, 1.0);
}
