// Complex plot: map pixel (i, j) to the plane by the pixel contract, evaluate the fractal, write the output.
uniform vec2 r_center;     // view center
uniform float r_pixelSize; // scale / H
uniform vec2 r_rotation;   // (cos r, sin r)

void main() {
  vec2 pixel = pixelIndex();
  vec2 uv = vec2(pixel.x + 0.5 - 0.5 * u_imageSize.x, 0.5 * u_imageSize.y - pixel.y - 0.5) * r_pixelSize;
  vec2 point = r_center + vec2(uv.x * r_rotation.x - uv.y * r_rotation.y, uv.x * r_rotation.y + uv.y * r_rotation.x);
  Channels ch = fractal(point);
#slot output
}
