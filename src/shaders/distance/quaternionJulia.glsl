// Quaternion Julia q <- q² + c, the 3D slice at w = f_slice; q' <- 2·q·q' gives 0.5·|q|·log|q|/|q'|.
#include <distance/orbit>
uniform float f_bound; // radius of a sphere about the origin holding the surface
uniform vec4 f_c;
uniform int f_iterations;
uniform float f_slice;
uniform float f_bailout2;

vec4 qmul(vec4 a, vec4 b) {
  return vec4(a.x * b.x - dot(a.yzw, b.yzw), a.x * b.yzw + b.x * a.yzw + cross(a.yzw, b.yzw));
}

float fractalDE(vec3 p, inout Orbit orbit) {
  vec4 q = vec4(p, f_slice);
  vec4 dq = vec4(1.0, 0.0, 0.0, 0.0);
  orbit.trap = length(q);
  orbit.iterations = float(f_iterations);
  for (int n = 0; n < f_iterations; n++) {
    dq = 2.0 * qmul(q, dq);
    q = vec4(q.x * q.x - dot(q.yzw, q.yzw), 2.0 * q.x * q.yzw) + f_c;
    float r2 = dot(q, q);
    orbit.trap = min(orbit.trap, sqrt(r2));
    if (r2 > f_bailout2) {
      orbit.iterations = float(n + 1);
      break;
    }
  }
  float r = length(q);
  float dr = length(dq);
  if (r == 0.0) return -1.0;
  return dr > 0.0 ? 0.5 * r * log(r) / dr : 0.0;
}
