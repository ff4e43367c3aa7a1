// How a ray ended. t: distance from the camera (where it stopped when out of steps).
#include <distance/orbit>
#define RAY_HIT 0
#define RAY_MISS 1
#define RAY_OUT_OF_STEPS 2

struct RayHit {
  float t;
  float steps;
  int status;
  Orbit orbit;  // of the last point estimated: the hit point's orbit on a hit
};
