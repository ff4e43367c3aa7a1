// Mandelbulb / Juliabulb (F_JULIA): White–Nylander triplex power z <- z^n + c. F_POLAR measures the
// angle from the z axis; the default (the paper's) measures latitude. Distance 0.5·log r·r/dr.
#include <distance/orbit>
uniform float f_bound; // radius of a sphere about the origin holding the surface
uniform float f_power;
uniform int f_iterations;
uniform float f_bailout;
#if F_JULIA
uniform vec3 f_c;
#endif

float fractalDE(vec3 p, inout Orbit orbit) {
#if F_JULIA
  vec3 c = f_c;
#else
  vec3 c = p;
#endif
  vec3 z = p;
  float dr = 1.0;
  float r = length(z);
  orbit.trap = r;
  orbit.iterations = float(f_iterations);
  for (int n = 0; n < f_iterations; n++) {
    if (r > f_bailout) {
      orbit.iterations = float(n);
      break;
    }
#if F_JULIA
    dr = f_power * pow(r, f_power - 1.0) * dr;
#else
    dr = f_power * pow(r, f_power - 1.0) * dr + 1.0;
#endif
    if (r > 0.0) {
#if F_POLAR
      float theta = acos(clamp(z.z / r, -1.0, 1.0)) * f_power;
#else
      float theta = asin(clamp(z.z / r, -1.0, 1.0)) * f_power;
#endif
      float phi = atan(z.y, z.x) * f_power;
      float rn = pow(r, f_power);
#if F_POLAR
      z = rn * vec3(sin(theta) * cos(phi), sin(theta) * sin(phi), cos(theta)) + c;
#else
      z = rn * vec3(cos(theta) * cos(phi), cos(theta) * sin(phi), sin(theta)) + c;
#endif
    } else {
      z = c;
    }
    r = length(z);
    orbit.trap = min(orbit.trap, r);
  }
  if (r == 0.0) return -1.0;
  return dr > 0.0 ? 0.5 * log(r) * r / dr : 0.0;
}
