import { expect, test } from '@playwright/test';
import { newton } from '../src/fractals/escape/newton.ts';
import { pixelToPoint } from '../src/core/pixelContract.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * The GPU Newton basin in float32 against the double-precision CPU reference, pixel by pixel through the
 * raw channels of `render.html`: classes and convergence counts agree, and no channel is ever NaN, for the
 * cases that break a naive float32 Newton (z^16 far out, a double root, an attracting cycle).
 */

interface View {
  readonly name: string;
  readonly fractal: Record<string, unknown>;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly width: number;
  readonly height: number;
}

const views: View[] = [
  { name: 'z³ − 1', fractal: {}, center: ['0', '0'], scale: '3', width: 160, height: 90 },
  {
    name: 'z^8 + 15',
    fractal: { power: 8, c: [15, 0] },
    center: ['0.3', '-0.2'],
    scale: '4',
    width: 160,
    height: 90,
  },
  {
    name: 'z^16 − 1 out to |z| = 500',
    fractal: { power: 16, iterations: 300 },
    center: ['0', '0'],
    scale: '600',
    width: 160,
    height: 90,
  },
  {
    name: '(z − 1)²(z + 1), relaxed',
    fractal: {
      mode: 'roots',
      roots: [
        [1, 0],
        [1, 0],
        [-1, 0],
      ],
      relaxation: [0.9, 0.1],
    },
    center: ['0', '0'],
    scale: '4',
    width: 160,
    height: 90,
  },
  {
    name: 'z³ − 2z + 2 with its cycle {0, 1}',
    fractal: {
      mode: 'roots',
      roots: [
        [-1.7692923542386314, 0],
        [0.8846461771193157, 0.5897428050222054],
        [0.8846461771193157, -0.5897428050222054],
      ],
    },
    center: ['0.2', '0'],
    scale: '3',
    width: 160,
    height: 90,
  },
];

function documentOf(view: View): unknown {
  return {
    format: 'chaos',
    version: 1,
    settings: { width: view.width, height: view.height },
    keyframes: [
      {
        fractal: { type: 'newton', ...view.fractal },
        render: { method: 'complexPlot', center: view.center, scale: view.scale },
        shader: { type: 'smooth' },
      },
    ],
  };
}

test.describe('GPU Newton basin', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  for (const view of views) {
    test(`${view.name}: agrees with the CPU reference, no NaN`, async ({ page }) => {
      const result = await callRender(page, 'channels', documentOf(view));
      if (!result.ok) throw new Error(result.error);
      expect([result.width, result.height]).toEqual([view.width, view.height]);
      const gpu = float32s(result.base64);
      // the version 1 document keeps Newton's former fixed default of 100 (migration 4); the reference too
      const at = newton.reference(newton.schema.parse({ type: 'newton', iterations: 100, ...view.fractal }), {
        needs: [],
      });
      const center: [number, number] = [Number(view.center[0]), Number(view.center[1])];
      const pixels = view.width * view.height;
      const step = Number(view.scale) / view.height / 1000;
      let nan = 0;
      let stable = 0;
      let sameClass = 0;
      let sameCount = 0;
      const classes = new Set<number>();
      for (let j = 0; j < view.height; j++) {
        for (let i = 0; i < view.width; i++) {
          const p = j * view.width + i;
          if ([0, 1, 2, 3].some((c) => Number.isNaN(gpu[4 * p + c]!))) nan++;
          const [x, y] = pixelToPoint(i, j, view.width, view.height, center, Number(view.scale));
          const cpu = at(x, y);
          classes.add(cpu.cls);
          // As in shared/reference: a pixel whose result changes when moved by 1/1000 of a pixel is chaotic
          // at sub-pixel scale (a basin boundary), and no float32 renderer can be asked to match it.
          const moved = at(x + step, y + step);
          if (moved.cls !== cpu.cls || moved.count !== cpu.count) continue;
          stable++;
          if (gpu[4 * p + 1] === cpu.cls) sameClass++;
          if (gpu[4 * p] === cpu.count) sameCount++;
        }
      }
      const pct = (n: number) => `${((100 * n) / stable).toFixed(2)} %`;
      test.info().annotations.push({
        type: 'agreement',
        description: `${stable} of ${pixels} pixels stable; on those class ${pct(sameClass)}, count ${pct(sameCount)}`,
      });
      expect(nan).toBe(0);
      // Not blank: the view shows several basins, and most of it is not chaotic.
      expect(classes.size).toBeGreaterThan(1);
      expect(stable / pixels).toBeGreaterThan(0.8);
      expect(sameClass / stable).toBeGreaterThanOrEqual(0.995);
      expect(sameCount / stable).toBeGreaterThanOrEqual(0.99);
    });
  }

  test('z = 0, where the derivative of z³ − 1 vanishes, is no root and not NaN', async ({ page }) => {
    // 5×5 around 0: the middle pixel's point is exactly 0 in float32 too.
    const view: View = { name: 'zero', fractal: {}, center: ['0', '0'], scale: '1', width: 5, height: 5 };
    const result = await callRender(page, 'channels', documentOf(view));
    if (!result.ok) throw new Error(result.error);
    const gpu = float32s(result.base64);
    expect(Array.from(gpu.subarray(4 * 12, 4 * 12 + 3))).toEqual([-1, -1, -1]);
    // trap: the distance from 0 to the nearest root, 1 up to float32 rounding
    expect(gpu[4 * 12 + 3]).toBeCloseTo(1, 6);
    expect(gpu.some(Number.isNaN)).toBe(false);
  });

  test('the raw export carries the root index and −1 for no root', async ({ page }) => {
    const view = views[4]!;
    const result = await callRender(page, 'raw', documentOf(view));
    if (!result.ok) throw new Error(result.error);
    const raw = float32s(result.base64);
    expect(raw.length).toBe(view.width * view.height * 2);
    const seen = new Set<number>();
    for (let p = 0; p < view.width * view.height; p++) seen.add(raw[2 * p + 1]!);
    expect([...seen].sort()).toEqual([-1, 0, 1, 2]);
    // Pixel nearest z = 0 sits in the cycle's basin: count −1, class −1.
    const [i, j] = [Math.round(view.width / 2 - 0.2 / (3 / view.height) - 0.5), view.height / 2];
    expect([raw[2 * (j * view.width + i)], raw[2 * (j * view.width + i) + 1]]).toEqual([-1, -1]);
  });
});
