import { expect, test, type Page } from '@playwright/test';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { df64MirrorAgreement, formulaCase, formulaCaseDocument } from '../tests/support/formulaCases.ts';
import { canvasPixels, differingFraction, distinctColors, waitRendered } from './appHelpers.ts';
import { callRender, caseDocument, float32s, openRenderPage, referenceCase } from './renderPageClient.ts';

/**
 * df64 on WebGPU in headless Chromium's software adapter (SwiftShader): WGSL gives no `precise`, so the
 * renderer draws df64 only where the adapter passed its own df64 self-test (`renderers/webgpu/df64SelfTest.ts`).
 * The first test reports the verdict this adapter gives; the pixels are compared with WebGL2's df64 and with
 * the reference where it passed, the refusal is checked where it failed, and a failing verdict kept under this
 * adapter's name (what a page finds after the test failed on it) checks the refusal and `auto` either way.
 */
const DF64_KEY = 'chaos:webgpu-df64';
const MEASURE_KEY = 'chaos:backend-measure';

interface StoredCheck {
  key: string;
  check: { passed: true } | { passed: false; failed: string; detail: string };
}

const readCheck = (page: Page) =>
  page.evaluate((key) => JSON.parse(localStorage.getItem(key) ?? 'null') as StoredCheck | null, DF64_KEY);

/** A df64 view of `width`×`height` (forced precision df64, the backend given at the call). */
function df64Doc(
  fractal: Record<string, unknown>,
  render: Record<string, unknown>,
  width = 160,
  height = 90,
) {
  return {
    settings: { width, height },
    keyframes: [
      {
        fractal,
        shader: { type: 'smooth' },
        render: { method: 'complexPlot', precision: 'df64', ...render },
      },
    ],
  };
}

/** The seahorse valley at 1e-10: float32 resolves nothing there, df64 about 1e-4 of a pixel. */
const MANDELBROT_1E10 = df64Doc(
  { type: 'mandelbrot', iterations: 4000 },
  { center: ['-0.7436438870371587', '0.131825904205312'], scale: '1e-10' },
);
/** A Julia set's boundary at 1e-7 (points of |z| ≈ 0.37, pixels 1e-9 apart). */
const JULIA_1E7 = df64Doc(
  { type: 'julia', c: [-0.8, 0.156], iterations: 3000 },
  { center: ['-0.288', '-0.2353333333333333'], scale: '1e-7' },
);
const FLOAT32 = {
  settings: { width: 48, height: 32 },
  keyframes: [{ fractal: { type: 'julia', iterations: 100 } }],
};

function scripts(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (request) => {
    if (/\.(js|ts)(\?|$)/.test(request.url())) urls.push(new URL(request.url()).pathname);
  });
  return urls;
}

/** The adapter's verdict, run by a forced-webgpu df64 render on a fresh page of the test's context. */
async function verdict(page: Page): Promise<StoredCheck> {
  await openRenderPage(page);
  await callRender(
    page,
    'channels',
    df64Doc({ type: 'mandelbrot', iterations: 50 }, { scale: '1e-9' }, 8, 4),
    {
      backend: 'webgpu',
    },
  );
  const stored = await readCheck(page);
  if (!stored) throw new Error('no df64 self-test verdict was kept');
  return stored;
}

test('the df64 self-test runs at the first df64 view WebGPU is asked for, never for a float32 frame', async ({
  page,
}) => {
  const loaded = scripts(page);
  await openRenderPage(page);
  const f32 = await callRender(page, 'channels', FLOAT32, { backend: 'webgpu' });
  expect(f32.ok && [f32.backend, f32.precision]).toEqual(['webgpu', 'f32']);
  expect(await readCheck(page)).toBeNull();
  expect(loaded.filter((u) => /df64SelfTest/.test(u))).toEqual([]);

  const out = await callRender(page, 'channels', MANDELBROT_1E10, { backend: 'webgpu', width: 8, height: 4 });
  const stored = await readCheck(page);
  expect(loaded.some((u) => /df64SelfTest/.test(u))).toBe(true);
  expect(stored).not.toBeNull();
  test.info().annotations.push({ type: 'df64 self-test here', description: JSON.stringify(stored) });
  console.log(`df64 self-test on ${stored!.key}: ${JSON.stringify(stored!.check)}`);
  if (stored!.check.passed) expect(out.ok && [out.backend, out.precision]).toEqual(['webgpu', 'df64']);
  else
    expect(out).toEqual({
      ok: false,
      error: expect.stringContaining(
        `webgpu failed its df64 self-test on this adapter: ${stored!.check.failed}`,
      ),
    });
  // auto on this device: its measurement decides first (a software rasterizer keeps WebGL2), and never
  // WebGPU for df64 where the test failed
  const auto = await callRender(page, 'channels', MANDELBROT_1E10, { backend: 'auto', width: 8, height: 4 });
  if (!auto.ok) throw new Error(auto.error);
  expect(auto.backendReason).toMatch(/^auto: /);
  if (!stored!.check.passed) expect(auto.backend).toBe('webgl2');
  test.info().annotations.push({ type: 'auto here', description: `${auto.backend}: ${auto.backendReason}` });
});

test('where the adapter passed: df64 counts on WebGPU equal WebGL2’s, Mandelbrot at 1e-10 and a Julia view', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const { check } = await verdict(page);
  for (const [name, doc] of [
    ['mandelbrot 1e-10', MANDELBROT_1E10],
    ['julia 1e-7', JULIA_1E7],
  ] as const) {
    const gpu = await callRender(page, 'raw', doc, { backend: 'webgpu' });
    if (!check.passed) {
      // the other path: refused, naming the operation, never drawn with float32 or WebGL2 quietly
      expect(gpu.ok).toBe(false);
      expect(!gpu.ok && gpu.error).toContain(`${check.failed} was not exact`);
      continue;
    }
    const gl = await callRender(page, 'raw', doc, { backend: 'webgl2' });
    if (!gpu.ok || !gl.ok) throw new Error(gpu.ok ? (gl.ok ? '' : gl.error) : gpu.error);
    expect([gpu.backend, gpu.precision, gl.backend, gl.precision]).toEqual([
      'webgpu',
      'df64',
      'webgl2',
      'df64',
    ]);
    expect(gpu.notices).toEqual([]);
    // the raw export: [count, class] per pixel
    const a = float32s(gpu.base64);
    const b = float32s(gl.base64);
    expect(a.length).toBe(160 * 90 * 2);
    expect(b.length).toBe(a.length);
    let same = 0;
    const counts = new Set<number>();
    for (let k = 0; k < a.length; k += 2) {
      if (a[k] === b[k]) same++;
      counts.add(a[k]!);
    }
    const share = same / (a.length / 2);
    console.log(
      `df64 ${name}: ${(share * 100).toFixed(2)} % of counts equal, ${counts.size} distinct; ` +
        `webgpu ${gpu.renderMs.toFixed(0)} ms, webgl2 ${gl.renderMs.toFixed(0)} ms`,
    );
    // a view float32 resolves would not test df64: here hundreds of counts, each band a few pixels wide
    expect(counts.size).toBeGreaterThan(100);
    expect(share).toBeGreaterThanOrEqual(0.999);
  }
});

/** The reference cases in df64's range (a pixel spans many df64 steps there). */
const DF64_REFERENCE_CASES = ['pub-full', 'pub-julia', 'pub-seahorse-1e-5'] as const;

test('where the adapter passed: WebGPU df64 meets the reference as WebGL2 df64 does', async ({ page }) => {
  test.setTimeout(300_000);
  const { check } = await verdict(page);
  for (const id of DF64_REFERENCE_CASES) {
    const c = referenceCase(id);
    const out = await callRender(page, 'raw', caseDocument(c), { precision: 'df64', backend: 'webgpu' });
    if (!check.passed) {
      expect(!out.ok && out.error).toContain(`${check.failed} was not exact`);
      continue;
    }
    if (!out.ok) throw new Error(out.error);
    expect([out.backend, out.precision]).toEqual(['webgpu', 'df64']);
    expect(out.notices).toEqual([]);
    const raw = float32s(out.base64);
    expect(raw.length).toBe(c.width * c.height * 2);
    expect(raw.some(Number.isNaN)).toBe(false);
    const { stable, exact, flips } = compareCounts(c.samples, (s) => raw[(s.j * c.width + s.i) * 2]!);
    console.log(
      `WebGPU df64 ${id}: ${(exact * 100).toFixed(1)} % of ${stable} stable samples exact, ${flips} flips, ${out.renderMs.toFixed(0)} ms`,
    );
    // the WebGL2 df64 threshold (df64.spec.ts)
    expect(stable).toBeGreaterThan(0);
    expect(exact).toBeGreaterThanOrEqual(0.99);
  }
});

test('where the adapter passed: a formula’s generated df64 program draws on WebGPU, to the MPFR ground truth and the CPU mirror', async ({
  page,
}) => {
  test.setTimeout(300_000);
  const { check } = await verdict(page);
  // Tricorn and the Mandelbrot–Burning Ship hybrid where df64 resolves the view
  for (const id of ['tricorn-1e-4', 'hybrid-full']) {
    const c = formulaCase(id);
    const out = await callRender(page, 'raw', formulaCaseDocument(c, 'df64'), { backend: 'webgpu' });
    if (!check.passed) {
      expect(!out.ok && out.error).toContain(`${check.failed} was not exact`);
      continue;
    }
    if (!out.ok) throw new Error(out.error);
    expect([out.backend, out.precision, out.notices]).toEqual(['webgpu', 'df64', []]);
    const raw = float32s(out.base64);
    const stats = compareCounts(c.samples, (s) => raw[(s.j * c.width + s.i) * 2]!);
    console.log(
      `WebGPU df64 ${id}: ${(stats.exact * 100).toFixed(1)} % of ${stats.stable} stable samples exact, ${stats.flips} flips, ${out.renderMs.toFixed(0)} ms`,
    );
    expect(stats.flips, id).toBe(0);
    expect(stats.exact, id).toBeGreaterThanOrEqual(0.95);
    expect(stats.within1, id).toBeGreaterThanOrEqual(0.99);
  }
  if (!check.passed) return;
  // a dividing map on the dynamical plane (df64Div, the fixed c as a df64 uniform) against the CPU mirror
  const [width, height] = [48, 27];
  const view = { center: ['-0.288', '-0.2353'], scale: '1e-1' } as const;
  const formula = '(z^2 + c) / (1 + 0.01*re(z))';
  const fixed = [-0.8, 0.156] as const;
  const fractal = { type: 'formula', formula, plane: 'dynamical', c: fixed, iterations: 400 };
  const out = await callRender(page, 'raw', df64Doc(fractal, view, width, height), { backend: 'webgpu' });
  if (!out.ok) throw new Error(out.error);
  expect([out.backend, out.precision]).toEqual(['webgpu', 'df64']);
  const raw = float32s(out.base64);
  const { same, distinct } = df64MirrorAgreement(
    { formula, plane: 'dynamical', ...view, c: fixed, maxiter: 400 },
    width,
    height,
    (i, j) => raw[(j * width + i) * 2]!,
  );
  expect(distinct).toBeGreaterThan(100);
  // exact but for a last-bit tie or two, as on WebGL2 (formulaDf64.spec.ts)
  expect(same / (width * height)).toBeGreaterThanOrEqual(0.995);
});

test('where the adapter passed: twoSum(0.25, 1e-9) keeps its low part in a WebGPU render', async ({
  page,
}) => {
  const { check } = await verdict(page);
  // 2×1 pixels of a view 2e-9 high: the right pixel's point is twoSum(0.25, 1e-9), which float32 rounds to
  // 0.25, where the orbit never escapes; c = 1/4 + ε escapes after about π/√ε iterations
  const cusp = df64Doc(
    { type: 'mandelbrot', iterations: 200000 },
    { center: ['0.25', '0'], scale: '2e-9' },
    2,
    1,
  );
  const gpu = await callRender(page, 'channels', cusp, { backend: 'webgpu' });
  if (!check.passed) {
    expect(!gpu.ok && gpu.error).toContain(`${check.failed} was not exact`);
    return;
  }
  const gl = await callRender(page, 'channels', cusp, { backend: 'webgl2' });
  if (!gpu.ok || !gl.ok) throw new Error(gpu.ok ? (gl.ok ? '' : gl.error) : gpu.error);
  const [a, b] = [float32s(gpu.base64), float32s(gl.base64)];
  expect(a[0]).toBe(-1);
  const count = a[4]!;
  expect(count).toBeGreaterThan(0);
  expect(count).toBe(b[4]);
  const lowPart = (Math.PI / count) ** 2;
  expect(lowPart).toBeGreaterThan(0.99e-9);
  expect(lowPart).toBeLessThan(1.01e-9);
});

test('an adapter that failed the df64 self-test: a forced webgpu is refused naming the operation, auto keeps WebGL2', async ({
  context,
}) => {
  test.setTimeout(180_000);
  const first = await context.newPage();
  const real = await verdict(first);
  // what a page of this adapter finds once the test failed on it: the verdict kept under its name
  const failed: StoredCheck = {
    key: real.key,
    check: { passed: false, failed: 'twoProd', detail: 'case 2: got (1, 0), exact (1, 2.5e-8)' },
  };
  await first.evaluate(([k, v]) => localStorage.setItem(k, JSON.stringify(v)), [DF64_KEY, failed] as const);
  const page = await context.newPage();
  await openRenderPage(page);
  const forced = await callRender(page, 'raw', MANDELBROT_1E10, { backend: 'webgpu' });
  expect(forced).toEqual({
    ok: false,
    error:
      'settings.backend: webgpu failed its df64 self-test on this adapter: twoProd was not exact (case 2: got ' +
      '(1, 0), exact (1, 2.5e-8)), so its compiler does not keep float-float arithmetic; use backend webgl2 or ' +
      'auto, or precision f32 or perturbation',
  });
  // the verdict is about df64 programs: a float32 view still draws on the same adapter
  const f32 = await callRender(page, 'channels', FLOAT32, { backend: 'webgpu' });
  expect(f32.ok && f32.backend).toBe('webgpu');

  // auto on a device whose measurement prefers WebGPU: WebGL2 draws the df64 view, and says why
  const autoPage = async () => {
    const p = await context.newPage();
    await openRenderPage(p);
    // the measurement is taken at the first auto request and kept under this device's names
    await callRender(p, 'channels', FLOAT32, { backend: 'auto' });
    const key = await p.evaluate(
      (k) => (JSON.parse(localStorage.getItem(k) ?? 'null') as { key: string } | null)?.key,
      MEASURE_KEY,
    );
    expect(typeof key).toBe('string');
    const faster = { key, measure: { software: false, webgl2Ms: 10, webgpuMs: 5 } };
    await p.evaluate(([k, v]) => localStorage.setItem(k, JSON.stringify(v)), [MEASURE_KEY, faster] as const);
    const fresh = await context.newPage();
    await openRenderPage(fresh);
    return fresh;
  };
  const preferred = await autoPage();
  const auto = await callRender(preferred, 'raw', MANDELBROT_1E10, { backend: 'auto', width: 16, height: 9 });
  expect(auto.ok && [auto.backend, auto.backendReason, auto.precision]).toEqual([
    'webgl2',
    'auto: webgl2, webgpu failed its df64 self-test (twoProd)',
    'df64',
  ]);
  // the same measurement gives WebGPU the float32 view
  const autoF32 = await callRender(preferred, 'channels', FLOAT32, { backend: 'auto' });
  expect(autoF32.ok && [autoF32.backend, autoF32.backendReason]).toEqual([
    'webgpu',
    'auto: webgpu, measured 0.50× webgl2',
  ]);
  if (real.check.passed) {
    // and with this adapter's own verdict kept, auto gives WebGPU the df64 view too
    await preferred.evaluate(([k, v]) => localStorage.setItem(k, JSON.stringify(v)), [
      DF64_KEY,
      real,
    ] as const);
    const again = await context.newPage();
    await openRenderPage(again);
    const passed = await callRender(again, 'raw', MANDELBROT_1E10, { backend: 'auto', width: 16, height: 9 });
    expect(passed.ok && [passed.backend, passed.backendReason]).toEqual([
      'webgpu',
      'auto: webgpu, measured 0.50× webgl2, df64 self-test passed',
    ]);
  }
});

test('the view draws a df64 document with WebGPU where the adapter passed, and shows the refusal where it failed', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const docOf = (backend: string) => ({
    settings: { backend },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 3000 },
        shader: { type: 'smooth' },
        render: {
          method: 'complexPlot',
          precision: 'df64',
          center: ['-0.7436438870371587', '0.131825904205312'],
          scale: '1e-8',
        },
      },
    ],
  });
  const backend = page.locator('.status-bar [data-field="backend"]');
  const state = page.locator('.status-bar [data-field="state"]');
  // SwiftShader runs df64 on the CPU: a small view
  await page.setViewportSize({ width: 360, height: 240 });
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgl2'));
  await waitRendered(page);
  const gl = await canvasPixels(page);
  expect(distinctColors(gl)).toBeGreaterThan(50);
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgpu'));
  const stored = await page.waitForFunction((k) => localStorage.getItem(k), DF64_KEY);
  const real = JSON.parse((await stored.jsonValue())!) as StoredCheck;
  if (real.check.passed) {
    await waitRendered(page);
    await expect(backend).toHaveText('backend: webgpu');
    await expect(state).toHaveText('done');
    const gpu = await canvasPixels(page);
    expect(distinctColors(gpu)).toBeGreaterThan(50);
    expect(differingFraction(gl, gpu, 2)).toBeLessThan(0.001);
  }
  // a page of an adapter that failed: the status bar says which operation, and the way out
  const failed: StoredCheck = {
    key: real.key,
    check: {
      passed: false,
      failed: 'twoSum',
      detail: 'case 1: got (0.333333343, 0), exact (0.333333343, 1e-9)',
    },
  };
  await page.evaluate(([k, v]) => localStorage.setItem(k, JSON.stringify(v)), [DF64_KEY, failed] as const);
  await page.reload();
  // the page may reopen the autosaved document, which is this one: the refusal is its first frame
  await page.waitForFunction(() => window.chaos !== undefined);
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgpu'));
  await expect(state).toHaveText('error');
  await expect(page.locator('.status-bar [data-field="notices"]')).toContainText(
    'The render failed: settings.backend: webgpu failed its df64 self-test on this adapter: twoSum was not exact',
  );
});
