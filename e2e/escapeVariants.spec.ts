import { expect, test } from '@playwright/test';
import { pixelToPoint } from '../src/core/pixelContract.ts';
import { fractalReference } from '../tests/support/fractalReference.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * The program variants of the escape chunks that the reference views do not reach: multibrot powers (no
 * interior check), the shortcuts switched off, a non-integer Julia power. Each compiles, and its float32
 * counts agree with the double CPU reference on the pixels that are not chaotic at sub-pixel scale.
 */

const views = [
  {
    name: 'multibrot 3',
    fractal: { type: 'mandelbrot', power: 3, iterations: 200 },
    center: ['0', '0'],
    scale: '2.6',
  },
  {
    name: 'multibrot 4',
    fractal: { type: 'mandelbrot', power: 4, iterations: 200 },
    center: ['-0.1', '0.1'],
    scale: '2.4',
  },
  {
    name: 'mandelbrot without shortcuts',
    fractal: { type: 'mandelbrot', iterations: 300, interiorCheck: false, periodicity: false },
    center: ['-0.6', '0'],
    scale: '2.4',
  },
  {
    name: 'julia power 2.5',
    fractal: { type: 'julia', power: 2.5, c: [-0.6, 0.3], iterations: 200 },
    center: ['0', '0'],
    scale: '3',
  },
] as const;

const width = 120;
const height = 68;

test.describe('escape-time program variants', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  for (const view of views) {
    test(`${view.name} matches the CPU reference`, async ({ page }) => {
      const doc = {
        format: 'chaos',
        version: 1,
        settings: { width, height },
        keyframes: [
          {
            fractal: view.fractal,
            render: { method: 'complexPlot', center: view.center, scale: view.scale },
            shader: { type: 'smooth' },
          },
        ],
      };
      const result = await callRender(page, 'channels', doc);
      if (!result.ok) throw new Error(result.error);
      const gpu = float32s(result.base64);
      const at = fractalReference(view.fractal);
      const center: [number, number] = [Number(view.center[0]), Number(view.center[1])];
      const step = Number(view.scale) / height / 1000;
      let stable = 0;
      let same = 0;
      let nan = 0;
      const counts = new Set<number>();
      for (let j = 0; j < height; j++) {
        for (let i = 0; i < width; i++) {
          const p = j * width + i;
          if ([0, 1, 2, 3].some((c) => Number.isNaN(gpu[4 * p + c]!))) nan++;
          const [x, y] = pixelToPoint(i, j, width, height, center, Number(view.scale));
          const cpu = at(x, y).count;
          counts.add(cpu);
          if (at(x + step, y + step).count !== cpu) continue;
          stable++;
          if (gpu[4 * p] === cpu) same++;
        }
      }
      expect(nan).toBe(0);
      expect(counts.size).toBeGreaterThan(10);
      expect(stable / (width * height)).toBeGreaterThan(0.8);
      expect(same / stable).toBeGreaterThanOrEqual(0.995);
    });
  }
});
