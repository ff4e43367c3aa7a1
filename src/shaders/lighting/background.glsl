// Background gradient for rays that miss: bottom color below the horizon of the view, top color above.
#include <raymarch/camera>
uniform vec3 c_skyTop;
uniform vec3 c_skyBottom;

vec3 background(vec3 dir) {
  return mix(c_skyBottom, c_skyTop, clamp(0.5 + 0.5 * dot(dir, r_up), 0.0, 1.0));
}
