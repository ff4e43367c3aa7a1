import { expect, test } from '@playwright/test';
import { df64Offset, df64Pixel } from '../src/precision/df64/arithmetic.ts';
import { callRender, caseDocument, float32s, openRenderPage, referenceCase } from './renderPageClient.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';

/**
 * df64 on the browser's real GPU path (ANGLE and SwiftShader compile the program the app runs). A compiler
 * that folds the error-free transforms would silently give float32 results, so the first test makes the
 * count hinge on a low part.
 */

/** c = 1/4 + ε escapes after about π/√ε iterations; at c = 1/4 itself the orbit stays bounded. */
function cuspDocument(precision: string): unknown {
  return {
    format: 'chaos',
    version: 1,
    // 2×1 pixels of a view 2e-9 high: the right pixel's offset is u = s/2 = 1e-9, so its point is
    // twoSum(0.25, 1e-9), which float32 rounds to 0.25
    settings: { width: 2, height: 1 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 200000 },
        render: { method: 'complexPlot', center: ['0.25', '0'], scale: '2e-9', precision },
        shader: { type: 'smooth' },
      },
    ],
  };
}

test('twoSum(0.25, 1e-9) keeps its low part on the GPU: the count reveals ε ≈ 1e-9', async ({ page }) => {
  await openRenderPage(page);
  const out = await callRender(page, 'channels', cuspDocument('df64'));
  if (!out.ok) throw new Error(out.error);
  expect(out.precision).toBe('df64');
  const ch = float32s(out.base64);
  // left pixel 0.25 − 1e-9 is inside the cardioid; right pixel 0.25 + 1e-9 escapes
  expect(ch[0]).toBe(-1);
  const count = ch[4]!;
  const params = {
    plane: 'parameter',
    power: 2,
    maxiter: 200000,
    bailout: 2,
    interiorCheck: true,
  } as const;
  const cpu = df64Pixel(params, ['0.25', '0'], df64Offset(1, 0, 2, 1, '2e-9')).count;
  // with the low part lost the point is 1/4 exactly and never escapes
  expect(count).toBeGreaterThan(0);
  const lowPart = (Math.PI / count) ** 2;
  console.log(`GPU df64: count ${count} (CPU mirror ${cpu}), so the low part ≈ ${lowPart.toPrecision(4)}`);
  expect(Math.abs(count - cpu)).toBeLessThanOrEqual(2);
  expect(lowPart).toBeGreaterThan(0.99e-9);
  expect(lowPart).toBeLessThan(1.01e-9);
});

test('GPU df64 counts of pub-seahorse-1e-5 match the MPFR reference on ≥ 99 % of stable samples', async ({
  page,
}) => {
  await openRenderPage(page);
  const c = referenceCase('pub-seahorse-1e-5');
  const out = await callRender(page, 'raw', caseDocument(c), { precision: 'df64' });
  if (!out.ok) throw new Error(out.error);
  expect(out.precision).toBe('df64');
  expect(out.notices).toEqual([]);
  // the raw export: [count, class] per pixel, rows from the top
  const raw = float32s(out.base64);
  expect(raw.length).toBe(c.width * c.height * 2);
  const { stable, exact } = compareCounts(c.samples, (s) => raw[(s.j * c.width + s.i) * 2]!);
  expect(raw.some(Number.isNaN)).toBe(false);
  console.log(
    `GPU df64 pub-seahorse-1e-5: ${(exact * 100).toFixed(1)} % of ${stable} stable samples exact, ${out.renderMs.toFixed(0)} ms`,
  );
  expect(stable).toBeGreaterThan(0);
  expect(exact).toBeGreaterThanOrEqual(0.99);
});

test('df64 on the GPU: extremes stay finite, and a Julia view matches the CPU mirror', async ({ page }) => {
  await openRenderPage(page);
  const doc = (fractal: Record<string, unknown>, render: Record<string, unknown>, shader = 'orbitTrap') => ({
    format: 'chaos',
    version: 1,
    settings: { width: 4, height: 2 },
    keyframes: [
      {
        fractal,
        render: { method: 'complexPlot', precision: 'df64', ...render },
        shader: { type: shader },
      },
    ],
  });
  const channels = async (d: unknown): Promise<Float32Array> => {
    const out = await callRender(page, 'channels', d);
    if (!out.ok) throw new Error(out.error);
    expect(out.precision).toBe('df64');
    return float32s(out.base64);
  };
  // |c| ≈ 1.4e6, power 32: z₂ = c^32 overflows float32 (inf, then NaN in the error terms)
  const far = await channels(
    doc(
      { type: 'mandelbrot', power: 32, bailout: 1e10, iterations: 100 },
      { center: ['1e6', '1e6'], scale: '1e-3' },
    ),
  );
  const once = await channels(
    doc({ type: 'mandelbrot', iterations: 1 }, { center: ['0', '0'], scale: '1' }, 'smooth'),
  );
  for (let p = 0; p < 8; p++) {
    expect([far[4 * p], once[4 * p]]).toEqual([2, -1]);
    for (let k = 0; k < 4; k++) expect(Number.isFinite(far[4 * p + k]!)).toBe(true);
  }

  const c = referenceCase('pub-julia');
  const width = 32;
  const height = 18;
  const out = await callRender(page, 'channels', caseDocument(c), { precision: 'df64', width, height });
  if (!out.ok) throw new Error(out.error);
  const gpu = float32s(out.base64);
  const params = {
    plane: 'dynamical',
    power: 2,
    maxiter: c.maxiter,
    bailout: c.bailout,
    c: [Number(c.c![0]), Number(c.c![1])],
    periodicity: true,
  } as const;
  let same = 0;
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const cpu = df64Pixel(params, c.center, df64Offset(i, j, width, height, c.scale, c.rotation ?? 0));
      if (gpu[(j * width + i) * 4] === cpu.count) same++;
    }
  }
  expect(same / (width * height)).toBeGreaterThanOrEqual(0.98);
});
