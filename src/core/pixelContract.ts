/**
 * The pixel contract every renderer, CPU reference and export follows (`shared/reference/README.md`):
 * pixel (i, j) of a W×H image, i from the left, j from the top, s = scale / H,
 * u = (i + 0.5 − W/2)·s, v = (H/2 − j − 0.5)·s, point = center + rotate(u, v) by r counter-clockwise.
 */
/**
 * Pixel (i, j)'s offset from the view center in rotated pixel units (u, v rotated by r, before the scale):
 * multiplied by the pixel size it is the point minus the center.
 */
export function pixelOffsetUnits(
  i: number,
  j: number,
  width: number,
  height: number,
  cos: number,
  sin: number,
): [number, number] {
  const u = i + 0.5 - width / 2;
  const v = height / 2 - j - 0.5;
  return [u * cos - v * sin, u * sin + v * cos];
}

export function pixelToPoint(
  i: number,
  j: number,
  width: number,
  height: number,
  center: readonly [number, number],
  scale: number,
  rotation = 0,
): [number, number] {
  const s = scale / height;
  const u = (i + 0.5 - width / 2) * s;
  const v = (height / 2 - j - 0.5) * s;
  // Exact at r = 0: cos/sin of 0 are 1 and 0, so an unrotated view adds no rounding.
  const cos = Math.cos(rotation);
  const sin = Math.sin(rotation);
  return [center[0] + (u * cos - v * sin), center[1] + (u * sin + v * cos)];
}
