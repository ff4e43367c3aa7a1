// Menger sponge on [-1, 1]³ (after Quílez): the cube's distance, cut by each level's middle cross.
// Orbit: trap = the level whose hole is nearest (as a fraction), iterations = that level.
#include <distance/orbit>
uniform float f_bound; // radius of a sphere about the origin holding the surface
uniform int f_iterations;

float fractalDE(vec3 p, inout Orbit orbit) {
  vec3 q = abs(p) - 1.0;
  float d = length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
  float s = 1.0;
  orbit.trap = 1.0;
  orbit.iterations = 0.0;
  for (int m = 0; m < f_iterations; m++) {
    vec3 a = mod(p * s, 2.0) - 1.0;
    s *= 3.0;
    vec3 r = abs(1.0 - 3.0 * abs(a));
    float da = max(r.x, r.y);
    float db = max(r.y, r.z);
    float dc = max(r.z, r.x);
    float c = (min(da, min(db, dc)) - 1.0) / s;
    if (c > d) {
      d = c;
      orbit.iterations = float(m + 1);
      orbit.trap = min(da, min(db, dc)) / 3.0;
    }
  }
  return d;
}
