import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { deepChannels, type DeltaPasses } from '../../src/precision/pipeline/deepFrame.ts';
import { resolveLimit } from '../../src/scene/resolveLimit.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';
import { compareCounts } from '../support/compareCounts.ts';
import type { ReferenceCase } from '../support/referenceCases.ts';

/**
 * Auto limits against ground truth: the MPFR counts of `tests/fixtures/limit-reference.json`
 * (`scripts/limit-reference.ts`), at a maximum far above any limit auto chooses there. A sample still
 * bounded at it is interior; the others must escape within auto's limit, and the deep pipeline's counts at
 * that limit must equal the exact ones where they are stable. The samples lie on every `stride`-th pixel,
 * so a frame `stride` times smaller holds them all as its own pixels.
 */
interface LimitCase extends ReferenceCase {
  readonly stride: number;
}

const CASES = JSON.parse(
  readFileSync(resolve(import.meta.dirname, '../fixtures/limit-reference.json'), 'utf8'),
) as LimitCase[];

/** Double deltas run on the CPU: a frame that asked the GPU would fail. */
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

describe('auto limits at the seahorse point against MPFR counts', () => {
  it('cover the three views of the issue', () => {
    expect(CASES.map((c) => c.scale)).toEqual(['1e-12', '1e-20', '1e-30']);
  });

  for (const c of CASES) {
    it(`at ${c.scale} let ≥ 99 % of the non-interior samples escape, ≥ 95 % of the stable ones exactly`, async () => {
      const parsed = parseDocument({
        keyframes: [
          {
            fractal: { type: 'mandelbrot', iterations: 'auto' },
            render: { method: 'complexPlot', center: c.center, scale: c.scale },
          },
        ],
      });
      if (!parsed.ok) throw new Error(parsed.errors.join('; '));
      const keyframe = parsed.doc.keyframes[0]!;
      const size = { width: c.width, height: c.height };
      const choice = await resolveLimit(keyframe, size);
      expect(choice?.mode).toBe('auto');
      const limit = choice!.iterations;
      // the fixture's maximum leaves room far past auto's choice: what is bounded there is interior
      expect(c.maxiter).toBeGreaterThanOrEqual(4 * limit);
      const open = c.samples.filter((s) => s.count >= 0);
      const within = open.filter((s) => s.count <= limit);
      expect(open.length).toBeGreaterThan(200);
      expect(within.length / open.length).toBeGreaterThanOrEqual(0.99);

      const spec = keyframeScene(keyframe, size, undefined, undefined, choice);
      expect(spec.deep?.maxiter).toBe(limit);
      const width = c.width / c.stride;
      const height = c.height / c.stride;
      const frame = await deepChannels(
        { plan: { ...spec.deep!, deltas: 'double' }, width, height, keepTrap: false },
        noGpu,
      );
      const half = (c.stride - 1) / 2;
      const stats = compareCounts(c.samples, (s) => {
        const a = (s.i - half) / c.stride;
        const b = (s.j - half) / c.stride;
        return frame.pixels[4 * (b * width + a)]!;
      });
      console.info(
        `${c.id}: auto ${limit}, ${within.length}/${open.length} escape within it (exact max ${Math.max(...open.map((s) => s.count))}); ` +
          `deep counts exact on ${(stats.exact * 100).toFixed(1)} % of ${stats.stable} stable samples, mean |Δ| ${stats.meanAbs.toFixed(2)}`,
      );
      expect(stats.stable).toBeGreaterThan(150);
      expect(stats.exact).toBeGreaterThanOrEqual(0.95);
    }, 60_000);
  }
});
