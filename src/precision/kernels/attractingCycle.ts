/**
 * Interior proof for z² + c in doubles: c's critical orbit stays bounded when c has an attracting cycle, and
 * Newton's method finds that cycle from an orbit point near it. From z (an orbit point), the next `most` steps
 * give the candidate period p, the first step that comes back closest to z; Newton on f^p(w) = w from z (each
 * step p iterations carrying the derivative) then converges to a periodic point w, and the cycle's
 * multiplier λ = (f^p)'(w) = ∏ 2w_k decides: |λ| < 1, attracting, so the orbit never escapes. A multiplier
 * near the unit circle (a parabolic point, the boundary) proves nothing: the bound keeps a margin far above
 * the roundings of λ and of the Newton step. This is the interior detection of deep-zoom renderers (Newton's
 * method for the periodic point, then its multiplier), run where an orbit has lasted long.
 *
 * The orbit is iterated as the direct phase does it (`doubleRows.ts`: z² + lo, then + hi, in doubles), so
 * the cycle found is that of a c within a few roundings of the pixel's; the proof speaks for the pixel only
 * where that distance is a small part of a pixel (`provesInterior`), as the backward error of a count is.
 */

/** The closest return that makes p a candidate: |f^p(z) − z|² below this (|z| ≤ 2 inside the bailout). */
const RETURN2 = 1e-6;
/** A return replaces the closest so far only when its |f^k(z) − z|² is below this share of it. */
const CLOSER = 0.25;
/** Newton converged: its last step's |Δw|² below this. */
const CONVERGED2 = 1e-24;
const NEWTON_STEPS = 12;
/** |λ|² below this proves attraction; 0.99 keeps λ 0.5 % inside the unit circle. */
const ATTRACTING2 = 0.99;

/**
 * The period of an attracting cycle proven from orbit point z of c = cx + chx, cy + chy (the sums as the
 * direct phase forms them), looking at most `most` steps ahead (bailout² `b2`); 0 where none is proven. With
 * it the steps it took (period search and Newton), for the caller's accounting, and the least |z|² the
 * search passed.
 */
export function attractingPeriod(
  zx: number,
  zy: number,
  cx: number,
  cy: number,
  chx: number,
  chy: number,
  most: number,
  b2: number,
): { period: number; steps: number; trap2: number } {
  let x = zx;
  let y = zy;
  let closest = Infinity;
  let period = 0;
  let steps = 0;
  let trap2 = Infinity;
  for (let k = 1; k <= most; k++) {
    const nx = x * x - y * y + cx + chx;
    y = 2 * x * y + cy + chy;
    x = nx;
    steps++;
    const r2 = x * x + y * y;
    // an orbit that leaves is no cycle (the caller's loop finds its count)
    if (!(r2 <= b2)) return { period: 0, steps, trap2 };
    if (r2 < trap2) trap2 = r2;
    const d2 = (x - zx) * (x - zx) + (y - zy) * (y - zy);
    // a later return must be clearly closer: once the orbit sits on its cycle, every multiple of the
    // period returns as close, to roundings
    if (d2 < CLOSER * closest) {
      closest = d2;
      period = k;
      // back on the point to Newton's tolerance: the cycle is this long
      if (closest < CONVERGED2) break;
    }
  }
  if (!(closest < RETURN2)) return { period: 0, steps, trap2 };
  let wx = zx;
  let wy = zy;
  for (let n = 0; n < NEWTON_STEPS; n++) {
    let fx = wx;
    let fy = wy;
    let lx = 1;
    let ly = 0;
    for (let k = 0; k < period; k++) {
      const nlx = 2 * (fx * lx - fy * ly);
      ly = 2 * (fx * ly + fy * lx);
      lx = nlx;
      const nx = fx * fx - fy * fy + cx + chx;
      fy = 2 * fx * fy + cy + chy;
      fx = nx;
    }
    steps += period;
    // Δw = (f^p(w) − w) / (λ − 1)
    const gx = fx - wx;
    const gy = fy - wy;
    const ax = lx - 1;
    const ay = ly;
    const den = ax * ax + ay * ay;
    const sx = (gx * ax + gy * ay) / den;
    const sy = (gy * ax - gx * ay) / den;
    if (!Number.isFinite(sx) || !Number.isFinite(sy)) return { period: 0, steps, trap2 };
    wx -= sx;
    wy -= sy;
    if (sx * sx + sy * sy < CONVERGED2) {
      return { period: lx * lx + ly * ly < ATTRACTING2 ? period : 0, steps, trap2 };
    }
  }
  return { period: 0, steps, trap2 };
}

/** Largest error of c's double sums, in units of 2^-53·|c| (two roundings of the sum, the decimal's own). */
const C_ROUNDINGS = 4;

/**
 * Whether the proof speaks for a view's pixels: doubles hold each pixel's c within `share` of a pixel of its
 * own (the backward-error budget a count may spend), at a pixel size `pixel` around a center of magnitude
 * `magnitude`.
 */
export function provesInterior(pixel: number, magnitude: number, share: number): boolean {
  return C_ROUNDINGS * 2 ** -53 * Math.max(magnitude, 1) <= share * pixel;
}
