/** Double-precision complex helpers for the CPU references (mirrors `shaders/complex/math.glsl`). */
export type Complex = [number, number];

export function cmul(ax: number, ay: number, bx: number, by: number): Complex {
  return [ax * bx - ay * by, ax * by + ay * bx];
}

/** z^n for integer n ≥ 1 by repeated squaring; power 2 reduces to one multiply, like the GPU path. */
export function cpowi(x: number, y: number, n: number): Complex {
  if (n === 2) return [x * x - y * y, 2 * x * y];
  let rx = 1;
  let ry = 0;
  let bx = x;
  let by = y;
  let k = n;
  while (k > 0) {
    if (k & 1) [rx, ry] = cmul(rx, ry, bx, by);
    k >>= 1;
    if (k > 0) [bx, by] = cmul(bx, by, bx, by);
  }
  return [rx, ry];
}

/** z^p for real p, principal branch; 0^p = 0. */
export function cpowf(x: number, y: number, p: number): Complex {
  const r2 = x * x + y * y;
  if (r2 === 0) return [0, 0];
  const r = Math.pow(r2, p / 2);
  const a = Math.atan2(y, x) * p;
  return [r * Math.cos(a), r * Math.sin(a)];
}

/** z^p choosing the exact integer path when p is an integer. */
export function cpow(x: number, y: number, p: number): Complex {
  return Number.isInteger(p) && p >= 1 ? cpowi(x, y, p) : cpowf(x, y, p);
}

/** Normalized iteration count: continuous, and in (n − 1, n] up to an O(|c|/bailout^p) shift. */
export function smoothCount(n: number, zx: number, zy: number, bailout: number, power: number): number {
  const logZ = 0.5 * Math.log(zx * zx + zy * zy);
  return n - Math.log(logZ / Math.log(bailout)) / Math.log(power);
}
