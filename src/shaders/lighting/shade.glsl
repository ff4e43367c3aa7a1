// Lighting of a ray-marched surface: normal, ambient (times occlusion when enabled), Blinn–Phong for up to
// three directional lights (each with a soft shadow when enabled), fog when enabled; misses show the
// background. Optional features come in through slots, so a scene without shadows has no shadow loop.
// Lighting is done in linear light; colors in and out are sRGB.
#include <raymarch/camera>
#include <raymarch/march>
#include <lighting/normal>
#include <lighting/background>
uniform float c_ambient;
uniform float c_specular;
uniform float c_shininess;
#if C_LIGHTS > 0
uniform vec3 c_lightDir[C_LIGHTS];    // toward the light
uniform vec3 c_lightColor[C_LIGHTS];  // color × intensity, linear
uniform float c_lightInCamera[C_LIGHTS];  // 1: direction in camera space, 0: world space
#endif

vec3 shade(RayHit hit, vec3 origin, vec3 dir) {
  if (hit.status == RAY_MISS) return background(dir);
  vec3 p = origin + hit.t * dir;
  float eps = max(r_footprint * hit.t, 1e-6);
  vec3 n = surfaceNormal(p, 0.5 * eps);
  vec3 albedo = pow(surfaceColor(hit), vec3(2.2));
  float occlusion = 1.0;
#slot shade_occlusion
  vec3 color = c_ambient * occlusion * albedo;
#if C_LIGHTS > 0
  for (int k = 0; k < C_LIGHTS; k++) {
    vec3 l = normalize(mix(c_lightDir[k], cameraToWorld(c_lightDir[k]), c_lightInCamera[k]));
    float diffuse = max(dot(n, l), 0.0);
    if (diffuse <= 0.0) continue;
    float shadow = 1.0;
#slot shade_shadow
    float specular = pow(max(dot(n, normalize(l - dir)), 0.0), c_shininess);
    color += shadow * c_lightColor[k] * (albedo * diffuse + c_specular * specular);
  }
#endif
  color = pow(color, vec3(1.0 / 2.2));
#slot shade_fog
  return color;
}
