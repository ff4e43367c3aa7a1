import { z } from '../../schema/zod.ts';
import { complexNumber, int, num } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';
import { depthField } from './fields.ts';
import type { LineSink, LineView } from '../../plugins/lineSink.ts';

export const treeSchema = z.strictObject({
  type: z.literal('tree'),
  branches: int(2, 8).default(2),
  /** radians between the parent and its outermost branches (the paper's ±angle); siblings spread evenly */
  angle: num(0, Math.PI).default(0.45),
  /** length of a branch over its parent's (the paper's step) */
  ratio: num(0.05, 0.95).default(0.68),
  /** world position of the root and the length of the first branches */
  base: complexNumber.default([0, -1.15]),
  length: num(0, 1e6, { exclusiveMin: true }).default(0.62),
  /** draw the trunk, then branch at its tip; without it the first branches start at the base */
  trunk: z.boolean().default(true),
  /** trunk width in world units (0: the method's line width); each level multiplies it by the taper */
  width: num(0, 1e6).default(0.05),
  taper: num(0, 1).default(0.68),
  depth: depthField(12),
  /** the paper's threshold: branches this short (world units) have no children */
  threshold: num(0).default(0),
  /** 0 a regular tree; up to 1 angles vary by ±50 % and lengths by ±30 % */
  randomness: num(0, 1).default(0),
  seed: int(0, 2 ** 31 - 1).default(1),
});
export type TreeParams = z.output<typeof treeSchema>;

/** Three branches 120° apart, halving: the tips fill a Sierpiński triangle (the paper's plan). */
export const sierpinskiTreePreset: Partial<TreeParams> = {
  branches: 3,
  angle: (2 * Math.PI) / 3,
  ratio: 0.5,
  base: [0, -0.36],
  length: 0.72,
  trunk: false,
  width: 0,
  depth: 64,
};

const LENGTH_JITTER = 0.3;
const ANGLE_JITTER = 0.5;
/** Longest child over parent that randomness may produce; below 1 so every subtree stays bounded. */
const MAX_RATIO = 0.97;

/** 32-bit integer mix (murmur3's finalizer): a branch's randomness depends only on its path and the seed. */
function mix(h: number): number {
  h = Math.imul(h ^ (h >>> 16), 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35);
  return (h ^ (h >>> 16)) >>> 0;
}

interface TreeFrame {
  readonly view: LineView;
  readonly sink: LineSink;
  readonly p: TreeParams;
  /** ratio bound for the subtree extent */
  readonly bound: number;
  readonly threshold: number;
  readonly taper: number;
}

/**
 * A branch from (x, y) along (dx, dy), view units. Its subtree lies in the disc about its tip of radius
 * |d|·r/(1 − r) (r the largest ratio), which bounds culling and ends recursion once it is under the cut-off.
 */
function branch(
  f: TreeFrame,
  x: number,
  y: number,
  dx: number,
  dy: number,
  width: number,
  depth: number,
  index: number,
  t0: number,
  t1: number,
  hash: number,
): void {
  const len = Math.hypot(dx, dy);
  const ex = x + dx;
  const ey = y + dy;
  const reach = (len * f.bound) / (1 - f.bound) + width;
  const minX = Math.min(x, ex - reach);
  const maxX = Math.max(x, ex + reach);
  const minY = Math.min(y, ey - reach);
  const maxY = Math.max(y, ey + reach);
  if (!f.view.visible(minX, minY, maxX, maxY)) return;
  f.sink.segment(x, y, ex, ey, depth, index, 0.5 * (t0 + t1), width);
  if (depth >= f.p.depth || reach - width < f.view.minSize || len <= f.threshold) return;
  children(f, ex, ey, dx, dy, width * f.taper, depth + 1, t0, t1, hash);
}

function children(
  f: TreeFrame,
  x: number,
  y: number,
  dx: number,
  dy: number,
  width: number,
  depth: number,
  t0: number,
  t1: number,
  hash: number,
): void {
  const { branches, angle, ratio, randomness } = f.p;
  const step = (2 * angle) / (branches - 1);
  const q = (t1 - t0) / branches;
  for (let k = 0; k < branches; k++) {
    const h = mix(hash ^ Math.imul(k + 1, 0x9e3779b9));
    let a = -angle + k * step;
    let r = ratio;
    if (randomness > 0) {
      a *= 1 + randomness * ANGLE_JITTER * ((h & 0xffff) / 0x8000 - 1);
      r = Math.min(MAX_RATIO, r * (1 + randomness * LENGTH_JITTER * ((h >>> 16) / 0x8000 - 1)));
    }
    const c = Math.cos(a) * r;
    const s = Math.sin(a) * r;
    branch(f, x, y, dx * c - dy * s, dx * s + dy * c, width, depth, k, t0 + k * q, t0 + (k + 1) * q, h);
  }
}

export const tree: LineFractalPlugin<typeof treeSchema> = {
  id: 'tree',
  label: 'Tree',
  description:
    'A branch splitting into smaller branches at an angle; three at 120° halving make a Sierpiński triangle.',
  schema: treeSchema,
  interpolation: {
    branches: 'step',
    angle: 'linear',
    ratio: 'linear',
    base: 'linear',
    length: 'log',
    trunk: 'step',
    width: 'linear',
    taper: 'linear',
    depth: 'step',
    threshold: 'linear',
    randomness: 'linear',
    seed: 'step',
  },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'depth',
  presets: { sierpinski: sierpinskiTreePreset },
  draw(p, view, sink) {
    const bound = Math.min(MAX_RATIO, p.ratio * (1 + p.randomness * LENGTH_JITTER));
    const frame: TreeFrame = { view, sink, p, bound, threshold: view.length(p.threshold), taper: p.taper };
    const [x, y] = view.toView(p.base[0], p.base[1]);
    const [dx, dy] = view.vector(0, p.length);
    const width = view.length(p.width);
    const seed = mix(p.seed + 1);
    if (p.trunk) branch(frame, x, y, dx, dy, width, 0, 0, 0, 1, seed);
    else children(frame, x, y, dx / p.ratio, dy / p.ratio, width, 0, 0, 1, seed);
  },
};
