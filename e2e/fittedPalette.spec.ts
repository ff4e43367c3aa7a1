import { expect, test } from '@playwright/test';
import { callRender, openRenderPage, SEAHORSE } from './renderPageClient.ts';

/**
 * The palette fitted to the view, on the GPU: the seahorse valley at 1e-12 and 5000 iterations, which the
 * cycling mapping of version 1 draws as an almost uniform dark blue, spans the palette. Small images:
 * SwiftShader runs on the CPU.
 */
const WIDTH = 160;
const HEIGHT = 90;

function seahorse(version: number | undefined, shader: Record<string, unknown>) {
  return {
    format: 'chaos',
    ...(version === undefined ? {} : { version }),
    settings: { width: WIDTH, height: HEIGHT },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 5000 },
        render: { method: 'complexPlot', center: [...SEAHORSE], scale: '1e-12' },
        shader: { type: 'smooth', ...shader },
      },
    ],
  };
}

/** Relative luminance of the 95th minus the 5th percentile pixel. */
function luminanceSpread(base64: string): number {
  const bytes = Buffer.from(base64, 'base64');
  const lum: number[] = [];
  for (let i = 0; i < bytes.length; i += 4)
    lum.push((0.2126 * bytes[i]! + 0.7152 * bytes[i + 1]! + 0.0722 * bytes[i + 2]!) / 255);
  lum.sort((a, b) => a - b);
  return lum[Math.floor(lum.length * 0.95)]! - lum[Math.floor(lum.length * 0.05)]!;
}

test('the seahorse view at 1e-12 spans the palette with the fitted mapping, not with the old one', async ({
  page,
}) => {
  await openRenderPage(page);
  const fitted = await callRender(page, 'rgba', seahorse(undefined, {}));
  if (!fitted.ok) throw new Error(fitted.error);
  // a version 1 document keeps the mapping it was made with
  const old = await callRender(page, 'rgba', seahorse(1, {}));
  if (!old.ok) throw new Error(old.error);
  const spreads = { fitted: luminanceSpread(fitted.base64), old: luminanceSpread(old.base64) };
  console.info(
    `luminance p95 − p5 (${fitted.precision}): fitted ${spreads.fitted.toFixed(3)}, version 1 ${spreads.old.toFixed(3)}`,
  );
  expect(spreads.fitted).toBeGreaterThanOrEqual(0.5);
  expect(spreads.old).toBeLessThan(0.5);
});
