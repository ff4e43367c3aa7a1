import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { expect, test, type Page } from '@playwright/test';
import { parseDocument } from '../src/document/document.ts';
import type { DistanceFractalPlugin } from '../src/plugins/types.ts';
import { colorings, fractals } from '../src/registry/registry.ts';
import {
  cameraBasis,
  march,
  marchSettings,
  primaryRay,
  RAY_MISS,
  rayMarchSchema,
} from '../src/renderMethods/rayMarch.ts';
import {
  caseDocument,
  callRender,
  float32s,
  openRenderPage,
  referenceCase,
  SEAHORSE,
} from './renderPageClient.ts';
import { canvasPixels, differingFraction, distinctColors, openPanel, waitRendered } from './appHelpers.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';

/**
 * The WebGPU backend in headless Chromium's software adapter (SwiftShader, `--enable-unsafe-webgpu`): the
 * same pixels as WebGL2 for every escape fractal × coloring, the reference cases, which backend drew,
 * modules loaded only for their backend, a device destroyed mid-render, a module the device rejects, and
 * a browser without an adapter. Images stay small: SwiftShader runs on the CPU.
 */
const ROOT = resolve(import.meta.dirname, '..');
const WIDTH = 96;
const HEIGHT = 64;
const ITERATIONS = 200;

/** Two views per scene: each fractal's own default, and a closer one off center. */
const VIEWS = [{}, { center: ['-0.1', '0.62'], scale: '0.4', rotation: 0.3 }] as const;

interface Combination {
  readonly name: string;
  readonly doc: unknown;
}

const combinations: Combination[] = [];
for (const fractal of fractals.all().filter((f) => f.kind === 'escape'))
  for (const coloring of colorings.all().filter((c) => c.appliesTo.includes('escape') && c.shader))
    VIEWS.forEach((view, k) => {
      const doc = {
        settings: { width: WIDTH, height: HEIGHT },
        keyframes: [
          {
            fractal: { type: fractal.id, iterations: ITERATIONS },
            shader: { type: coloring.id },
            render: { method: 'complexPlot', precision: 'f32', ...view },
          },
        ],
      };
      if (parseDocument(doc).ok)
        combinations.push({ name: `${fractal.id} × ${coloring.id}, view ${k}`, doc });
    });

/**
 * Wraps `requestDevice` before the app loads, so a test can count devices and their submits (`__submits`),
 * destroy one after its n-th submit from now (`__destroyAfter`), count the submits to a device once
 * it was destroyed (`__lostSubmits`), break the next shader modules (`__breakShaders`) or offer no adapter
 * (`__noAdapter`). Only the test's page carries it; the app has no hook.
 */
function instrument(page: Page, opts: { noAdapter?: boolean } = {}) {
  return page.addInitScript((noAdapter: boolean) => {
    type Hooks = {
      __devices: unknown[];
      __destroyAfter?: number;
      __breakShaders?: boolean;
      __submits: number;
      __lostSubmits: number;
    };
    const w = window as unknown as Hooks;
    w.__devices = [];
    w.__submits = 0;
    w.__lostSubmits = 0;
    const gpu = (navigator as unknown as { gpu?: { requestAdapter: (...a: unknown[]) => Promise<unknown> } })
      .gpu;
    if (!gpu) return;
    const requestAdapter = gpu.requestAdapter.bind(gpu);
    gpu.requestAdapter = async (...args: unknown[]) => {
      if (noAdapter) return null;
      const adapter = (await requestAdapter(...args)) as {
        requestDevice: (...a: unknown[]) => Promise<unknown>;
      };
      const requestDevice = adapter.requestDevice.bind(adapter);
      adapter.requestDevice = async (...a: unknown[]) => {
        const device = (await requestDevice(...a)) as {
          queue: { submit: (b: unknown) => void };
          createShaderModule: (d: { code: string }) => unknown;
          destroy: () => void;
        };
        w.__devices.push(device);
        const submit = device.queue.submit.bind(device.queue);
        let submits = 0;
        let armed = 0;
        let destroyed = false;
        w.__submits = 0;
        device.queue.submit = (buffers: unknown) => {
          if (destroyed) w.__lostSubmits++;
          submit(buffers);
          w.__submits = ++submits;
          if (w.__destroyAfter !== undefined && ++armed === w.__destroyAfter) {
            w.__destroyAfter = undefined;
            destroyed = true;
            device.destroy();
          }
        };
        const createShaderModule = device.createShaderModule.bind(device);
        device.createShaderModule = (d: { code: string }) =>
          createShaderModule(
            w.__breakShaders && d.code.includes('fragmentMain')
              ? { code: `${d.code}\nfn broken() -> f32 { return undeclaredName; }\n` }
              : d,
          );
        return device;
      };
      return adapter;
    };
  }, opts.noAdapter ?? false);
}

function scripts(page: Page): string[] {
  const urls: string[] = [];
  page.on('request', (request) => {
    if (/\.(js|ts)(\?|$)/.test(request.url())) urls.push(new URL(request.url()).pathname);
  });
  return urls;
}

async function channels(page: Page, doc: unknown, backend: string) {
  const out = await callRender(page, 'channels', doc, { backend });
  if (!out.ok) throw new Error(out.error);
  expect(out.backend).toBe(backend);
  return float32s(out.base64);
}

async function rgba(page: Page, doc: unknown, backend: string) {
  const out = await callRender(page, 'rgba', doc, { backend });
  if (!out.ok) throw new Error(out.error);
  expect(out.backend).toBe(backend);
  return new Uint8Array(Buffer.from(out.base64, 'base64'));
}

test.describe('WebGPU against WebGL2, every escape fractal × coloring at two views', () => {
  let page: Page;
  test.beforeAll(async ({ browser }) => {
    page = await browser.newPage();
    await openRenderPage(page);
  });
  test.afterAll(async () => page.close());

  test('the list covers every escape fractal and coloring', () => {
    const escapeFractals = fractals.all().filter((f) => f.kind === 'escape').length;
    expect(combinations.length).toBeGreaterThanOrEqual(escapeFractals * 8 * VIEWS.length);
  });

  for (const { name, doc } of combinations) {
    test(name, async () => {
      const gpu = await channels(page, doc, 'webgpu');
      const gl = await channels(page, doc, 'webgl2');
      const pixels = WIDTH * HEIGHT;
      let sameCount = 0;
      for (let p = 0; p < pixels; p++)
        if (gpu[4 * p] === gl[4 * p] && gpu[4 * p + 1] === gl[4 * p + 1]) sameCount++;
      expect(sameCount / pixels, 'share of pixels with equal count and class').toBeGreaterThanOrEqual(0.999);
      // not a trivial picture: several distinct counts
      expect(new Set(gl.filter((_, k) => k % 4 === 0)).size).toBeGreaterThan(3);

      const a = await rgba(page, doc, 'webgpu');
      const b = await rgba(page, doc, 'webgl2');
      let close = 0;
      let worst = 0;
      for (let p = 0; p < pixels; p++) {
        let d = 0;
        for (let c = 0; c < 4; c++) d = Math.max(d, Math.abs(a[4 * p + c]! - b[4 * p + c]!));
        if (d <= 2) close++;
        worst = Math.max(worst, d);
      }
      test.info().annotations.push({ type: 'largest color difference (of 255)', description: String(worst) });
      expect(close / pixels, 'share of pixels within 2/255').toBeGreaterThanOrEqual(0.999);
    });
  }
});

test.describe('WebGPU on its own', () => {
  // forced perturbation: the GPU delta path (compute passes), not the CPU's double deltas that auto picks here.
  // The 1e-14 cusp case (100000 iterations) takes minutes of software GPU per backend; CHAOS_E2E_LONG=1 adds it.
  const deepCases = process.env.CHAOS_E2E_LONG ? ['pub-cusp-1e-14', 'pub-m41-1e-50'] : ['pub-m41-1e-50'];
  for (const id of deepCases) {
    test(`${id} in GPU perturbation matches the reference as WebGL2 does, and WebGL2's counts`, async ({
      page,
      browser,
    }) => {
      await openRenderPage(page);
      const c = referenceCase(id);
      test.setTimeout(600_000);
      const render = async (backend: 'webgpu' | 'webgl2', on = page) => {
        const out = await callRender(on, 'channels', caseDocument(c), {
          backend,
          precision: 'perturbation',
        });
        if (!out.ok) throw new Error(out.error);
        expect([out.backend, out.precision]).toEqual([backend, 'perturbation']);
        return out;
      };
      const gpu = await render('webgpu');
      // the passes carry the state across dispatches; nothing goes to the CPU at these views
      expect(gpu.tiles).toBeGreaterThan(1);
      expect(gpu.corrected).toBe(0);
      expect(gpu.deep!.blaLevels).toBeGreaterThan(0);
      expect(gpu.deep!.backwardMax).toBeLessThan(1 / 64);
      const ch = float32s(gpu.base64);
      const m = compareCounts(c.samples, (s) => ch[(s.j * c.width + s.i) * 4]!);
      expect(m.stable).toBeGreaterThan(190);
      expect(m.flips).toBe(0);
      expect(m.exact).toBeGreaterThanOrEqual(0.95);
      expect(m.within1).toBeGreaterThanOrEqual(0.99);

      // on a page of its own: nothing of this page's frames (orbit, tables, channels) is reused
      const other = await browser.newPage();
      await openRenderPage(other);
      const glOut = await render('webgl2', other);
      await other.close();
      expect(glOut.deep!.iterateMs).toBeGreaterThan(0);
      expect(gpu.deep!.iterateMs).toBeGreaterThan(0);
      const gl = float32s(glOut.base64);
      let equal = 0;
      for (let p = 0; p < ch.length; p += 4) if (ch[p] === gl[p]) equal++;
      test.info().annotations.push({
        type: 'counts equal to WebGL2',
        description: `${equal} of ${ch.length / 4}`,
      });
      expect(equal / (ch.length / 4)).toBeGreaterThanOrEqual(0.999);
    });
  }

  for (const id of ['pub-full', 'pub-julia']) {
    test(`${id} matches the stable reference samples in float32, as WebGL2 does`, async ({ page }) => {
      await openRenderPage(page);
      const c = referenceCase(id);
      const out = await callRender(page, 'channels', caseDocument(c), {
        backend: 'webgpu',
        precision: 'f32',
      });
      if (!out.ok) throw new Error(out.error);
      expect([out.backend, out.precision]).toEqual(['webgpu', 'f32']);
      const ch = float32s(out.base64);
      const m = compareCounts(c.samples, (s) => ch[(s.j * c.width + s.i) * 4]!);
      expect(m.stable).toBeGreaterThan(100);
      expect(m.exact).toBeGreaterThanOrEqual(0.995);
    });
  }

  test('each backend loads only its own modules', async ({ page, browser }) => {
    const loaded = scripts(page);
    await openRenderPage(page);
    const doc = {
      settings: { width: 32, height: 24 },
      keyframes: [{ fractal: { type: 'julia', iterations: 50 } }],
    };
    await channels(page, doc, 'webgpu');
    expect(loaded.some((u) => /gpuRenderer/.test(u))).toBe(true);
    expect(loaded.filter((u) => /glRenderer|three/.test(u))).toEqual([]);

    const other = await browser.newPage();
    const loadedGl = scripts(other);
    await openRenderPage(other);
    const auto = await callRender(other, 'channels', doc, { backend: 'auto' });
    expect(auto.ok && auto.backend).toBe('webgl2');
    expect(loadedGl.some((u) => /glRenderer/.test(u))).toBe(true);
    expect(loadedGl.filter((u) => /gpuRenderer/.test(u))).toEqual([]);
    await other.close();
  });

  test('a device destroyed mid-render: the tile is drawn again on a new device, and so is the next frame', async ({
    page,
  }) => {
    await instrument(page);
    await openRenderPage(page);
    // many tiles on a software adapter's budget, however fast the pace the first render learned: the device
    // is destroyed after the hit render's second submit
    const doc = {
      settings: { width: 512, height: 320 },
      keyframes: [{ fractal: { type: 'mandelbrot', iterations: 4000, interiorCheck: false } }],
    };
    const clean = await callRender(page, 'channels', doc, { backend: 'webgpu' });
    if (!clean.ok) throw new Error(clean.error);
    expect(clean.tiles).toBeGreaterThan(2);
    await page.evaluate(() => {
      (window as unknown as { __destroyAfter?: number }).__destroyAfter = 2;
    });
    const hit = await callRender(page, 'channels', doc, { backend: 'webgpu' });
    if (!hit.ok) throw new Error(hit.error);
    const devices = () =>
      page.evaluate(() => (window as unknown as { __devices: unknown[] }).__devices.length);
    expect(await devices()).toBe(2);
    expect(hit.base64 === clean.base64, 'the render that lost its device equals the clean one').toBe(true);
    const next = await callRender(page, 'channels', doc, { backend: 'webgpu' });
    expect(next.ok && next.base64 === clean.base64, 'the next frame').toBe(true);
    expect(await devices()).toBe(2);
  });

  test('a device destroyed mid-way through a deep render: the frame is computed again on a new device, nothing goes to the lost one', async ({
    page,
  }) => {
    test.setTimeout(300_000);
    await instrument(page);
    await openRenderPage(page);
    // forced perturbation: the float32 delta passes run as compute passes on the device, a pass per submit
    const view = (rotation: number) => ({
      settings: { width: 128, height: 80 },
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: 3000 },
          render: {
            method: 'complexPlot',
            center: [...SEAHORSE],
            scale: '1e-11',
            rotation,
            precision: 'perturbation',
          },
          shader: { type: 'smooth' },
        },
      ],
    });
    const hooks = () =>
      page.evaluate(() => {
        const w = window as unknown as { __devices: unknown[]; __submits: number; __lostSubmits: number };
        return { devices: w.__devices.length, submits: w.__submits, lostSubmits: w.__lostSubmits };
      });
    const render = async (method: 'channels' | 'rgba', rotation = 0) => {
      const out = await callRender(page, method, view(rotation), { backend: 'webgpu' });
      if (!out.ok) throw new Error(out.error);
      expect([out.backend, out.precision]).toEqual(['webgpu', 'perturbation']);
      return out;
    };
    const clean = await render('channels');
    const cleanRgba = await render('rgba');
    const before = await hooks();
    expect(before.devices).toBe(1);
    // another view between: the pipeline keeps the last frame's channels, and the next one must be iterated
    await render('channels', 0.5);
    const passes = (await hooks()).submits - before.submits;
    expect(passes, 'submits of one deep frame').toBeGreaterThan(4);
    // after its second submit: the pace sizes the passes by the machine's speed, so how many a frame takes
    // varies from run to run, but never fewer than a few
    await page.evaluate(() => {
      (window as unknown as { __destroyAfter?: number }).__destroyAfter = 2;
    });
    const hit = await render('channels');
    const after = await hooks();
    expect(after.devices).toBe(2);
    expect(after.lostSubmits, 'submits to the destroyed device').toBe(0);
    expect(hit.deep!.iterateMs, 'the frame was iterated again').toBeGreaterThan(0);
    expect(hit.base64 === clean.base64, 'the deep render that lost its device equals the clean one').toBe(
      true,
    );
    const next = await render('rgba');
    expect(next.base64 === cleanRgba.base64, 'the next frame, colored on the new device').toBe(true);
    expect(await hooks()).toMatchObject({ devices: 2, lostSubmits: 0 });
  });

  test('a module the device rejects is a clear message (its log goes to the console), and the next frame draws', async ({
    page,
  }) => {
    await instrument(page);
    await openRenderPage(page);
    const doc = {
      settings: { width: 32, height: 24 },
      keyframes: [{ fractal: { type: 'julia', iterations: 50 } }],
    };
    await page.evaluate(() => {
      (window as unknown as { __breakShaders?: boolean }).__breakShaders = true;
    });
    const broken = await callRender(page, 'rgba', doc, { backend: 'webgpu' });
    expect(broken.ok).toBe(false);
    expect(!broken.ok && broken.error).toMatch(/GPU rejected the scene's WebGPU program/);
    expect(!broken.ok && broken.error).not.toMatch(/undeclaredName/);
    await page.evaluate(() => {
      (window as unknown as { __breakShaders?: boolean }).__breakShaders = false;
    });
    const fixed = await callRender(page, 'rgba', doc, { backend: 'webgpu' });
    expect(fixed.ok).toBe(true);
  });

  test('without an adapter a forced webgpu fails with a message and auto draws with WebGL2', async ({
    page,
  }) => {
    await instrument(page, { noAdapter: true });
    await openRenderPage(page);
    const doc = {
      settings: { width: 32, height: 24 },
      keyframes: [{ fractal: { type: 'julia', iterations: 50 } }],
    };
    const forced = await callRender(page, 'rgba', doc, { backend: 'webgpu' });
    expect(forced.ok).toBe(false);
    expect(!forced.ok && forced.error).toMatch(
      /this browser offers no WebGPU adapter.*Choose the backend auto/,
    );
    const auto = await callRender(page, 'rgba', doc, { backend: 'auto' });
    expect(auto.ok && [auto.backend, auto.backendReason]).toEqual([
      'webgl2',
      'auto: webgl2, no WebGPU adapter',
    ]);
  });
});

test('the Render tab’s backend control switches the view to WebGPU and back; the status bar says which drew', async ({
  page,
}) => {
  await page.goto('/');
  await waitRendered(page);
  const backend = page.locator('.status-bar [data-field="backend"]');
  await expect(backend).toHaveText('backend: webgl2');
  const gl = await canvasPixels(page);
  await openPanel(page);
  await page.locator('[data-tab="render"]').click();
  await page.locator('#settings-backend').selectOption('webgpu');
  await expect.poll(() => page.evaluate(() => window.chaos!.getDocument().settings.backend)).toBe('webgpu');
  await waitRendered(page);
  await expect(backend).toHaveText('backend: webgpu');
  const gpu = await canvasPixels(page);
  expect([gpu.width, gpu.height]).toEqual([gl.width, gl.height]);
  expect(distinctColors(gpu)).toBeGreaterThan(50);
  expect(differingFraction(gl, gpu, 2)).toBeLessThan(0.001);
  await page.locator('#settings-backend').selectOption('webgl2');
  await waitRendered(page);
  await expect(backend).toHaveText('backend: webgl2');
});

test.describe('WebGPU ray march', () => {
  const RM_WIDTH = 96;
  const RM_HEIGHT = 72;
  const distanceFractals = fractals.all().filter((f) => f.kind === 'distance') as DistanceFractalPlugin[];
  const rayDoc = (fractal: DistanceFractalPlugin, shader: Record<string, unknown> = {}) => ({
    settings: { width: RM_WIDTH, height: RM_HEIGHT },
    keyframes: [{ fractal: { type: fractal.id }, shader: { type: 'surface', ...shader } }],
  });
  let page: Page;
  test.beforeAll(async ({ browser }) => {
    page = await browser.newPage();
    await openRenderPage(page);
  });
  test.afterAll(async () => page.close());

  for (const fractal of distanceFractals) {
    test(`${fractal.id}: raw distances agree with the CPU marcher, colors with WebGL2`, async () => {
      const channels = await channelsOf(page, rayDoc(fractal), 'webgpu');
      const params = fractal.schema.parse({ type: fractal.id });
      const render = rayMarchSchema.parse(fractal.defaultRender);
      const basis = cameraBasis(render.camera);
      const size = { width: RM_WIDTH, height: RM_HEIGHT };
      const settings = marchSettings(render, size, fractal.bound(params));
      const de = fractal.distance(params);
      let agree = 0;
      let hits = 0;
      let close = 0;
      let cpuHits = 0;
      for (let j = 0; j < RM_HEIGHT; j++)
        for (let i = 0; i < RM_WIDTH; i++) {
          const k = 4 * (j * RM_WIDTH + i);
          const cpu = march(de, basis.position, primaryRay(basis, size, i, j), settings);
          expect(Number.isNaN(channels[k]!)).toBe(false);
          const gpuHit = channels[k + 2] !== RAY_MISS;
          const cpuHit = cpu.status !== RAY_MISS;
          if (cpuHit) cpuHits++;
          if (gpuHit === cpuHit) agree++;
          if (gpuHit && cpuHit) {
            hits++;
            if (Math.abs(channels[k]! - cpu.distance) <= 0.01 * cpu.distance) close++;
          }
        }
      const pixels = RM_WIDTH * RM_HEIGHT;
      // the thresholds of the WebGL2 ray-march test (raymarch.spec.ts)
      expect(cpuHits / pixels).toBeGreaterThan(0.05);
      expect(agree / pixels).toBeGreaterThanOrEqual(0.99);
      expect(close / hits).toBeGreaterThanOrEqual(0.99);

      const plain = rayDoc(fractal, { ambientOcclusion: 0, shadows: false });
      const a = await rgbaOf(page, plain, 'webgpu');
      const b = await rgbaOf(page, plain, 'webgl2');
      expect(colorsClose(a, b), 'share of pixels within 2/255 of WebGL2').toBeGreaterThanOrEqual(0.99);
    });
  }

  test('occlusion, shadows, fog and every surface color agree with WebGL2', async () => {
    const box = distanceFractals.find((f) => f.id === 'mandelbox')!;
    for (const shader of [
      { ambientOcclusion: 0.8, shadows: true, fog: 0.05 },
      { colorBy: 'iteration', shadows: false },
      { colorBy: 'solid', lights: [], ambientOcclusion: 0 },
      { lights: [{ direction: [0.5, 0.8, 0.6] }], ambientOcclusion: 0, shadows: false },
    ]) {
      const a = await rgbaOf(page, rayDoc(box, shader), 'webgpu');
      const b = await rgbaOf(page, rayDoc(box, shader), 'webgl2');
      expect(colorsClose(a, b), JSON.stringify(shader)).toBeGreaterThanOrEqual(0.99);
    }
  });
});

test('the view accumulates a ray-marched scene’s samples on WebGPU as on WebGL2', async ({ page }) => {
  await page.setViewportSize({ width: 640, height: 360 });
  await page.goto('/');
  await waitRendered(page);
  const docOf = (backend: string, samples = 4) => ({
    settings: { backend },
    keyframes: [
      {
        fractal: { type: 'mandelbulb', iterations: 8 },
        shader: { type: 'surface', ambientOcclusion: 0, shadows: false },
        render: {
          method: 'rayMarch',
          camera: { position: [0.5, 1.1, 3.2], target: [0, 0, 0], up: [0, 1, 0], fov: 45 },
          samples,
        },
      },
    ],
  });
  const backend = page.locator('.status-bar [data-field="backend"]');
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgl2'));
  await waitRendered(page);
  await expect(backend).toHaveText('backend: webgl2');
  const gl = await canvasPixels(page);
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgpu'));
  await waitRendered(page);
  await expect(backend).toHaveText('backend: webgpu');
  await expect(page.locator('.status-bar [data-field="state"]')).toHaveText('done');
  const gpu = await canvasPixels(page);
  expect(distinctColors(gpu)).toBeGreaterThan(50);
  const apart = differingFraction(gl, gpu, 2);
  expect(apart).toBeLessThan(0.01);
  // one sample leaves the edges jagged: further from WebGL2's mean of four than WebGPU's mean of four is
  await page.evaluate((doc) => window.chaos!.setDocument(doc), docOf('webgpu', 1));
  await waitRendered(page);
  expect(differingFraction(gl, await canvasPixels(page), 2)).toBeGreaterThan(2 * apart);
});

async function channelsOf(page: Page, doc: unknown, backend: string): Promise<Float32Array> {
  const out = await callRender(page, 'channels', doc, { backend });
  if (!out.ok) throw new Error(out.error);
  expect(out.backend).toBe(backend);
  return float32s(out.base64);
}

async function rgbaOf(page: Page, doc: unknown, backend: string): Promise<Uint8Array> {
  const out = await callRender(page, 'rgba', doc, { backend });
  if (!out.ok) throw new Error(out.error);
  expect(out.backend).toBe(backend);
  return new Uint8Array(Buffer.from(out.base64, 'base64'));
}

/** Share of pixels whose channels all lie within 2/255. */
function colorsClose(a: Uint8Array, b: Uint8Array): number {
  let close = 0;
  for (let p = 0; p < a.length / 4; p++) {
    let d = 0;
    for (let c = 0; c < 4; c++) d = Math.max(d, Math.abs(a[4 * p + c]! - b[4 * p + c]!));
    if (d <= 2) close++;
  }
  return close / (a.length / 4);
}

test('the command line’s --backend webgpu draws with WebGPU and says so, a df64 view behind the adapter’s self-test', async () => {
  test.setTimeout(180_000);
  const dir = mkdtempSync(join(tmpdir(), 'chaos-webgpu-cli-'));
  const doc = join(dir, 'scene.json');
  writeFileSync(doc, JSON.stringify({ keyframes: [{ fractal: { type: 'julia', iterations: 100 } }] }));
  const out = join(dir, 'scene.png');
  const cli = (args: string[]) =>
    promisify(execFile)('npx', ['tsx', 'cli/render.ts', ...args], { cwd: ROOT, env: process.env }).then(
      (r) => ({ code: 0, json: JSON.parse(r.stdout.trim()) as Record<string, unknown> }),
      (e: { code: number; stdout: string }) => ({
        code: e.code,
        json: JSON.parse(e.stdout.trim()) as Record<string, unknown>,
      }),
    );
  const drawn = await cli([doc, '--out', out, '--width', '120', '--height', '80', '--backend', 'webgpu']);
  expect(drawn.code).toBe(0);
  expect(drawn.json).toMatchObject({ ok: true, backend: 'webgpu', precision: 'f32', width: 120, height: 80 });
  expect(readFileSync(out).subarray(1, 4).toString()).toBe('PNG');
  writeFileSync(
    doc,
    JSON.stringify({
      keyframes: [
        {
          fractal: { type: 'mandelbrot' },
          render: { method: 'complexPlot', scale: '1e-9', precision: 'df64' },
        },
      ],
    }),
  );
  // drawn where the adapter passed its df64 self-test (`webgpuDf64.spec.ts` reports which), else refused
  const df64 = await cli([doc, '--out', out, '--width', '64', '--height', '36', '--backend', 'webgpu']);
  if (df64.code === 0) expect(df64.json).toMatchObject({ ok: true, backend: 'webgpu', precision: 'df64' });
  else
    expect(df64.json).toMatchObject({
      ok: false,
      error: expect.stringMatching(/webgpu failed its df64 self-test on this adapter: \w+ was not exact/),
    });
});
