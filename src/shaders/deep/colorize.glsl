// Second pass of a deep render: color the (CPU-corrected) raw channels, uploaded as a W×H float texture
// whose row 0 is the image's top row, so texel (i, j) is pixel (i, j).
precision highp sampler2D;
uniform sampler2D d_channels;

void main() {
  vec2 pixel = pixelIndex();
  vec4 t = texelFetch(d_channels, ivec2(pixel), 0);
  Channels ch = Channels(t.x, t.y, t.z, t.w);
#slot output
}
