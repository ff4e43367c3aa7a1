import { expect, test, type Page } from '@playwright/test';
import { callRender, caseDocument, escapeCase, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * Deep zoom in a real browser (WebGL2 in SwiftShader): a shallow view loads no worker and no
 * arbitrary-precision code; a 1e-300 view renders by perturbation (worker orbit, extended-exponent deltas)
 * without NaN. Images stay tiny: SwiftShader runs on the CPU, shared with other test runs.
 */
function scripts(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (request) => {
    if (/\.(js|ts)(\?|$)/.test(request.url())) urls.push(new URL(request.url()).pathname);
  });
  return urls;
}

const DEEP_CODE = /deepRenderer|referenceOrbit|orbitClient|bigFixed|perturb/;

test('shallow views load no deep-zoom code; a 1e-300 view loads it and renders without NaN', async ({
  page,
}) => {
  const loaded = scripts(page);
  await openRenderPage(page);
  const shallow = await callRender(page, 'channels', caseDocument(escapeCase('pub-full')), {
    width: 160,
    height: 90,
  });
  if (!shallow.ok) throw new Error(shallow.error);
  expect(shallow.precision).toBe('f32');
  expect(loaded.filter((u) => DEEP_CODE.test(u))).toEqual([]);

  const doc = {
    format: 'chaos',
    version: 1,
    settings: { width: 64, height: 36 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 4000 },
        render: { method: 'complexPlot', center: ['0', '1'], scale: '1e-300', rotation: 0.3 },
        shader: { type: 'smooth' },
      },
    ],
  };
  const out = await callRender(page, 'channels', doc);
  if (!out.ok) throw new Error(out.error);
  expect(out.precision).toBe('perturbation');
  expect(loaded.some((u) => /deepRenderer/.test(u))).toBe(true);
  expect(loaded.some((u) => /referenceOrbit\.worker/.test(u))).toBe(true);
  const ch = float32s(out.base64);
  const counts = new Set<number>();
  for (let k = 0; k < ch.length; k += 4) {
    expect(Number.isNaN(ch[k]!) || Number.isNaN(ch[k + 2]!)).toBe(false);
    counts.add(ch[k]!);
  }
  expect(counts.size).toBeGreaterThan(3);
  expect(counts.has(-1)).toBe(false);
});
