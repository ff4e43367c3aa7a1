import { z } from '../../schema/zod.ts';
import { int, num } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';

export const chaosGameSchema = z.strictObject({
  type: z.literal('chaosGame'),
  /** vertices of the regular polygon */
  n: int(3, 16).default(3),
  /** how far each jump goes toward the chosen vertex (1/2 for the Sierpiński triangle) */
  ratio: num(0, 1, { exclusiveMin: true }).default(0.5),
  points: int(1, 5_000_000).default(200_000),
  seed: int(0, 2 ** 31 - 1).default(1),
});
export type ChaosGameParams = z.output<typeof chaosGameSchema>;

/** Circumradius of the polygon in world units. */
const RADIUS = 1.15;
/** Jumps before plotting: the start point converges onto the attractor geometrically. */
const WARM_UP = 64;

/** Mulberry32: a small seeded generator, so the same seed gives the same picture everywhere. */
export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Vertices of the regular n-gon (first one at the top), world units. */
export function chaosGameVertices(n: number): [number, number][] {
  return Array.from({ length: n }, (_, k) => {
    const a = Math.PI / 2 + (2 * Math.PI * k) / n;
    return [RADIUS * Math.cos(a), RADIUS * Math.sin(a)];
  });
}

export const chaosGame: LineFractalPlugin<typeof chaosGameSchema> = {
  id: 'chaosGame',
  label: 'Chaos game',
  description:
    'Jump a fraction of the way toward a random vertex of a polygon, again and again, and plot where you land.',
  schema: chaosGameSchema,
  interpolation: { n: 'step', ratio: 'linear', points: 'step', seed: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'branch',
  draw(p, view, sink) {
    // The jump is affine, so it runs in view units directly (relative to the view center, like all geometry).
    const vertices = chaosGameVertices(p.n).map(([x, y]) => view.toView(x, y));
    const random = mulberry32(p.seed);
    let [x, y] = vertices[0]!;
    const { left, right, bottom, top } = view;
    for (let i = -WARM_UP; i < p.points; i++) {
      const k = Math.min(p.n - 1, Math.floor(random() * p.n));
      const [vx, vy] = vertices[k]!;
      x += (vx - x) * p.ratio;
      y += (vy - y) * p.ratio;
      if (i >= 0 && x >= left - 1 && x <= right + 1 && y >= bottom - 1 && y <= top + 1)
        sink.dot(x, y, 0, k, i / p.points);
    }
  },
};
