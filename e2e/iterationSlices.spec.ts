import { expect, test } from '@playwright/test';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * Iteration slicing (`renderers/webgl2/slices.ts`): a float32 frame whose escape loop runs in slices of a
 * few iterations per draw, its pixels' state kept in float targets, gives the counts of the one-draw frame;
 * the same view asked again at a higher limit continues from the state and equals a fresh frame there.
 */

const width = 96;
const height = 64;
/** no frame of this test is cut below this: the reference frames run their loop in one draw */
const WHOLE = 1e9;

function doc(fractal: Record<string, unknown>, center: [string, string], scale: string) {
  return {
    format: 'chaos',
    version: 1,
    settings: { width, height },
    keyframes: [
      {
        fractal,
        render: { method: 'complexPlot', center, scale, precision: 'f32' },
        shader: { type: 'smooth' },
      },
    ],
  };
}

const views = [
  {
    name: 'mandelbrot near the seahorse valley',
    doc: doc({ type: 'mandelbrot', iterations: 3000 }, ['-0.7453', '0.1127'], '0.01'),
  },
  {
    name: 'mandelbrot without shortcuts',
    doc: doc(
      { type: 'mandelbrot', iterations: 3000, interiorCheck: false, periodicity: false },
      ['-0.6', '0'],
      '2.4',
    ),
  },
  {
    name: 'julia',
    doc: doc({ type: 'julia', c: [-0.8, 0.156], iterations: 3000 }, ['0', '0'], '3'),
  },
] as const;

async function channels(page: Parameters<typeof openRenderPage>[0], d: unknown, slices: number) {
  const result = await callRender(page, 'channels', d, { sliceIterations: slices });
  if (!result.ok) throw new Error(result.error);
  return { values: float32s(result.base64), info: result };
}

test.describe('iteration slices', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  for (const view of views) {
    test(`${view.name}: sliced counts equal the one-draw counts`, async ({ page }) => {
      const whole = await channels(page, view.doc, WHOLE);
      // 100 iterations a draw: cut at 96, 30+ draws per tile
      const sliced = await channels(page, view.doc, 100);
      // each tile drew its ⌈3000 / 96⌉ slices and its output
      expect(sliced.info.tiles).toBeGreaterThanOrEqual(33);
      expect(whole.info.tiles).toBeLessThan(33);
      const counts = new Set<number>();
      let differ = 0;
      for (let p = 0; p < width * height; p++) {
        counts.add(whole.values[4 * p]!);
        for (let c = 0; c < 3; c++)
          if (!Object.is(sliced.values[4 * p + c], whole.values[4 * p + c])) differ++;
      }
      expect(differ).toBe(0);
      // a view of escapes before, inside and past the first slices, and of pixels at the limit
      expect(counts.size).toBeGreaterThan(50);
      expect([...counts].some((n) => n > 96)).toBe(true);

      const colorWhole = await callRender(page, 'rgba', view.doc, { sliceIterations: WHOLE });
      const colorSliced = await callRender(page, 'rgba', view.doc, { sliceIterations: 100 });
      if (!colorWhole.ok || !colorSliced.ok) throw new Error('rgba render failed');
      const a = Buffer.from(colorWhole.base64, 'base64');
      const b = Buffer.from(colorSliced.base64, 'base64');
      expect(b.length).toBe(a.length);
      let worst = 0;
      for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k]! - b[k]!));
      expect(worst).toBeLessThanOrEqual(1);
    });
  }

  test('raising the limit continues the last frame and equals a frame drawn at the new limit', async ({
    page,
  }) => {
    const at = (iterations: number) => doc({ type: 'mandelbrot', iterations }, ['-0.7453', '0.1127'], '0.01');
    const first = await channels(page, at(1024), 256);
    expect(first.info.continuedFrom).toBeUndefined();
    const raised = await channels(page, at(2048), 256);
    expect(raised.info.continuedFrom).toBe(1024);
    const fresh = await channels(page, at(2048), WHOLE);
    let differ = 0;
    let gained = 0;
    for (let p = 0; p < width * height; p++) {
      if (raised.values[4 * p] !== fresh.values[4 * p]) differ++;
      if (first.values[4 * p] === -1 && fresh.values[4 * p]! > 1024) gained++;
    }
    expect(differ).toBe(0);
    // pixels at the old limit escaped after it: the continuation had work to do
    expect(gained).toBeGreaterThan(0);

    // another view starts again
    const moved = await channels(
      page,
      doc({ type: 'mandelbrot', iterations: 4096 }, ['-0.7452', '0.1127'], '0.01'),
      256,
    );
    expect(moved.info.continuedFrom).toBeUndefined();
    // a limit off the slice ends: the state stands at the next slice end, and continues from there
    const unaligned = await channels(page, at(1000), 256);
    const freshUnaligned = await channels(page, at(1000), WHOLE);
    const afterUnaligned = await channels(page, at(2000), 256);
    expect(afterUnaligned.info.continuedFrom).toBe(1024);
    const fresh2000 = await channels(page, at(2000), WHOLE);
    let differUnaligned = 0;
    for (let p = 0; p < width * height; p++) {
      if (unaligned.values[4 * p] !== freshUnaligned.values[4 * p]) differUnaligned++;
      if (afterUnaligned.values[4 * p] !== fresh2000.values[4 * p]) differUnaligned++;
    }
    expect(differUnaligned).toBe(0);
  });
});
