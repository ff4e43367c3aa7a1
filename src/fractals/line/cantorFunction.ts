import { z } from '../../schema/zod.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { cantorRule, checkKeep, depthField, keptParts } from './fields.ts';
import { parallelogramVisible } from './primitives.ts';
import { type LineSink, type LineView } from '../../plugins/lineSink.ts';

export const cantorFunctionSchema = z
  .strictObject({
    type: z.literal('cantorFunction'),
    ...cantorRule,
    depth: depthField(64),
  })
  .superRefine(checkKeep);
export type CantorFunctionParams = z.output<typeof cantorFunctionSchema>;

/** World box of the staircase: x from -1.5 to 1.5, y from -1 to 1. */
export const STAIRCASE_BOX = { x: -1.5, y: -1, width: 3, height: 2 };

/**
 * The devil's staircase on the box o + [0, 1]·e + [0, 1]·f (view units): over a kept part it is a scaled copy
 * (rising by 1/kept), over a removed part it is flat. At depth n each unsplit box is drawn as its diagonal.
 */
function staircase(
  view: LineView,
  sink: LineSink,
  rule: { maxDepth: number; d: number; parts: readonly number[] },
  ox: number,
  oy: number,
  ex: number,
  ey: number,
  fx: number,
  fy: number,
  depth: number,
  branch: number,
  t0: number,
  t1: number,
): void {
  if (!parallelogramVisible(view, ox, oy, ex, ey, fx, fy)) return;
  if (depth >= rule.maxDepth || Math.max(Math.hypot(ex, ey), Math.hypot(fx, fy)) < view.minSize) {
    sink.segment(ox, oy, ox + ex + fx, oy + ey + fy, depth, branch, 0.5 * (t0 + t1));
    return;
  }
  const { d, parts } = rule;
  const m = parts.length;
  let kept = 0;
  for (let part = 0; part < d; part++) {
    const sx = ox + (part * ex) / d + (kept * fx) / m;
    const sy = oy + (part * ey) / d + (kept * fy) / m;
    const ta = t0 + ((t1 - t0) * part) / d;
    const tb = t0 + ((t1 - t0) * (part + 1)) / d;
    if (parts.includes(part)) {
      staircase(view, sink, rule, sx, sy, ex / d, ey / d, fx / m, fy / m, depth + 1, kept, ta, tb);
      kept++;
    } else if (
      view.visible(
        Math.min(sx, sx + ex / d),
        Math.min(sy, sy + ey / d),
        Math.max(sx, sx + ex / d),
        Math.max(sy, sy + ey / d),
      )
    ) {
      sink.segment(sx, sy, sx + ex / d, sy + ey / d, depth, part, 0.5 * (ta + tb));
    }
  }
}

export const cantorFunction: LineFractalPlugin<typeof cantorFunctionSchema> = {
  id: 'cantorFunction',
  label: 'Cantor function',
  description:
    'The devil’s staircase: rises only on the Cantor set, yet climbs from 0 to 1; its length tends to 2.',
  schema: cantorFunctionSchema,
  interpolation: { denominator: 'step', keep: 'step', depth: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'solid',
  draw(p, view, sink) {
    const [ox, oy] = view.toView(STAIRCASE_BOX.x, STAIRCASE_BOX.y);
    const [ex, ey] = view.vector(STAIRCASE_BOX.width, 0);
    const [fx, fy] = view.vector(0, STAIRCASE_BOX.height);
    const rule = { maxDepth: p.depth, d: p.denominator, parts: keptParts(p.keep) };
    staircase(view, sink, rule, ox, oy, ex, ey, fx, fy, 0, 0, 0, 1);
  },
};
