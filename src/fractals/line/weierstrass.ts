import { z } from '../../schema/zod.ts';
import { int, num } from '../../schema/fields.ts';
import type { LineFractalPlugin } from '../../plugins/types.ts';

export const weierstrassSchema = z.strictObject({
  type: z.literal('weierstrass'),
  /** amplitude ratio per term; Weierstrass asked 0 < a < 1 */
  a: num(0, 4, { exclusiveMin: true }).default(0.5),
  /** frequency ratio per term; Weierstrass asked a positive odd integer with ab ≥ 1 + 3π/2 */
  b: num(1, 1e6, { exclusiveMin: true }).default(13),
  terms: int(1, 64).default(32),
});
export type WeierstrassParams = z.output<typeof weierstrassSchema>;

export const WEIERSTRASS_BOUND = 1 + (3 * Math.PI) / 2;
/** World height of the curve: W is scaled so that |y| ≤ this. */
const HALF_HEIGHT = 0.9;

/** The partial sum Σ_{n<terms} a^n cos(b^n π x) divided by Σ a^n, so it stays within [-1, 1]. */
export function weierstrassSum(p: WeierstrassParams, x: number, terms = p.terms): number {
  let sum = 0;
  let amplitude = 1;
  let frequency = Math.PI;
  let norm = 0;
  for (let n = 0; n < p.terms; n++) {
    if (n < terms) sum += amplitude * Math.cos(frequency * x);
    norm += amplitude;
    amplitude *= p.a;
    frequency *= p.b;
  }
  return sum / norm;
}

export const weierstrass: LineFractalPlugin<typeof weierstrassSchema> = {
  id: 'weierstrass',
  label: 'Weierstrass curve',
  description: 'Σ aⁿ cos(bⁿπx) (1872): continuous everywhere, differentiable nowhere.',
  schema: weierstrassSchema,
  interpolation: { a: 'linear', b: 'log', terms: 'step' },
  kind: 'line',
  methods: ['draw'],
  defaultColoring: 'solid',
  notices(p) {
    const notes: string[] = [];
    if (!(p.a > 0 && p.a < 1)) {
      notes.push(
        `Weierstrass: a = ${p.a} is outside 0 < a < 1, so the series does not converge as the terms grow.`,
      );
    }
    if (p.a * p.b < WEIERSTRASS_BOUND) {
      notes.push(
        `Weierstrass: a·b = ${(p.a * p.b).toPrecision(4)} is below 1 + 3π/2 ≈ ${WEIERSTRASS_BOUND.toFixed(3)}, ` +
          'the condition of Weierstrass’s proof that the curve is nowhere differentiable.',
      );
    }
    if (!Number.isInteger(p.b) || p.b % 2 === 0) {
      notes.push(`Weierstrass: b = ${p.b} is not an odd integer, as Weierstrass required.`);
    }
    return notes;
  },
  draw(p, view, sink) {
    // Terms whose amplitude (with all after them) is under a tenth of a pixel cannot move the curve visibly.
    let norm = 0;
    for (let n = 0, amp = 1; n < p.terms; n++, amp *= p.a) norm += amp;
    const scale = HALF_HEIGHT / norm;
    let terms = p.terms;
    let tail = 0;
    for (let n = p.terms - 1, amp = p.a ** (p.terms - 1); n >= 0; n--, amp /= p.a) {
      tail += amp * scale;
      if (view.length(tail) >= 0.1) break;
      terms = n;
    }
    const { minX, maxX } = view.worldBounds();
    // Samples on a fixed grid of half-pixel steps (multiples of dx), so panning does not move them.
    const dx = 0.5 * view.pixel;
    const first = Math.floor(minX / dx) - 1;
    const last = Math.ceil(maxX / dx) + 1;
    const y = (x: number) => HALF_HEIGHT * weierstrassSum(p, x, terms);
    let x0 = first * dx;
    let [u0, v0] = view.toView(x0, y(x0));
    for (let i = first + 1; i <= last; i++) {
      const x1 = i * dx;
      const [u1, v1] = view.toView(x1, y(x1));
      if (view.visible(Math.min(u0, u1), Math.min(v0, v1), Math.max(u0, u1), Math.max(v0, v1))) {
        const period = (((x0 + 1) % 2) + 2) % 2;
        sink.segment(u0, v0, u1, v1, 0, 0, period / 2);
      }
      x0 = x1;
      u0 = u1;
      v0 = v1;
    }
  },
};
