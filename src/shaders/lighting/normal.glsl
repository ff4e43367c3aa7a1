// Surface normal from the distance estimate by tetrahedral differences (four estimates, not six).
vec3 surfaceNormal(vec3 p, float h) {
  const vec2 k = vec2(1.0, -1.0);
  Orbit o;
  return normalize(
    k.xyy * fractalDE(p + k.xyy * h, o) + k.yyx * fractalDE(p + k.yyx * h, o) +
    k.yxy * fractalDE(p + k.yxy * h, o) + k.xxx * fractalDE(p + k.xxx * h, o));
}
