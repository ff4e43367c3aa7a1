// Ambient occlusion: five estimates along the normal; where the surface is nearer than the step, light is
// blocked (Quílez). Radius in world units.
uniform float c_aoStrength;
uniform float c_aoRadius;

float ambientOcclusion(vec3 p, vec3 n) {
  float occ = 0.0;
  float weight = 1.0;
  Orbit o;
  for (int k = 1; k <= 5; k++) {
    float h = c_aoRadius * float(k) / 5.0;
    occ += weight * max(h - fractalDE(p + n * h, o), 0.0);
    weight *= 0.5;
  }
  return clamp(1.0 - c_aoStrength * 2.5 * occ / c_aoRadius, 0.0, 1.0);
}
