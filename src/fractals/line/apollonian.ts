import { z } from '../../schema/zod.ts';
import { num } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { depthField } from './fields.ts';
import type { LineSink, LineView } from '../../plugins/lineSink.ts';

export const apollonianSchema = z
  .strictObject({
    type: z.literal('apollonian'),
    /** radii of the three mutually tangent starting circles (only their ratios matter: the gasket is fitted) */
    radii: z
      .tuple(
        [
          num(0, 1e6, { exclusiveMin: true }),
          num(0, 1e6, { exclusiveMin: true }),
          num(0, 1e6, { exclusiveMin: true }),
        ],
        {
          error: 'expected three radii',
        },
      )
      .default([1, 1, 1]),
    depth: depthField(64),
  })
  .superRefine((p, ctx) => {
    const [k1, k2, k3] = p.radii.map((r) => 1 / r) as [number, number, number];
    if (enclosingCurvature(k1, k2, k3) > -1e-6 * Math.max(k1, k2, k3)) {
      ctx.addIssue({
        code: 'custom',
        path: ['radii'],
        message:
          'expected radii whose circles fit inside a fourth one (one radius is too small for the other two)',
      });
    }
  });
export type ApollonianParams = z.output<typeof apollonianSchema>;

/** A circle as signed curvature k (negative: the enclosing circle) and k times its center. */
export interface Circle {
  readonly k: number;
  readonly kx: number;
  readonly ky: number;
}

/** Descartes' theorem, the enclosing solution: negative when a circle encloses the three. */
export function enclosingCurvature(k1: number, k2: number, k3: number): number {
  return k1 + k2 + k3 - 2 * Math.sqrt(k1 * k2 + k2 * k3 + k3 * k1);
}

/** Radius of the enclosing circle in world units once fitted. */
const FIT_RADIUS = 1.15;

/**
 * Three mutually tangent circles of the given radii and the enclosing fourth (Descartes' theorem:
 * k4 = k1 + k2 + k3 − 2√(k1k2 + k2k3 + k3k1), center from the complex form), fitted so the enclosing circle
 * has radius 1.15 about the origin.
 */
export function apollonianRoots(radii: readonly [number, number, number]): [Circle, Circle, Circle, Circle] {
  const [r1, r2, r3] = radii;
  const x3 = ((r1 + r3) ** 2 + (r1 + r2) ** 2 - (r2 + r3) ** 2) / (2 * (r1 + r2));
  const y3 = Math.sqrt(Math.max(0, (r1 + r3) ** 2 - x3 * x3));
  const zs: [number, number][] = [
    [0, 0],
    [r1 + r2, 0],
    [x3, y3],
  ];
  const ks = [1 / r1, 1 / r2, 1 / r3];
  const [k1, k2, k3] = ks as [number, number, number];
  const k4 = enclosingCurvature(k1, k2, k3);
  // Complex Descartes: k4 z4 = Σ kᵢzᵢ ± 2√(k1k2 z1z2 + k2k3 z2z3 + k3k1 z3z1); pick the sign that is tangent.
  const mul = (a: [number, number], b: [number, number]): [number, number] => [
    a[0] * b[0] - a[1] * b[1],
    a[0] * b[1] + a[1] * b[0],
  ];
  const [z1, z2, z3] = zs as [[number, number], [number, number], [number, number]];
  const p12 = mul(z1, z2);
  const p23 = mul(z2, z3);
  const p31 = mul(z3, z1);
  const wr = k1 * k2 * p12[0] + k2 * k3 * p23[0] + k3 * k1 * p31[0];
  const wi = k1 * k2 * p12[1] + k2 * k3 * p23[1] + k3 * k1 * p31[1];
  const mod = Math.hypot(wr, wi);
  const sr = Math.sqrt((mod + wr) / 2);
  const si = Math.sign(wi || 1) * Math.sqrt(Math.max(0, (mod - wr) / 2));
  const sumX = k1 * z1[0] + k2 * z2[0] + k3 * z3[0];
  const sumY = k1 * z1[1] + k2 * z2[1] + k3 * z3[1];
  let best: Circle = { k: k4, kx: sumX + 2 * sr, ky: sumY + 2 * si };
  let bestError = Infinity;
  for (const sign of [1, -1]) {
    const c: Circle = { k: k4, kx: sumX + sign * 2 * sr, ky: sumY + sign * 2 * si };
    const error = ks.reduce(
      (e, k, i) => e + tangencyError(c, { k, kx: k * zs[i]![0], ky: k * zs[i]![1] }),
      0,
    );
    if (error < bestError) {
      bestError = error;
      best = c;
    }
  }
  const circles = [...ks.map((k, i) => ({ k, kx: k * zs[i]![0], ky: k * zs[i]![1] })), best] as [
    Circle,
    Circle,
    Circle,
    Circle,
  ];
  // Fit: the enclosing circle becomes a circle of FIT_RADIUS about the origin (the schema ensures k4 < 0).
  const cx = best.kx / best.k;
  const cy = best.ky / best.k;
  const radius = -1 / best.k;
  const s = FIT_RADIUS / radius;
  return circles.map((c) => ({ k: c.k / s, kx: c.kx - c.k * cx, ky: c.ky - c.k * cy })) as [
    Circle,
    Circle,
    Circle,
    Circle,
  ];
}

function tangencyError(a: Circle, b: Circle): number {
  const d = Math.hypot(a.kx / a.k - b.kx / b.k, a.ky / a.k - b.ky / b.k);
  const ra = 1 / a.k;
  const rb = 1 / b.k;
  // Signed radii: external tangency d = ra + rb; internal (one negative) d = |ra + rb| as well.
  return Math.abs(d - Math.abs(ra + rb));
}

/** Reflection of `d` in the other three: the other circle tangent to a, b and c (k' = 2(ka + kb + kc) − kd). */
export function reflect(a: Circle, b: Circle, c: Circle, d: Circle): Circle {
  return {
    k: 2 * (a.k + b.k + c.k) - d.k,
    kx: 2 * (a.kx + b.kx + c.kx) - d.kx,
    ky: 2 * (a.ky + b.ky + c.ky) - d.ky,
  };
}

/** Circle in view units. */
function toView(view: LineView, c: Circle): Circle {
  const [x, y] = view.toView(c.kx / c.k, c.ky / c.k);
  const k = c.k / view.length(1);
  return { k, kx: k * x, ky: k * y };
}

/** The point where a and b touch: (ka za + kb zb) / (ka + kb), for either kind of tangency. */
function touch(a: Circle, b: Circle): [number, number] {
  return [(a.kx + b.kx) / (a.k + b.k), (a.ky + b.ky) / (a.k + b.k)];
}

interface GasketFrame {
  readonly view: LineView;
  readonly sink: LineSink;
  readonly maxDepth: number;
}

/** Extent of the curved triangle between three tangent circles: its corners, bulged by an enclosing arc. */
function gapVisible(view: LineView, a: Circle, b: Circle, c: Circle): boolean {
  const pts = [touch(a, b), touch(b, c), touch(c, a)];
  let minX = Math.min(...pts.map((p) => p[0]));
  let maxX = Math.max(...pts.map((p) => p[0]));
  let minY = Math.min(...pts.map((p) => p[1]));
  let maxY = Math.max(...pts.map((p) => p[1]));
  let bulge = 0;
  for (const [circle, p, q] of [
    [a, pts[0]!, pts[2]!],
    [b, pts[0]!, pts[1]!],
    [c, pts[1]!, pts[2]!],
  ] as const) {
    if (circle.k >= 0) continue;
    // An enclosing circle's arc bows away from the gap by its sagitta over the chord between its two corners.
    const r = -1 / circle.k;
    const chord = Math.hypot(p[0] - q[0], p[1] - q[1]);
    bulge = Math.max(bulge, r - Math.sqrt(Math.max(0, r * r - (chord * chord) / 4)));
  }
  minX -= bulge;
  maxX += bulge;
  minY -= bulge;
  maxY += bulge;
  return view.visible(minX, minY, maxX, maxY);
}

function emit(f: GasketFrame, c: Circle, depth: number, branch: number, t: number): void {
  const r = 1 / Math.abs(c.k);
  const x = c.kx / c.k;
  const y = c.ky / c.k;
  if (f.view.visible(x - r, y - r, x + r, y + r)) f.sink.circle(x, y, r, depth, branch, t);
}

/** The circle `n` in the gap of a, b, c, then the three gaps it leaves (each with its own next circle). */
function gap(
  f: GasketFrame,
  a: Circle,
  b: Circle,
  c: Circle,
  n: Circle,
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  if (!gapVisible(f.view, a, b, c)) return;
  emit(f, n, depth, branch, 0.5 * (t0 + t1));
  if (depth >= f.maxDepth || 1 / n.k < f.view.minSize) return;
  const q = (t1 - t0) / 3;
  gap(f, n, a, b, reflect(n, a, b, c), depth + 1, 0, t0, t0 + q);
  gap(f, n, b, c, reflect(n, b, c, a), depth + 1, 1, t0 + q, t0 + 2 * q);
  gap(f, n, c, a, reflect(n, c, a, b), depth + 1, 2, t0 + 2 * q, t1);
}

export const apollonian: LineFractalPlugin<typeof apollonianSchema> = {
  id: 'apollonian',
  label: 'Apollonian gasket',
  description:
    'Three tangent circles, the circles tangent to them (Descartes’ theorem), and so on in every gap.',
  schema: apollonianSchema,
  interpolation: { radii: 'linear', depth: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'depth',
  draw(p, view, sink) {
    const roots = apollonianRoots(p.radii).map((c) => toView(view, c)) as [Circle, Circle, Circle, Circle];
    const f: GasketFrame = { view, sink, maxDepth: p.depth };
    roots.forEach((c, i) => emit(f, c, 0, i, i / 4));
    if (p.depth < 1) return;
    const [c1, c2, c3, c4] = roots;
    // The four starting circles leave four gaps; each is filled by reflecting the circle opposite to it.
    gap(f, c1, c2, c3, reflect(c1, c2, c3, c4), 1, 0, 0, 0.25);
    gap(f, c1, c2, c4, reflect(c1, c2, c4, c3), 1, 1, 0.25, 0.5);
    gap(f, c1, c3, c4, reflect(c1, c3, c4, c2), 1, 2, 0.5, 0.75);
    gap(f, c2, c3, c4, reflect(c2, c3, c4, c1), 1, 3, 0.75, 1);
  },
};
