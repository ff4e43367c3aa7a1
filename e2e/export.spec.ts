import { expect, test } from '@playwright/test';
import {
  callRender,
  caseDocument,
  referenceCase,
  float32s,
  openRenderPage,
  pngSize,
} from './renderPageClient.ts';

/** Raw-export counts at the stable reference samples of a case: fraction that match exactly. */
function stableMatch(id: string, counts: Float32Array, width: number): { matched: number; total: number } {
  const stable = referenceCase(id).samples.filter((s) => s.stable);
  const matched = stable.filter((s) => counts[2 * (s.j * width + s.i)] === s.count).length;
  return { matched, total: stable.length };
}

test.describe('export through render.html', () => {
  test.beforeEach(async ({ page }) => openRenderPage(page));

  for (const id of ['pub-full', 'pub-julia']) {
    test(`raw export of ${id} matches the stable reference samples`, async ({ page }) => {
      const c = referenceCase(id);
      const result = await callRender(page, 'raw', caseDocument(c));
      if (!result.ok) throw new Error(result.error);
      expect([result.width, result.height]).toEqual([c.width, c.height]);
      const values = float32s(result.base64);
      expect(values.length).toBe(c.width * c.height * 2);
      const { matched, total } = stableMatch(id, values, c.width);
      expect(total).toBeGreaterThan(100);
      test.info().annotations.push({ type: 'stable samples matched', description: `${matched}/${total}` });
      expect(matched / total).toBeGreaterThanOrEqual(0.995);
      // class follows count: 0 escaped, 1 bounded; no NaN anywhere (Julia may escape at n = 0).
      for (let p = 0; p < c.width * c.height; p++) {
        const count = values[2 * p]!;
        const cls = values[2 * p + 1]!;
        if (!(count === -1 ? cls === 1 : cls === 0 && count >= 0))
          throw new Error(`pixel ${p}: [${count}, ${cls}]`);
      }
    });
  }

  test('interior check and periodicity leave every count of pub-full unchanged', async ({ page }) => {
    const c = referenceCase('pub-full');
    const fast = await callRender(page, 'raw', caseDocument(c, { interiorCheck: true, periodicity: true }));
    const plain = await callRender(
      page,
      'raw',
      caseDocument(c, { interiorCheck: false, periodicity: false }),
    );
    if (!fast.ok) throw new Error(fast.error);
    if (!plain.ok) throw new Error(plain.error);
    expect(fast.base64 === plain.base64).toBe(true);
    const bounded = float32s(fast.base64).filter((v, k) => k % 2 === 0 && v === -1).length;
    expect(bounded).toBeGreaterThan(10_000);
  });

  test('rejects an invalid document with the path of the field', async ({ page }) => {
    const result = await callRender(page, 'png', {
      keyframes: [{ fractal: { type: 'mandelbrot', iterations: 0 } }],
    });
    expect(result).toEqual({ ok: false, error: 'keyframes[0].fractal.iterations: expected an integer ≥ 1' });
    expect(await callRender(page, 'svg', {})).toMatchObject({
      ok: false,
      error: /svg export is for line drawings/,
    });
  });
});

test.describe('line drawings', () => {
  test('export as PNG and SVG at the document size, and refuse raw data', async ({ page }) => {
    await openRenderPage(page);
    const doc = { settings: { width: 200, height: 150 }, keyframes: [{ fractal: { type: 'tree' } }] };
    const png = await callRender(page, 'png', doc);
    if (!png.ok) throw new Error(png.error);
    expect(png.backend).toBe('canvas2d');
    expect(pngSize(Buffer.from(png.base64, 'base64'))).toEqual({ width: 200, height: 150 });
    const svg = await callRender(page, 'svg', doc);
    if (!svg.ok) throw new Error(svg.error);
    expect(svg.svg).toMatch(/^<svg [^>]*width="200" height="150"/);
    expect(svg.svg).toContain('<path');
    expect(await callRender(page, 'raw', doc)).toMatchObject({
      ok: false,
      error: /raw export needs an escape-time scene/,
    });
  });
});

test.describe('PNG export', () => {
  const doc = {
    settings: { width: 300, height: 200 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 300 },
        render: { method: 'complexPlot', center: ['-0.74', '0.15'], scale: '0.3', rotation: 0.4 },
      },
    ],
  };

  test('has the document size and the same bytes whatever the window size', async ({ browser }) => {
    const images: Buffer[] = [];
    for (const viewport of [
      { width: 320, height: 240 },
      { width: 1100, height: 700 },
    ]) {
      const context = await browser.newContext({ viewport });
      const page = await context.newPage();
      await openRenderPage(page);
      const result = await callRender(page, 'png', doc);
      if (!result.ok) throw new Error(result.error);
      images.push(Buffer.from(result.base64, 'base64'));
      await context.close();
    }
    expect(pngSize(images[0]!)).toEqual({ width: 300, height: 200 });
    expect(images[0]!.equals(images[1]!)).toBe(true);
  });

  test('renders 8000×8000 in tiles', async ({ page }) => {
    test.setTimeout(300_000);
    await openRenderPage(page);
    const big = {
      settings: { width: 8000, height: 8000 },
      keyframes: [{ fractal: { type: 'mandelbrot', iterations: 20 } }],
    };
    const result = await callRender(page, 'png', big);
    if (!result.ok) throw new Error(result.error);
    expect(result.tiles).toBeGreaterThanOrEqual(4);
    const bytes = Buffer.from(result.base64, 'base64');
    expect(pngSize(bytes)).toEqual({ width: 8000, height: 8000 });
    // Not blank: a flat 8000×8000 image would deflate to a few hundred kilobytes at most.
    expect(bytes.length).toBeGreaterThan(500_000);
  });
});
