// Mandelbox: z <- scale·sphereFold(boxFold(z)) + c, z0 = c. Box fold reflects at ±limit
// (clamp(z, -L, L)·2 - z); sphere fold scales by fixed²/min² inside min, fixed²/r² inside fixed.
#include <distance/orbit>
uniform float f_bound; // radius of a sphere about the origin holding the surface
uniform float f_scale;
uniform float f_foldLimit;
uniform float f_minRadius2;
uniform float f_fixedRadius2;
uniform int f_iterations;
uniform float f_bailout2;

float fractalDE(vec3 p, inout Orbit orbit) {
  vec3 z = p;
  float dr = 1.0;
  orbit.trap = length(z);
  orbit.iterations = float(f_iterations);
  for (int n = 0; n < f_iterations; n++) {
    z = clamp(z, -f_foldLimit, f_foldLimit) * 2.0 - z;
    float r2 = dot(z, z);
    float f = r2 < f_minRadius2 ? f_fixedRadius2 / f_minRadius2 : (r2 < f_fixedRadius2 ? f_fixedRadius2 / r2 : 1.0);
    z = f_scale * f * z + p;
    dr = dr * f * abs(f_scale) + 1.0;
    r2 = dot(z, z);
    orbit.trap = min(orbit.trap, sqrt(r2));
    if (r2 > f_bailout2) {
      orbit.iterations = float(n + 1);
      break;
    }
  }
  return length(z) / dr;
}
