import { expect, test, type BrowserContext, type Page } from '@playwright/test';
import { canvasPixels, foldPanel, shareUrl, waitRendered } from './appHelpers.ts';
import { CENSUS_PIXELS, censusSize, MAX_SLICED_PIXELS } from '../src/scene/limitRaise.ts';
import { callRender, float32s, openRenderPage, SEAHORSE } from './renderPageClient.ts';
import { minibrotRaiseDocument } from '../tests/support/referenceCases.ts';

/**
 * Raising an auto limit from a frame's own pixels (`scene/limitRaise.ts`, the WebGL2 backend's kept slice
 * state): the probe's coarse grid misses the thin filaments of a seahorse-valley view, the frame's census
 * raises its limit, the pixels at the limit continue from their saved state, and the result equals a
 * single render at the final limit; the app's status bar and the render page's result tell the image's
 * census.
 */

test.use({ viewport: { width: 640, height: 400 } });

/** no frame drawn with this is cut into slices: a reference drawn in one draw per tile */
const WHOLE = 1e9;
/**
 * A view of the zoom from the full view into the seahorse point whose probe under-chooses: filaments
 * between its grid points escape past its limit (drawn in float32 however coarse: both sides of each
 * comparison are the same float32 program).
 */
const FILAMENTS = '1e-5';

function doc(iterations: number | 'auto', width = 320, height = 180, scale = FILAMENTS) {
  return {
    format: 'chaos',
    version: 1,
    settings: { width, height },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center: [...SEAHORSE], scale, precision: 'f32' },
        shader: { type: 'smooth' },
      },
    ],
  };
}

interface Limit {
  readonly iterations: number;
  readonly mode: string;
  readonly atLimit: number;
  readonly raisedFrom?: number;
  readonly decidedAt?: { readonly width: number; readonly height: number };
}

async function channels(page: Page, d: unknown, slices?: number) {
  const result = await callRender(page, 'channels', d, slices ? { sliceIterations: slices } : {});
  if (!result.ok) throw new Error(result.error);
  return { values: float32s(result.base64), limit: result.limit as Limit | undefined };
}

/** Pixels whose count (channel 0) escaped after `after` and by `by`. */
function escapedBetween(values: Float32Array, after: number, by: number): number {
  let n = 0;
  for (let p = 0; p < values.length; p += 4) if (values[p]! > after && values[p]! <= by) n++;
  return n;
}

/** A view of the seahorse zoom that the render page raises at `size` (the app's canvas), and its limit. */
async function raisedView(page: Page, size: { width: number; height: number }) {
  for (const scale of ['1e-5', '7e-6', '1.5e-5', '5e-6', '2e-5', '3e-6']) {
    const { limit } = await channels(page, doc('auto', size.width, size.height, scale));
    if (limit?.raisedFrom !== undefined) return { scale, limit };
  }
  throw new Error(`no view of the seahorse zoom is raised at ${size.width}×${size.height}`);
}

/**
 * The app with its panel folded (the view fills the canvas, and stays folded for the context's next pages),
 * a render page beside it, and a view of the seahorse zoom that the render page raises at the canvas's size.
 */
async function appAndRaisedView(page: Page, context: BrowserContext) {
  await page.goto('/');
  await waitRendered(page);
  await foldPanel(page);
  const size = await canvasPixels(page);
  const renderPage = await context.newPage();
  await openRenderPage(renderPage);
  return { size, renderPage, ...(await raisedView(renderPage, size)) };
}

test.describe('raising an auto limit from the frame', () => {
  test('an under-chosen limit is raised, continued, and equals a single render at the final limit', async ({
    page,
  }) => {
    await openRenderPage(page);
    const auto = await channels(page, doc('auto'));
    const limit = auto.limit!;
    expect(limit.mode).toBe('auto');
    // the probe's limit was raised by doublings
    expect(limit.raisedFrom).toBeGreaterThan(0);
    expect(Math.log2(limit.iterations / limit.raisedFrom!) % 1).toBe(0);
    expect(limit.iterations).toBeGreaterThan(limit.raisedFrom!);

    const final = await channels(page, doc(limit.iterations), WHOLE);
    let differ = 0;
    for (let k = 0; k < final.values.length; k++) if (!Object.is(auto.values[k], final.values[k])) differ++;
    expect(differ).toBe(0);
    // the raise had work: pixels at the probe's limit escaped after it
    const points = final.values.length / 4;
    expect(escapedBetween(final.values, limit.raisedFrom!, limit.iterations)).toBeGreaterThan(0);

    // the census is the image's: it counts at least the pixels at the final limit that a far higher limit
    // lets escape, and the frame ended by a fruitless doubling, not under the allowed share
    const far = await channels(page, doc(limit.iterations * 16), WHOLE);
    const pastFinal = escapedBetween(far.values, limit.iterations, Infinity) / points;
    expect(limit.atLimit).toBeGreaterThanOrEqual(pastFinal - 1e-4);
    expect(limit.atLimit).toBeGreaterThan(0.005);

    // the colored frame is raised the same way
    const rgba = await callRender(page, 'rgba', doc('auto'));
    const fixed = await callRender(page, 'rgba', doc(limit.iterations), { sliceIterations: WHOLE });
    if (!rgba.ok || !fixed.ok) throw new Error('rgba render failed');
    expect((rgba.limit as Limit).iterations).toBe(limit.iterations);
    const a = Buffer.from(rgba.base64, 'base64');
    const b = Buffer.from(fixed.base64, 'base64');
    let worst = 0;
    for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k]! - b[k]!));
    expect(worst).toBeLessThanOrEqual(1);
  });

  test('a frame too large to continue its pixels decides its limit on a smaller frame of its view, then draws once', async ({
    page,
  }) => {
    test.slow();
    await openRenderPage(page);
    // just past the largest frame whose state is kept, so the frame draws at its final limit straight away
    const big = { width: 1500, height: Math.ceil(MAX_SLICED_PIXELS / 1500) + 20 };
    const small = censusSize(big.width, big.height);
    expect(small.width * small.height).toBeLessThanOrEqual(CENSUS_PIXELS);
    const { scale, limit } = await raisedView(page, small);
    const auto = await channels(page, doc('auto', big.width, big.height, scale));
    // the limit is the smaller frame's, raised from the same probe
    expect(auto.limit).toMatchObject({
      mode: 'auto',
      iterations: limit.iterations,
      raisedFrom: limit.raisedFrom,
    });
    const fixed = await channels(page, doc(limit.iterations, big.width, big.height, scale), WHOLE);
    let differ = 0;
    for (let k = 0; k < fixed.values.length; k++) if (!Object.is(auto.values[k], fixed.values[k])) differ++;
    expect(differ).toBe(0);
  });

  test('a fixed limit is never raised, and a frame that needs no raise keeps the probe’s limit', async ({
    page,
  }) => {
    await openRenderPage(page);
    const fixed = await channels(page, doc(500));
    expect(fixed.limit).toMatchObject({ iterations: 500, mode: 'fixed' });
    expect(fixed.limit!.raisedFrom).toBeUndefined();
    const full = await channels(page, doc('auto', 160, 90, '3'));
    expect(full.limit!.mode).toBe('auto');
    expect(full.limit!.raisedFrom).toBeUndefined();
  });

  test('frames whose state cannot continue are raised by rendering again and equal a fixed render there', async ({
    page,
  }) => {
    await openRenderPage(page);
    // df64 iterates no float32 state; an orbit trap follows the orbit, which the state does not keep
    const variants = [
      { precision: 'df64', shader: { type: 'smooth' } },
      { precision: 'f32', shader: { type: 'orbitTrap' } },
    ];
    for (const variant of variants) {
      const at = (iterations: number | 'auto') => {
        const d = doc(iterations);
        const keyframe = d.keyframes[0]!;
        return {
          ...d,
          keyframes: [
            {
              ...keyframe,
              render: { ...keyframe.render, precision: variant.precision },
              shader: variant.shader,
            },
          ],
        };
      };
      const auto = await callRender(page, 'rgba', at('auto'));
      if (!auto.ok) throw new Error(auto.error);
      expect(auto.precision).toBe(variant.precision);
      const limit = auto.limit as Limit;
      // every pixel not escaped counts at the limit here (their channels prove none bounded): raised
      expect(limit.raisedFrom, variant.shader.type).toBeGreaterThan(0);
      const fixed = await callRender(page, 'rgba', at(limit.iterations));
      if (!fixed.ok) throw new Error(fixed.error);
      expect(Buffer.from(auto.base64, 'base64').equals(Buffer.from(fixed.base64, 'base64'))).toBe(true);
    }
  });

  test('a float32-delta deep frame continues only the pixels a raise needs, and equals a single render at its final limit', async ({
    page,
  }) => {
    test.slow();
    await openRenderPage(page);
    for (const backend of ['webgl2', 'webgpu'] as const) {
      const auto = await callRender(page, 'channels', minibrotRaiseDocument('auto'), { backend });
      if (!auto.ok) throw new Error(auto.error);
      expect([auto.backend, auto.precision]).toEqual([backend, 'perturbation']);
      const limit = auto.limit as Limit;
      expect(limit.raisedFrom, backend).toBeGreaterThan(0);
      const raises = Math.log2(limit.iterations / limit.raisedFrom!);
      expect(raises % 1).toBe(0);
      expect(raises).toBeGreaterThan(0);

      // another view between them, so the fixed render computes its own channels rather than finding these
      const other = await callRender(page, 'channels', minibrotRaiseDocument(500), { backend });
      expect(other.ok).toBe(true);
      const fixed = await callRender(page, 'channels', minibrotRaiseDocument(limit.iterations), { backend });
      if (!fixed.ok) throw new Error(fixed.error);
      expect(fixed.deep!.iterateMs, 'the fixed render iterated its own frame').toBeGreaterThan(0);
      const a = float32s(auto.base64);
      const b = float32s(fixed.base64);
      expect(a.length).toBe(b.length);
      let differ = 0;
      for (let k = 0; k < b.length; k++) if (!Object.is(a[k], b[k])) differ++;
      expect(differ, `${backend}: channels differing from the fixed render`).toBe(0);

      // Continued, not restarted: each raise from L continued every pixel at L's limit (those escaping after
      // L among them), and besides those only pixels whose path L's limit cut, within a skip of it. Rendering
      // again would iterate every pixel at each raise.
      const points = b.length / 4;
      let least = 0;
      let most = 0;
      for (let from = limit.raisedFrom!; from < limit.iterations; from *= 2) {
        least += escapedBetween(b, from, Infinity);
        for (let p = 0; p < b.length; p += 4) if (b[p]! < 0 || b[p]! > from / 2) most++;
      }
      expect(least, backend).toBeGreaterThan(0);
      expect(auto.resumedPixels, backend).toBeGreaterThanOrEqual(least);
      expect(auto.resumedPixels, backend).toBeLessThanOrEqual(most);
      expect(most, backend).toBeLessThan(0.1 * points * raises);
    }
  });

  test('a WebGPU frame continues its running pixels from their kept state and equals a single render at its final limit', async ({
    page,
  }) => {
    await openRenderPage(page);
    const auto = await callRender(page, 'channels', doc('auto'), { backend: 'webgpu' });
    if (!auto.ok) throw new Error(auto.error);
    expect(auto.backend).toBe('webgpu');
    const limit = auto.limit as Limit;
    expect(limit.mode).toBe('auto');
    expect(limit.raisedFrom).toBeGreaterThan(0);
    const raises = Math.log2(limit.iterations / limit.raisedFrom!);
    expect(raises % 1).toBe(0);
    expect(raises).toBeGreaterThan(0);

    // a fixed limit is drawn whole, in one draw per tile: every raw channel of every pixel is the same
    const fixed = await callRender(page, 'channels', doc(limit.iterations), { backend: 'webgpu' });
    if (!fixed.ok) throw new Error(fixed.error);
    expect(fixed.limit).toMatchObject({ iterations: limit.iterations, mode: 'fixed' });
    const a = float32s(auto.base64);
    const b = float32s(fixed.base64);
    expect(a.length).toBe(b.length);
    let differ = 0;
    for (let k = 0; k < b.length; k++) if (!Object.is(a[k], b[k])) differ++;
    expect(differ).toBe(0);
    // cut into short slices, every boundary a point the state stops and goes on from: the same channels
    const sliced = await callRender(page, 'channels', doc('auto'), {
      backend: 'webgpu',
      sliceIterations: 96,
    });
    if (!sliced.ok) throw new Error(sliced.error);
    expect((sliced.limit as Limit).iterations).toBe(limit.iterations);
    expect(sliced.base64 === fixed.base64, 'the frame in 96-iteration slices equals the fixed render').toBe(
      true,
    );

    // Continued, not restarted: each raise from L (its state at L rounded up to a slice end S) went on
    // with the pixels still running at S, which include every pixel escaping after S and at most those
    // besides that had not escaped by L. Rendering again would iterate every pixel at each raise.
    const points = b.length / 4;
    let least = 0;
    let most = 0;
    for (let from = limit.raisedFrom!; from < limit.iterations; from *= 2) {
      const end = Math.ceil(from / 32) * 32;
      least += escapedBetween(b, end, Infinity);
      for (let p = 0; p < b.length; p += 4) if (b[p]! < 0 || b[p]! > from) most++;
    }
    expect(least).toBeGreaterThan(0);
    expect(auto.resumedPixels).toBeGreaterThanOrEqual(least);
    expect(auto.resumedPixels).toBeLessThanOrEqual(most);
    expect(most).toBeLessThan(0.5 * points * raises);

    // the colored frame is raised the same way
    const rgba = await callRender(page, 'rgba', doc('auto'), { backend: 'webgpu' });
    const flat = await callRender(page, 'rgba', doc(limit.iterations), { backend: 'webgpu' });
    if (!rgba.ok || !flat.ok) throw new Error('rgba render failed');
    expect((rgba.limit as Limit).iterations).toBe(limit.iterations);
    expect(rgba.resumedPixels).toBe(auto.resumedPixels);
    const x = Buffer.from(rgba.base64, 'base64');
    const y = Buffer.from(flat.base64, 'base64');
    let worst = 0;
    for (let k = 0; k < x.length; k++) worst = Math.max(worst, Math.abs(x[k]! - y[k]!));
    expect(worst).toBeLessThanOrEqual(1);
  });

  test('the app’s status bar shows the raised limit and the image’s census', async ({ page, context }) => {
    const { size, scale, limit } = await appAndRaisedView(page, context);
    await page.evaluate((d) => window.chaos!.setDocument(d), doc('auto', size.width, size.height, scale));
    await waitRendered(page);
    const text = await page.locator('.status-bar [data-field="limit"]').textContent();
    const match = /^iterations: (\d+) \(auto\), (0|< 0\.1|\d+\.\d) % at the limit$/.exec(text ?? '');
    expect(match, text ?? '').not.toBeNull();
    expect(Number(match![1])).toBe(limit.iterations);
    if (match![2] !== '< 0.1') expect(Math.abs(Number(match![2]) - 100 * limit.atLimit)).toBeLessThan(0.06);
  });

  test('a raised frame cancelled by the next scene leaves that scene drawn right', async ({
    page,
    context,
  }) => {
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const { size, renderPage, scale } = await appAndRaisedView(page, context);
    await page.evaluate((d) => window.chaos!.setDocument(d), doc('auto', size.width, size.height, scale));
    // the raised frame is drawing (past choosing its limit) when the next scene replaces it
    await expect(page.locator('.status-bar [data-field="state"]')).toHaveText('rendering');
    const next = doc(300, size.width, size.height, '0.5');
    await page.evaluate((d) => window.chaos!.setDocument(d), next);
    await waitRendered(page);
    const shown = await canvasPixels(page);
    const reference = await callRender(renderPage, 'rgba', next);
    if (!reference.ok) throw new Error(reference.error);
    const expected = Buffer.from(reference.base64, 'base64');
    let differ = 0;
    for (let k = 0; k < expected.length; k++) if (Math.abs(expected[k]! - shown.data[k]!) > 1) differ++;
    expect(differ).toBe(0);
    await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(/^iterations: 300, /);
    expect(errors).toEqual([]);
  });

  test('an app opened on a view its frame raises keeps the first picture up, then shows the raised one', async ({
    page,
    context,
  }) => {
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // the panel folded in the context's first page stays folded: the view fills the canvas from the start
    const { size, renderPage, scale, limit } = await appAndRaisedView(page, context);
    const opened = doc('auto', size.width, size.height, scale);
    const app = await context.newPage();
    app.on('pageerror', (e) => errors.push(e.message));
    await app.goto(shareUrl(opened));
    await waitRendered(app);
    // the first picture was drawn before three.js loaded; three.js counted the frame and raised it
    const marks = await app.evaluate(() =>
      ['chaos:first-frame', 'chaos:renderer-loaded'].map(
        (m) => performance.getEntriesByName(m)[0]?.startTime,
      ),
    );
    expect(marks[0]).toBeGreaterThan(0);
    expect(marks[1]).toBeGreaterThan(marks[0]!);
    await expect(app.locator('.status-bar [data-field="limit"]')).toHaveText(
      new RegExp(`^iterations: ${limit.iterations} \\(auto\\), `),
    );
    const shown = await canvasPixels(app);
    const reference = await callRender(renderPage, 'rgba', opened);
    if (!reference.ok) throw new Error(reference.error);
    expect((reference.limit as Limit).iterations).toBe(limit.iterations);
    const expected = Buffer.from(reference.base64, 'base64');
    let differ = 0;
    for (let k = 0; k < expected.length; k++) if (Math.abs(expected[k]! - shown.data[k]!) > 1) differ++;
    expect(differ).toBe(0);
    expect(errors).toEqual([]);
  });
});
