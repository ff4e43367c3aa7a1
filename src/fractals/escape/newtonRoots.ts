import type { Complex } from './complex.ts';

/**
 * The roots a Newton basin classifies against, computed on the CPU once per scene and uploaded as uniforms.
 * Distinct roots only (a repeated root carries its multiplicity), ordered by argument in [0, 2π) so that a
 * class index means the same root in the GPU image, the CPU reference and the raw export.
 */
export interface RootSet {
  readonly roots: readonly Complex[];
  readonly multiplicity: readonly number[];
  /** converged when the iterate is this close: tolerance · max(1, |root|), below a quarter of the separation */
  readonly tolerance: readonly number[];
  /** a step stalled at the precision limit this close to a root still counts as converged to it */
  readonly capture: readonly number[];
}

/** Roots closer than this (relative) are one repeated root: `[[1,0],[1,0]]` is a double root at 1. */
const SAME_ROOT = 1e-12;

/** Argument in [0, 2π); 0 for the origin. */
export function argument(x: number, y: number): number {
  const a = Math.atan2(y, x);
  return a < 0 ? a + 2 * Math.PI : a;
}

/** The p roots of z^p + C = 0: |C|^(1/p) e^(i (arg(−C) + 2πk) / p); one root 0 of multiplicity p when C = 0. */
export function powerRoots(power: number, c: Complex): Complex[] {
  const [cx, cy] = c;
  if (cx === 0 && cy === 0) return Array.from({ length: power }, (): Complex => [0, 0]);
  const radius = Math.pow(Math.hypot(cx, cy), 1 / power);
  const phase = Math.atan2(-cy, -cx);
  return Array.from({ length: power }, (_, k): Complex => {
    const a = (phase + 2 * Math.PI * k) / power;
    return [radius * Math.cos(a), radius * Math.sin(a)];
  });
}

/** Merges repeated roots, sorts by argument (then modulus) and sizes the convergence radii. */
export function rootSet(points: readonly Complex[], tolerance: number): RootSet {
  const distinct: { root: Complex; multiplicity: number }[] = [];
  for (const p of points) {
    const same = distinct.find(
      (d) =>
        Math.hypot(d.root[0] - p[0], d.root[1] - p[1]) <= SAME_ROOT * Math.max(1, Math.hypot(p[0], p[1])),
    );
    if (same) same.multiplicity++;
    else distinct.push({ root: [p[0], p[1]], multiplicity: 1 });
  }
  distinct.sort(
    (a, b) =>
      argument(a.root[0], a.root[1]) - argument(b.root[0], b.root[1]) ||
      Math.hypot(a.root[0], a.root[1]) - Math.hypot(b.root[0], b.root[1]),
  );
  const capture = distinct.map((d, k) => {
    let separation = Infinity;
    for (let m = 0; m < distinct.length; m++) {
      if (m === k) continue;
      separation = Math.min(
        separation,
        Math.hypot(d.root[0] - distinct[m]!.root[0], d.root[1] - distinct[m]!.root[1]),
      );
    }
    const size = Math.max(1, Math.hypot(d.root[0], d.root[1]));
    return 0.25 * (Number.isFinite(separation) ? separation : size);
  });
  return {
    roots: distinct.map((d) => d.root),
    multiplicity: distinct.map((d) => d.multiplicity),
    tolerance: distinct.map((d, k) =>
      Math.min(tolerance * Math.max(1, Math.hypot(d.root[0], d.root[1])), capture[k]!),
    ),
    capture,
  };
}
