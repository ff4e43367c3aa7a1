// Complex plot in df64: the center arrives as hi/lo float pairs; the pixel's offset from it (u·s, v·s,
// rotated) is small, so float32 holds it to ~1e-5 pixel, and it is added to the center in df64.
#uniform r_centerDf: vec4f; // (re.hi, re.lo, im.hi, im.lo)
#uniform r_pixelSize: f32;  // scale / H
#uniform r_rotation: vec2f; // (cos r, sin r)

@fragment
fn fragmentMain(@builtin(position) position: vec4f) -> @location(0) vec4f {
  let pixel = pixelIndex(position);
  let uv = vec2f(pixel.x + 0.5 - 0.5 * u.u_imageSize.x, 0.5 * u.u_imageSize.y - pixel.y - 0.5) * u.r_pixelSize;
  let rot = u.r_rotation;
  let offset = vec2f(uv.x * rot.x - uv.y * rot.y, uv.x * rot.y + uv.y * rot.x);
  let point = vec4f(df64Add(u.r_centerDf.xy, vec2f(offset.x, 0.0)), df64Add(u.r_centerDf.zw, vec2f(offset.y, 0.0)));
  let ch = fractalDf64(point);
#slot output
}
