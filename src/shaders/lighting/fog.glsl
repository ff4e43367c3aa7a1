// Exponential fog toward the fog color with the distance from the camera.
uniform float c_fogDensity;
uniform vec3 c_fogColor;

vec3 applyFog(vec3 color, float t) {
  return mix(color, c_fogColor, 1.0 - exp(-c_fogDensity * t));
}
