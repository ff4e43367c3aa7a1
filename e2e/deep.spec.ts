import { expect, test, type Page } from '@playwright/test';
import { openPanel, waitRendered } from './appHelpers.ts';
import {
  callRender,
  caseDocument,
  referenceCase,
  float32s,
  openRenderPage,
  SEAHORSE,
} from './renderPageClient.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { pixelGeometry, pixelOffset } from '../src/precision/pipeline/view.ts';
import { perturbPixel } from '../src/precision/kernels/pixelMirror.ts';
import { referenceOrbit } from '../src/precision/orbit/referenceOrbit.ts';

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

// the deep pipeline's chunks: the WebGL2 passes, the backend-neutral frame, orbits, tables, kernels
const DEEP_CODE =
  /deepRenderer|deepFrame|referenceOrbit|orbitClient|bigFixed|perturb|doubleDeltas|linearBla|quadBla/;

test('shallow views load no deep-zoom code; a 1e-300 view loads it and renders without NaN', async ({
  page,
}) => {
  const loaded = scripts(page);
  await openRenderPage(page);
  const shallow = await callRender(page, 'channels', caseDocument(referenceCase('pub-full')), {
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
  expect(loaded.some((u) => /deepFrame/.test(u))).toBe(true);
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

/** A message of the arbitrary-precision code (`precision/numbers/bigFixed.ts`), which all deep-zoom code needs. */
const DEEP_MARKER = 'expected a finite number';

test('the app at a shallow view loads no deep-zoom code; a deep auto view chooses its limit in a worker while the page answers input', async ({
  page,
}) => {
  await page.setViewportSize({ width: 320, height: 220 });
  // the limit worker is handed its probe 2 s late, so the page is watched while a limit is being chosen
  // (the probe itself takes a fraction of a second)
  await page.addInitScript(() => {
    const Base = window.Worker;
    window.Worker = class extends Base {
      late: boolean;
      constructor(url: string | URL, options?: WorkerOptions) {
        super(url, options);
        this.late = String(url).includes('limitProbe');
      }
      override postMessage(message: unknown, options?: StructuredSerializeOptions | Transferable[]): void {
        // one call per overload of postMessage (a transfer list or options), for the type checker
        const post = () =>
          Array.isArray(options) ? super.postMessage(message, options) : super.postMessage(message, options);
        if (this.late) setTimeout(post, 2000);
        else post();
      }
    };
  });
  const loaded = scripts(page);
  await page.goto('/');
  await waitRendered(page);
  await expect(page.locator('.status-bar [data-field="precision"]')).toHaveText('precision: float32');
  expect(loaded.filter((u) => DEEP_CODE.test(u) || /limitProbe|deepLimit/.test(u))).toEqual([]);
  // not in a chunk of its own, nor bundled into the chunks every scene loads
  const texts = await page.evaluate(
    (urls) => Promise.all(urls.map(async (u) => (await fetch(u)).text())),
    [...new Set(loaded)],
  );
  expect(texts.length).toBeGreaterThan(0);
  expect(texts.filter((t) => t.includes(DEEP_MARKER))).toEqual([]);

  // a parabolic point deep down: the probe raises its limit until its doublings stall
  const state = page.locator('.status-bar [data-field="state"]');
  await page.evaluate(() => {
    // the state shown when each key press is handled
    document.addEventListener('keydown', () => {
      const shown = document.querySelector('.status-bar [data-field="state"]')!.textContent ?? '';
      document.body.dataset.seen = `${document.body.dataset.seen ?? ''}|${shown}`;
    });
    window.chaos!.setDocument({
      format: 'chaos',
      version: 1,
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: 'auto' },
          render: { method: 'complexPlot', center: ['0.25', '0'], scale: '1e-20' },
          shader: { type: 'smooth' },
        },
      ],
    });
  });
  await expect(state).toHaveText('choosing iterations');
  // animation frames keep coming and a key press is handled, all while the limit is still being chosen
  const frames = await page.evaluate(
    () =>
      new Promise<number>((resolve) => {
        let n = 0;
        const tick = (): void => {
          n++;
          if (n >= 10) resolve(n);
          else requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      }),
  );
  expect(frames).toBe(10);
  await page.keyboard.press('Shift');
  const seen = await page.evaluate(() => (document.body.dataset.seen ?? '').split('|'));
  expect(seen).toContain('choosing iterations');
  await expect(state).not.toHaveText('choosing iterations', { timeout: 120_000 });
  await expect(page.locator('.status-bar [data-field="limit"]')).toHaveText(/^iterations: \d+ \(auto\)/);
  expect(loaded.some((u) => /limitProbe\.worker/.test(u))).toBe(true);
  // the main thread loads no probe of its own: the worker loads it (its resource timings are the worker's)
  expect(loaded.some((u) => /deepLimit/.test(u))).toBe(true);
  const mainThread = await page.evaluate(() =>
    performance.getEntriesByType('resource').map((entry) => new URL(entry.name).pathname),
  );
  expect(mainThread.some((u) => /limitProbe\.worker/.test(u))).toBe(true);
  expect(mainThread.filter((u) => /deepLimit/.test(u))).toEqual([]);
});

/** Stable reference samples of a case against rendered channels: exact, within one count, in/out flips. */
function compareWithReference(id: string, ch: Float32Array, width: number) {
  const e = compareCounts(referenceCase(id).samples, (s) => ch[(s.j * width + s.i) * 4]!);
  if (e.stable === 0) throw new Error(`${id}: no stable samples`);
  return e;
}

test('GPU float32 deltas: pub-m41-1e-50 and a perturbed Julia match the MPFR reference, iterations split across draws', async ({
  page,
}) => {
  await openRenderPage(page);
  const m41 = referenceCase('pub-m41-1e-50');
  // forced: on this machine's software GL, auto runs the deltas on the CPU (next test)
  const out = await callRender(page, 'channels', caseDocument(m41), { precision: 'perturbation' });
  if (!out.ok) throw new Error(out.error);
  expect(out.precision).toBe('perturbation');
  // 5000 iterations of 640×360 pixels do not fit one draw's budget: the passes carry the state
  expect(out.tiles).toBeGreaterThan(1);
  // every pixel's counted backward error stays under the 1/64-pixel threshold here: nothing goes to the CPU
  expect(out.corrected).toBe(0);
  expect(out.deep!.blaLevels).toBeGreaterThan(0);
  expect(out.deep!.backwardMax).toBeLessThan(1 / 64);
  const m = compareWithReference(m41.id, float32s(out.base64), m41.width);
  expect(m.stable).toBeGreaterThan(190);
  expect(m.flips).toBe(0);
  expect(m.exact).toBeGreaterThanOrEqual(0.95);
  expect(m.within1).toBeGreaterThanOrEqual(0.99);

  // Julia perturbs around the view center and rebases to the critical orbit (a second orbit in the texture)
  const julia = referenceCase('pub-julia');
  const jout = await callRender(page, 'channels', caseDocument(julia), { precision: 'perturbation' });
  if (!jout.ok) throw new Error(jout.error);
  expect(jout.precision).toBe('perturbation');
  const j = compareWithReference(julia.id, float32s(jout.base64), julia.width);
  expect(j.flips).toBe(0);
  expect(j.exact).toBeGreaterThanOrEqual(0.95);
});

test('an exact count of 314160 iterations (A097486) survives GPU perturbation with BLA', async ({ page }) => {
  await openRenderPage(page);
  const doc = (width: number, scale: string) => ({
    format: 'chaos',
    version: 1,
    settings: { width, height: 1 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 400000 },
        render: { method: 'complexPlot', center: ['-0.75', '0.00001'], scale },
        shader: { type: 'smooth' },
      },
    ],
  });
  // a 1×1 image's only pixel is the view center: c = −0.75 + 10⁻⁵ i exactly, which needs 314160 iterations;
  // its δ stays exactly 0, so bilinear approximation may skip the whole orbit
  const one = await callRender(page, 'channels', doc(1, '1e-20'), { precision: 'perturbation' });
  if (!one.ok) throw new Error(one.error);
  expect(one.precision).toBe('perturbation');
  expect(Array.from(float32s(one.base64).slice(0, 2))).toEqual([314160, 0]);
  // pixels ±5e-13 off the center crawl past the parabolic point (BLA steps where valid, single steps
  // elsewhere): the count must equal the CPU's double-delta count
  const two = await callRender(page, 'channels', doc(2, '1e-12'), { precision: 'perturbation' });
  if (!two.ok) throw new Error(two.error);
  const ch = float32s(two.base64);
  const view = { center: ['-0.75', '0.00001'] as const, scale: '1e-12', rotation: 0, width: 2, height: 1 };
  const g = pixelGeometry(view);
  const orbit = referenceOrbit({
    plane: 'parameter',
    power: 2,
    center: view.center,
    maxiter: 400000,
    bailout: 2,
    bits: g.bits,
  });
  const params = { plane: 'parameter', power: 2, maxiter: 400000, bailout: 2 } as const;
  for (let i = 0; i < 2; i++) {
    const cpu = perturbPixel(orbit, params, pixelOffset(view, g, i, 0), 'f64');
    expect(Math.abs(cpu.count - 314160)).toBeLessThanOrEqual(2);
    expect(ch[4 * i]).toBe(cpu.count);
  }
});

test('on software GL, auto iterates double deltas in a worker per core: every stable MPFR sample exact', async ({
  page,
}) => {
  const loaded = scripts(page);
  await openRenderPage(page);
  for (const id of ['pub-m41-1e-50', 'pub-cusp-1e-14']) {
    const c = referenceCase(id);
    const out = await callRender(page, 'channels', caseDocument(c));
    if (!out.ok) throw new Error(out.error);
    expect(out.precision).toBe('perturbation-f64');
    expect(out.deep!.backwardMax).toBeLessThan(1 / 64);
    const m = compareWithReference(id, float32s(out.base64), c.width);
    expect(m.stable).toBeGreaterThan(190);
    expect(m.exact).toBe(1);
  }
  expect(loaded.some((u) => /perturbRows\.worker/.test(u))).toBe(true);
  // the GPU's delta program is never assembled for it: no pass beyond the coloring draw
  const again = await callRender(page, 'channels', caseDocument(referenceCase('pub-m41-1e-50')));
  expect(again.ok && again.tiles).toBe(1);
});

test('the status bar shows the corrected pixels of a perturbation frame', async ({ page }) => {
  await page.setViewportSize({ width: 480, height: 320 });
  await page.goto('/');
  await waitRendered(page);
  const corrected = page.locator('.status-bar [data-field="corrected"]');
  await expect(corrected).toHaveText('');
  await page.evaluate(() =>
    window.chaos!.setDocument({
      format: 'chaos',
      version: 1,
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: 600 },
          render: { method: 'complexPlot', center: ['0', '1'], scale: '1e-60' },
          shader: { type: 'smooth' },
        },
      ],
    }),
  );
  await waitRendered(page);
  await expect(page.locator('.status-bar [data-field="precision"]')).toHaveText(/perturbation/);
  await expect(corrected).toHaveText(/^corrected \d+ px \((<0\.01|\d+\.\d\d) %\)$/);
  // the frame's measured error: its counts are exact for points this close to their pixels
  const backward = page.locator('.status-bar [data-field="backward"]');
  await expect(backward).toHaveText(/^max backward error \d\.\de[+-]\d+ px$/);
  const bound = Number(/error (\S+) px/.exec((await backward.textContent()) ?? '')![1]);
  expect(bound).toBeLessThan(1 / 64);
});

test('extremes on the GPU: 10⁶ iterations, an 8000-pixel-wide strip, bailout 1e10, |c| = 1e6', async ({
  page,
}) => {
  await openRenderPage(page);
  const doc = (width: number, center: [string, string], iterations: number, bailout = 2) => ({
    format: 'chaos',
    version: 1,
    settings: { width, height: 1 },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations, bailout },
        render: { method: 'complexPlot', center, scale: '1e-20', precision: 'perturbation' },
        shader: { type: 'smooth' },
      },
    ],
  });
  const counts = async (d: unknown): Promise<Float32Array> => {
    const out = await callRender(page, 'channels', d);
    if (!out.ok) throw new Error(out.error);
    expect(out.precision).toBe('perturbation');
    const ch = float32s(out.base64);
    expect(ch.filter((v) => Number.isNaN(v)).length).toBe(0);
    return ch;
  };
  // inside the main cardioid: every pixel runs all 10⁶ iterations (BLA skips most) and stays bounded
  const inside = await counts(doc(2, ['-0.1', '0.1'], 1_000_000));
  expect([inside[0], inside[4]]).toEqual([-1, -1]);
  // 8000 pixels across a boundary point, far from float32's reach
  const wide = await counts(doc(8000, ['-0.75', '0.1'], 2000, 1e10));
  for (let k = 0; k < wide.length; k += 4)
    if (!(wide[k]! > 0)) throw new Error(`pixel ${k / 4} did not escape`);
  // far outside the set: escapes at the first iteration
  const far = await counts(doc(1, ['1e6', '0'], 100));
  expect(far[0]).toBe(1);
});

test('the Render tab forces either delta engine; a new view cancels a CPU render in flight', async ({
  page,
}) => {
  await page.setViewportSize({ width: 480, height: 320 });
  // counts worker terminations (a cancelled render's row pool)
  await page.addInitScript(() => {
    const terminate = Worker.prototype.terminate;
    const w = window as unknown as { terminated: number };
    w.terminated = 0;
    Worker.prototype.terminate = function (this: Worker) {
      w.terminated++;
      terminate.call(this);
    };
  });
  const terminated = () => page.evaluate(() => (window as unknown as { terminated: number }).terminated);
  await page.goto('/');
  await waitRendered(page);
  const m41 = referenceCase('pub-m41-1e-50');
  const deepDoc = (center: readonly string[], scale: string, iterations: number) => ({
    format: 'chaos',
    version: 1,
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center, scale },
        shader: { type: 'smooth' },
      },
    ],
  });
  const precision = page.locator('.status-bar [data-field="precision"]');
  await page.evaluate((doc) => window.chaos!.setDocument(doc), deepDoc(m41.center, m41.scale, m41.maxiter));
  await waitRendered(page);
  await expect(precision).toHaveText('precision: perturbation, double deltas (deep zoom, CPU)');
  await openPanel(page);
  await page.locator('[data-tab="render"]').click();
  const select = page.locator('#render-precision');
  await select.selectOption('perturbation');
  await waitRendered(page);
  await expect(precision).toHaveText('precision: perturbation (deep zoom)');
  await select.selectOption('perturbation-f64');
  await waitRendered(page);
  await expect(precision).toHaveText('precision: perturbation, double deltas (deep zoom, CPU)');
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.render.precision)).toBe(
    'perturbation-f64',
  );

  // seconds of CPU work (every pixel needs ≥ 29,926 iterations), replaced by a light view a moment later
  await page.evaluate((doc) => window.chaos!.setDocument(doc), deepDoc(SEAHORSE, '1e-30', 200_000));
  await expect(page.locator('.status-bar [data-field="state"]')).toHaveText(/render/);
  // the row pool is in the frame's last pass (three quarters of its pixels, after the coarse passes' quarter):
  // the CPU render is under way in its workers, not between two passes, where none would be stopped
  await page.waitForFunction(() => {
    const bar = document.querySelector<HTMLProgressElement>('.status-bar .status-progress');
    return bar !== null && !bar.hidden && bar.value > 0.3 && bar.value < 0.9;
  });
  const before = await terminated();
  await page.evaluate((doc) => window.chaos!.setDocument(doc), deepDoc(m41.center, m41.scale, m41.maxiter));
  // the cancelled render's workers are terminated and fresh ones draw the light view
  await expect.poll(terminated).toBeGreaterThan(before);
  expect(await terminated()).toBeGreaterThanOrEqual(1);
  await waitRendered(page);
  await expect(page.locator('.status-bar [data-field="state"]')).toHaveText('done');
  await expect(precision).toHaveText(/double deltas/);
  expect(await page.evaluate(() => window.chaos!.getDocument().keyframes[0]!.render.scale)).toBe(m41.scale);
});
