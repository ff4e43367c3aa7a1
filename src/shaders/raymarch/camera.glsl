// Pinhole camera of the ray marcher: the ray of pixel (i, j) through its centre (plus the sample jitter),
// normalize(forward + x·t·right + y·t·up'), x = (i + 0.5 - W/2)/(H/2), y = (H/2 - j - 0.5)/(H/2).
uniform vec3 r_position;
uniform vec3 r_forward;
uniform vec3 r_right;
uniform vec3 r_up;          // up' = right × forward
uniform float r_tanHalfFov;
uniform vec2 r_jitter;      // sub-pixel sample offset, (0, 0) at the centre

vec3 primaryRay(vec2 pixel) {
  float halfHeight = 0.5 * u_imageSize.y;
  vec2 xy = vec2(pixel.x + 0.5 + r_jitter.x - 0.5 * u_imageSize.x, halfHeight - pixel.y - 0.5 - r_jitter.y);
  xy *= r_tanHalfFov / halfHeight;
  return normalize(r_forward + xy.x * r_right + xy.y * r_up);
}

// A camera-space direction (x right, y up, z toward the viewer) in world space.
vec3 cameraToWorld(vec3 v) {
  return v.x * r_right + v.y * r_up - v.z * r_forward;
}
