// Kaleidoscopic IFS: fold by the mirrors of a tetrahedron (or octahedron, F_OCTAHEDRAL), scale about
// f_offset, repeat; distance (|z| - radius)·scale^-n with n the folds done.
#include <distance/orbit>
uniform float f_bound; // radius of a sphere about the origin holding the surface
uniform float f_scale;
uniform vec3 f_offset;
uniform int f_iterations;
uniform float f_radius;
uniform float f_bailout2;

float fractalDE(vec3 p, inout Orbit orbit) {
  vec3 z = p;
  int n = 0;
  orbit.trap = length(z);
  for (; n < f_iterations && dot(z, z) <= f_bailout2; n++) {
#if F_OCTAHEDRAL
    z = abs(z);
    if (z.x < z.y) z.xy = z.yx;
    if (z.x < z.z) z.xz = z.zx;
    if (z.y < z.z) z.yz = z.zy;
#else
    if (z.x + z.y < 0.0) z.xy = -z.yx;
    if (z.x + z.z < 0.0) z.xz = -z.zx;
    if (z.y + z.z < 0.0) z.zy = -z.yz;
#endif
    z = z * f_scale - f_offset * (f_scale - 1.0);
    orbit.trap = min(orbit.trap, length(z));
  }
  orbit.iterations = float(n);
  return (length(z) - f_radius) * pow(f_scale, -float(n));
}
