import { z } from '../../schema/zod.ts';
import { oneOf } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import type { LineSink, LineView } from '../../plugins/lineSink.ts';
import { depthField } from './fields.ts';

export const kochSchema = z.strictObject({
  type: z.literal('koch'),
  variant: oneOf(['snowflake', 'curve']).default('snowflake'),
  depth: depthField(64),
});
export type KochParams = z.output<typeof kochSchema>;

const BUMP = Math.sqrt(3) / 6;
/** Circumradius of the snowflake's triangle; the snowflake fits the circle of this radius. */
const RADIUS = 1.15;

/**
 * One Koch curve from a to b in view units, bumps to the left of a→b. The curve lies in the triangle of
 * height |ab|·√3/6 over ab, so the disc of radius |ab|/2 about the midpoint bounds it for culling.
 */
function kochCurve(
  view: LineView,
  sink: LineSink,
  maxDepth: number,
  ax: number,
  ay: number,
  bx: number,
  by: number,
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  const dx = bx - ax;
  const dy = by - ay;
  const half = 0.5 * Math.hypot(dx, dy);
  const mx = 0.5 * (ax + bx);
  const my = 0.5 * (ay + by);
  if (!view.visible(mx - half, my - half, mx + half, my + half)) return;
  if (depth >= maxDepth || 2 * half < view.minSize) {
    sink.segment(ax, ay, bx, by, depth, branch, 0.5 * (t0 + t1));
    return;
  }
  const p1x = ax + dx / 3;
  const p1y = ay + dy / 3;
  const p3x = ax + (2 * dx) / 3;
  const p3y = ay + (2 * dy) / 3;
  const px = mx - dy * BUMP;
  const py = my + dx * BUMP;
  const q = (t1 - t0) / 4;
  const next = depth + 1;
  kochCurve(view, sink, maxDepth, ax, ay, p1x, p1y, next, 0, t0, t0 + q);
  kochCurve(view, sink, maxDepth, p1x, p1y, px, py, next, 1, t0 + q, t0 + 2 * q);
  kochCurve(view, sink, maxDepth, px, py, p3x, p3y, next, 2, t0 + 2 * q, t0 + 3 * q);
  kochCurve(view, sink, maxDepth, p3x, p3y, bx, by, next, 3, t0 + 3 * q, t1);
}

/** World end points of the curves: one for the curve, three (clockwise, bumps outward) for the snowflake. */
export function kochEdges(variant: KochParams['variant']): [number, number, number, number][] {
  if (variant === 'curve') return [[-1.5, -BUMP * 1.5, 1.5, -BUMP * 1.5]];
  const vertex = (k: number): [number, number] => {
    const a = Math.PI / 2 - (2 * Math.PI * k) / 3;
    return [RADIUS * Math.cos(a), RADIUS * Math.sin(a)];
  };
  return [0, 1, 2].map((k) => [...vertex(k), ...vertex(k + 1)]);
}

export const koch: LineFractalPlugin<typeof kochSchema> = {
  id: 'koch',
  label: 'Koch curve',
  description:
    'Von Koch’s curve (1904): every segment grows a triangle on its middle third; three make the snowflake.',
  schema: kochSchema,
  interpolation: { variant: 'step', depth: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'gradient',
  draw(p, view, sink) {
    const edges = kochEdges(p.variant);
    edges.forEach(([ax, ay, bx, by], k) => {
      const [u0, v0] = view.toView(ax, ay);
      const [u1, v1] = view.toView(bx, by);
      kochCurve(view, sink, p.depth, u0, v0, u1, v1, 0, k, k / edges.length, (k + 1) / edges.length);
    });
  },
};
