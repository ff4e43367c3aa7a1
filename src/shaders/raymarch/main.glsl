// Ray march: one primary ray per pixel (or per jittered sample), marched, then written by the output slot.
#include <raymarch/camera>
#include <raymarch/march>

void main() {
  vec2 pixel = pixelIndex();
  vec3 dir = primaryRay(pixel);
  RayHit hit = march(r_position, dir);
#slot output
}
