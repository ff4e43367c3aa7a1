// Soft shadows: march toward the light; the least estimate/distance ratio on the way, times the sharpness,
// is the light that gets through (Quílez). Stops at the bounding sphere.
#include <raymarch/march>
uniform float c_shadowSharpness;

float softShadow(vec3 p, vec3 l, float eps) {
  float light = 1.0;
  float t = 2.0 * eps;
  Orbit o;
  for (int k = 0; k < 128; k++) {
    vec3 q = p + t * l;
    if (dot(q, q) > f_bound * f_bound) break;
    float d = fractalDE(q, o);
    if (d < 0.5 * eps) return 0.0;
    light = min(light, c_shadowSharpness * d / t);
    t += max(d * r_stepFactor, eps);
  }
  return clamp(light, 0.0, 1.0);
}
