import { expect, test } from '@playwright/test';
import { pixelToPoint } from '../src/core/pixelContract.ts';
import { fractalReference } from '../tests/support/fractalReference.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * The GPU follows the pixel contract for every width, height and rotation: its raw counts agree with the
 * double-precision CPU reference evaluated at `pixelToPoint(i, j)`, and the views are asymmetric so a
 * mirrored or counter-rotated image would disagree (checked too, so the comparison can tell).
 */

interface View {
  readonly name: string;
  readonly fractal: Record<string, unknown> & { type: 'mandelbrot' | 'julia' };
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly rotation: number;
  readonly width: number;
  readonly height: number;
}

const views: View[] = [
  {
    name: 'mandelbrot, rotation 0.7, wide',
    fractal: { type: 'mandelbrot', iterations: 200 },
    center: ['-0.6', '0.35'],
    scale: '1.6',
    rotation: 0.7,
    width: 160,
    height: 96,
  },
  {
    name: 'julia, rotation −2.1, tall and odd',
    fractal: { type: 'julia', c: [-0.12, 0.75], iterations: 200 },
    center: ['0.1', '-0.05'],
    scale: '2.6',
    rotation: -2.1,
    width: 91,
    height: 147,
  },
  {
    name: 'mandelbrot, unrotated, odd',
    fractal: { type: 'mandelbrot', iterations: 150 },
    center: ['-1.2', '0.25'],
    scale: '0.9',
    rotation: 0,
    width: 127,
    height: 61,
  },
];

function cpuCounts(view: View, rotation = view.rotation): Float32Array {
  const center: [number, number] = [Number(view.center[0]), Number(view.center[1])];
  const at = fractalReference(view.fractal);
  const out = new Float32Array(view.width * view.height);
  for (let j = 0; j < view.height; j++) {
    for (let i = 0; i < view.width; i++) {
      const [x, y] = pixelToPoint(i, j, view.width, view.height, center, Number(view.scale), rotation);
      out[j * view.width + i] = at(x, y).count;
    }
  }
  return out;
}

/** Fraction of pixels where `gpu` at the mapped pixel equals `cpu` at (i, j). */
function agreement(
  view: View,
  gpu: Float32Array,
  cpu: Float32Array,
  map = (i: number, j: number) => [i, j],
): number {
  let same = 0;
  for (let j = 0; j < view.height; j++) {
    for (let i = 0; i < view.width; i++) {
      const [gi, gj] = map(i, j);
      if (gpu[2 * (gj! * view.width + gi!)] === cpu[j * view.width + i]) same++;
    }
  }
  return same / (view.width * view.height);
}

test.describe('pixel contract', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  for (const view of views) {
    test(`GPU raw counts follow the CPU reference: ${view.name}`, async ({ page }) => {
      const doc = {
        settings: { width: view.width, height: view.height },
        keyframes: [
          {
            fractal: view.fractal,
            render: {
              method: 'complexPlot',
              center: view.center,
              scale: view.scale,
              rotation: view.rotation,
            },
          },
        ],
      };
      const result = await callRender(page, 'raw', doc);
      if (!result.ok) throw new Error(result.error);
      expect([result.width, result.height]).toEqual([view.width, view.height]);
      const gpu = float32s(result.base64);
      const cpu = cpuCounts(view);
      const agreed = agreement(view, gpu, cpu);
      test.info().annotations.push({ type: 'agreement', description: agreed.toFixed(4) });
      expect(agreed).toBeGreaterThanOrEqual(0.99);

      // The same comparison rejects a mirrored, flipped or counter-rotated image.
      const { width: w, height: h } = view;
      expect(agreement(view, gpu, cpu, (i, j) => [w - 1 - i, j])).toBeLessThan(0.9);
      expect(agreement(view, gpu, cpu, (i, j) => [i, h - 1 - j])).toBeLessThan(0.9);
      if (view.rotation !== 0)
        expect(agreement(view, gpu, cpuCounts(view, -view.rotation))).toBeLessThan(0.9);
    });
  }
});
