// Sphere tracing (the CPU reference is `march` in renderMethods/rayMarch.ts, same order of operations):
// enter the bounding sphere f_bound, advance by stepFactor × the estimate until it falls below the pixel
// footprint at the current distance (hit), the ray leaves the sphere or passes maxDistance (miss), or the
// steps run out (reported as such, not as a miss).
#include <raymarch/hit>
uniform float r_footprint;   // hit threshold per unit distance: detail · 2·tan(fov/2) / H
uniform int r_maxSteps;
uniform float r_maxDistance;
uniform float r_stepFactor;

RayHit march(vec3 origin, vec3 dir) {
  RayHit hit = RayHit(-1.0, 0.0, RAY_MISS, Orbit(0.0, 0.0));
  float b = dot(origin, dir);
  float c = dot(origin, origin) - f_bound * f_bound;
  float disc = b * b - c;
  if (disc < 0.0) return hit;
  float root = sqrt(disc);
  float far = min(-b + root, r_maxDistance);
  float t = max(-b - root, 0.0);
  for (int steps = 0; steps < r_maxSteps; steps++) {
    if (t > far) {
      hit.steps = float(steps);
      return hit;
    }
    float d = fractalDE(origin + t * dir, hit.orbit);
    if (d < max(r_footprint * t, 1e-6)) {
      hit.t = t;
      hit.steps = float(steps);
      hit.status = RAY_HIT;
      return hit;
    }
    t += d * r_stepFactor;
  }
  hit.t = t;
  hit.steps = float(r_maxSteps);
  hit.status = RAY_OUT_OF_STEPS;
  return hit;
}
