import { expect, test, type BrowserContext, type Page } from '@playwright/test';
import { waitRendered } from './appHelpers.ts';
import { callRender, openRenderPage } from './renderPageClient.ts';

/**
 * `auto` picks the backend from what it measured on this device (`renderers/backendProbe.ts`): the result
 * and the status bar say which drew and why, the measurement is kept per device and taken again when the
 * device's names change, only the picked backend's renderer loads, and without an adapter auto draws
 * with WebGL2.
 */
const MEASURE_KEY = 'chaos:backend-measure';
const DOC = {
  settings: { width: 32, height: 24 },
  keyframes: [{ fractal: { type: 'julia', iterations: 50 } }],
};

interface Stored {
  key: string;
  measure: { software: true } | { software: false; webgl2Ms: number; webgpuMs?: number };
}

/** What auto says of a measurement: its pick, and WebGPU's time as a multiple of WebGL2's. */
const MEASURED =
  /^auto: ((webgpu, measured|webgl2, webgpu measured) \d+\.\d\d× webgl2|webgl2, software rasterizer)$/;

function scripts(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (request) => {
    if (/\.(js|ts)(\?|$)/.test(request.url())) urls.push(new URL(request.url()).pathname);
  });
  return urls;
}

const readStored = (page: Page) =>
  page.evaluate((key) => JSON.parse(localStorage.getItem(key) ?? 'null') as Stored | null, MEASURE_KEY);
const writeStored = (page: Page, value: Stored) =>
  page.evaluate(([key, v]) => localStorage.setItem(key, JSON.stringify(v)), [MEASURE_KEY, value] as const);

/** An auto render on a fresh render page of `context`: its backend, reason and the renderers it loaded. */
async function autoRender(context: BrowserContext) {
  const page = await context.newPage();
  const loaded = scripts(page);
  await openRenderPage(page);
  const out = await callRender(page, 'rgba', DOC, { backend: 'auto' });
  if (!out.ok) throw new Error(out.error);
  const renderers = loaded
    .filter((u) => /gpuRenderer|glRenderer/.test(u))
    .map((u) => (/gpuRenderer/.test(u) ? 'webgpu' : 'webgl2'));
  return { page, backend: out.backend, reason: out.backendReason, renderers: [...new Set(renderers)] };
}

test('auto draws with the backend it measured faster, says why, and loads only that renderer', async ({
  context,
}) => {
  test.setTimeout(180_000);
  const first = await autoRender(context);
  expect(first.reason).toMatch(MEASURED);
  expect(first.reason!.startsWith(`auto: ${first.backend},`)).toBe(true);
  expect(first.renderers).toEqual([first.backend]);
  const stored = await readStored(first.page);
  test.info().annotations.push({ type: 'measured here', description: JSON.stringify(stored!.measure) });
  const measure = stored!.measure;
  // a software rasterizer draws with WebGL2 whatever a probe would say: nothing is timed there
  expect(first.reason === 'auto: webgl2, software rasterizer').toBe(measure.software);
  if (!measure.software) {
    expect(measure.webgl2Ms).toBeGreaterThan(0);
    expect(measure.webgpuMs).toBeGreaterThan(0);
    expect(first.reason).toContain(`${(measure.webgpuMs! / measure.webgl2Ms).toFixed(2)}× webgl2`);
  } else expect(Object.keys(measure)).toEqual(['software']);

  // the kept measurement decides, both ways, without measuring again
  await writeStored(first.page, {
    key: stored!.key,
    measure: { webgl2Ms: 10, webgpuMs: 5, software: false },
  });
  const faster = await autoRender(context);
  expect([faster.backend, faster.reason]).toEqual(['webgpu', 'auto: webgpu, measured 0.50× webgl2']);
  expect(faster.renderers).toEqual(['webgpu']);
  await writeStored(first.page, {
    key: stored!.key,
    measure: { webgl2Ms: 5, webgpuMs: 10, software: false },
  });
  const slower = await autoRender(context);
  expect([slower.backend, slower.reason]).toEqual(['webgl2', 'auto: webgl2, webgpu measured 2.00× webgl2']);
  expect(slower.renderers).toEqual(['webgl2']);
  await writeStored(first.page, { key: stored!.key, measure: { software: true } });
  const software = await autoRender(context);
  expect([software.backend, software.reason]).toEqual(['webgl2', 'auto: webgl2, software rasterizer']);

  // another device's measurement is not this one's: measured again, and kept under this device's names
  await writeStored(first.page, {
    key: 'another GPU | another adapter',
    measure: { webgl2Ms: 10, webgpuMs: 1, software: false },
  });
  const again = await autoRender(context);
  expect(again.reason).not.toBe('auto: webgpu, measured 0.10× webgl2');
  expect((await readStored(again.page))?.key).toBe(stored!.key);
});

test('without WebGPU in the browser auto draws with WebGL2 and says so', async ({ page }) => {
  await page.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined });
  });
  const loaded = scripts(page);
  await openRenderPage(page);
  const out = await callRender(page, 'rgba', DOC, { backend: 'auto' });
  expect(out.ok && [out.backend, out.backendReason]).toEqual(['webgl2', 'auto: webgl2, no WebGPU adapter']);
  expect(loaded.filter((u) => /gpuRenderer/.test(u))).toEqual([]);
});

test('the status bar says why auto drew with its backend, and the view follows the measurement', async ({
  page,
  context,
}) => {
  test.setTimeout(180_000);
  const backend = page.locator('.status-bar [data-field="backend"]');
  const reason = (on: Page) => on.locator('.status-bar [data-field="backend"]').getAttribute('title');
  await page.goto('/');
  await waitRendered(page);
  // measured once the view is idle
  await expect.poll(() => reason(page), { timeout: 60_000 }).toMatch(MEASURED);
  const stored = await readStored(page);
  await writeStored(page, { key: stored!.key, measure: { webgl2Ms: 10, webgpuMs: 4, software: false } });
  // the next page draws its first frame with the kept choice: WebGL2's renderer never loads
  const next = await context.newPage();
  const loaded = scripts(next);
  await next.goto('/');
  await waitRendered(next);
  await expect(next.locator('.status-bar [data-field="backend"]')).toHaveText('backend: webgpu');
  expect(await reason(next)).toBe('auto: webgpu, measured 0.40× webgl2');
  expect(loaded.filter((u) => /glRenderer|three/.test(u))).toEqual([]);
  // a forced backend has no reason to tell
  await page.evaluate(() => {
    const doc = window.chaos!.getDocument();
    window.chaos!.setDocument({ ...doc, settings: { ...doc.settings, backend: 'webgl2' } });
  });
  await waitRendered(page);
  await expect(backend).toHaveText('backend: webgl2');
  expect(await reason(page)).toBeNull();
});
