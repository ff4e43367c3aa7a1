/**
 * `npm run bench:webgpu`: the WebGPU backend against the WebGL2 one in one browser run (render.html in
 * headless Chromium, both on the software adapter here): each escape-time scene's pipeline-ready time, the
 * full and escape-heavy views at 1080p in float32, and a minimal hand-written WGSL Mandelbrot on the same
 * views; two df64 views and the df64 self-test; a 1e-14 and a 1e-30 view in forced GPU perturbation (float32
 * deltas on the GPU: compute passes on WebGPU, fragment passes on WebGL2); the video benchmark's 90 frames at
 * 720p. Every figure includes reading the RGBA image back. Writes bench/results.md's `webgpu` section.
 */
import { join } from 'node:path';
import type { Page } from '@playwright/test';
import { ROOT, withRenderPage } from '../cli/app.ts';
import { colorings, fractals } from '../src/registry/registry.ts';
import type { VideoResult } from '../src/export/renderApi.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';
import { VIDEO_DOCUMENT } from './videoDocument.ts';

const REPEATS = 3;

interface View {
  readonly name: string;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly width: number;
  readonly height: number;
  readonly iterations: number;
}

// the foundation benchmark's views (bench/bench.ts): the whole set, and deep in seahorse valley where
// 99.9 % of pixels escape, so no interior shortcut helps
const VIEWS: readonly View[] = [
  { name: 'full view', center: ['-0.5', '0'], scale: '2.5', width: 1920, height: 1080, iterations: 1024 },
  {
    name: 'escape-heavy',
    center: ['-0.74529', '0.11307'],
    scale: '0.0002',
    width: 1920,
    height: 1080,
    iterations: 1024,
  },
  {
    name: 'full view 1280×720',
    center: ['-0.5', '0'],
    scale: '2.5',
    width: 1280,
    height: 720,
    iterations: 1000,
  },
];

/**
 * df64 views (forced precision df64), drawn by WebGPU where the adapter passed its df64 self-test: the
 * seahorse valley at 1e-10 and a Julia set's boundary at 1e-7, where float32 resolves nothing.
 */
const DF64_VIEWS: readonly (View & { readonly fractal: Record<string, unknown> })[] = [
  {
    name: 'df64 seahorse 1e-10',
    fractal: { type: 'mandelbrot' },
    center: ['-0.7436438870371587', '0.131825904205312'],
    scale: '1e-10',
    width: 640,
    height: 360,
    iterations: 2000,
  },
  {
    name: 'df64 Julia boundary 1e-7',
    fractal: { type: 'julia', c: [-0.8, 0.156] },
    center: ['-0.288', '-0.2353333333333333'],
    scale: '1e-7',
    width: 640,
    height: 360,
    iterations: 2000,
  },
];

/**
 * Deep views in forced `perturbation` (the GPU delta path, not the CPU's double deltas): the seahorse point
 * at 1e-14 (plain float32 deltas) and at 1e-30 (extended-exponent deltas).
 */
const PERTURBATION_VIEWS: readonly View[] = [
  {
    name: 'perturbation seahorse 1e-14',
    center: SEAHORSE,
    scale: '1e-14',
    width: 640,
    height: 360,
    iterations: 5000,
  },
  {
    name: 'perturbation seahorse 1e-30',
    center: SEAHORSE,
    scale: '1e-30',
    width: 640,
    height: 360,
    iterations: 20000,
  },
];

/** The tutorial's shader in WGSL: one draw, the escape-time loop, a simple color (`bench/minimalMandelbrot.ts`). */
const MINIMAL_WGSL = `
struct U { center: vec2f, size: vec2f, pixel: f32, maxIter: i32 }
@group(0) @binding(0) var<uniform> u: U;
@vertex fn vs(@builtin(vertex_index) k: u32) -> @builtin(position) vec4f {
  let p = vec2f(f32((k << 1u) & 2u), f32(k & 2u));
  return vec4f(p * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fs(@builtin(position) pos: vec4f) -> @location(0) vec4f {
  let c = u.center + (vec2f(pos.x, u.size.y - pos.y) - 0.5 * u.size) * u.pixel;
  var z = vec2f(0.0);
  var n = 0;
  for (; n < u.maxIter; n++) {
    z = vec2f(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
    if (dot(z, z) > 4.0) { break; }
  }
  let t = select(f32(n) / f32(u.maxIter), 0.0, n == u.maxIter);
  return vec4f(sqrt(t), t, 0.5 * t, 1.0);
}`;

/** The ray-march benchmark's scene (bench/raymarch.ts): a power-8 Mandelbulb, 640×480, one light, one sample. */
const BULB = {
  settings: { width: 640, height: 480 },
  keyframes: [
    {
      fractal: { type: 'mandelbulb', power: 8, iterations: 10, bailout: 2 },
      render: {
        method: 'rayMarch',
        camera: {
          position: [3, -6, 2],
          target: [0, 0, 0],
          up: [0, 0, 1],
          fov: (2 * Math.atan(0.5) * 180) / Math.PI,
        },
        detail: 1,
        samples: 1,
      },
      shader: {
        type: 'surface',
        ambientOcclusion: 0,
        shadows: false,
        fog: 0,
        lights: [{ direction: [0.5, 0.8, 0.6] }],
      },
    },
  ],
};

function documentOf(view: View): unknown {
  return {
    settings: { width: view.width, height: view.height },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: view.iterations },
        render: { method: 'complexPlot', center: view.center, scale: view.scale, precision: 'f32' },
      },
    ],
  };
}

function df64DocumentOf(view: (typeof DF64_VIEWS)[number]): unknown {
  return {
    settings: { width: view.width, height: view.height },
    keyframes: [
      {
        fractal: { ...view.fractal, iterations: view.iterations },
        render: { method: 'complexPlot', center: view.center, scale: view.scale, precision: 'df64' },
      },
    ],
  };
}

function perturbationDocumentOf(view: View): unknown {
  return {
    settings: { width: view.width, height: view.height },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: view.iterations },
        render: { method: 'complexPlot', center: view.center, scale: view.scale, precision: 'perturbation' },
      },
    ],
  };
}

type VideoOk = Extract<VideoResult, { ok: true }>;

/** The video benchmark's animation drawn by `backend` and encoded by WebCodecs, frames first. */
async function videoRun(page: Page, backend: string): Promise<VideoOk> {
  const doc = { ...VIDEO_DOCUMENT, settings: { ...VIDEO_DOCUMENT.settings, backend } };
  const result = await page.evaluate(
    ([d]) => window.chaosRender!.video(d, { encoder: 'webcodecs', separateStages: true }),
    [JSON.stringify(doc)] as const,
  );
  if (!result.ok) throw new Error(`video on ${backend}: ${result.error}`);
  return result;
}

async function appMs(page: Page, doc: unknown, backend: string, precision?: string): Promise<number> {
  const result = await page.evaluate(([text, b]) => window.chaosRender!.rgba(text, { backend: b }), [
    JSON.stringify(doc),
    backend,
  ] as const);
  if (!result.ok) throw new Error(result.error);
  if (result.backend !== backend) throw new Error(`drawn by ${result.backend}, not ${backend}`);
  if (precision && result.precision !== precision)
    throw new Error(`drawn in ${result.precision}, not ${precision}`);
  return result.renderMs;
}

/** The minimal WGSL Mandelbrot on its own device: ms for one draw of the view and reading it back. */
function minimalMs(page: Page, view: View): Promise<number> {
  return page.evaluate(
    async ({ code, v }) => {
      type G = {
        requestAdapter(): Promise<{ requestDevice(): Promise<Record<string, (...a: unknown[]) => unknown>> }>;
      };
      const gpu = (navigator as unknown as { gpu: G }).gpu;
      const device = (await (await gpu.requestAdapter()).requestDevice()) as unknown as {
        createShaderModule(d: { code: string }): unknown;
        createRenderPipelineAsync(d: unknown): Promise<{ getBindGroupLayout(i: number): unknown }>;
        createBuffer(d: { size: number; usage: number }): {
          mapAsync(m: number): Promise<void>;
          getMappedRange(): ArrayBuffer;
          unmap(): void;
        };
        createTexture(d: unknown): { createView(): unknown };
        createBindGroup(d: unknown): unknown;
        createCommandEncoder(): {
          beginRenderPass(d: unknown): {
            setPipeline(p: unknown): void;
            setBindGroup(i: number, g: unknown): void;
            draw(n: number): void;
            end(): void;
          };
          copyTextureToBuffer(a: unknown, b: unknown, s: number[]): void;
          finish(): unknown;
        };
        queue: { writeBuffer(b: unknown, o: number, d: ArrayBuffer): void; submit(c: unknown[]): void };
        destroy(): void;
      };
      const module = device.createShaderModule({ code });
      const pipeline = await device.createRenderPipelineAsync({
        layout: 'auto',
        vertex: { module, entryPoint: 'vs' },
        fragment: { module, entryPoint: 'fs', targets: [{ format: 'rgba8unorm' }] },
        primitive: { topology: 'triangle-list' },
      });
      const uniforms = device.createBuffer({ size: 32, usage: 0x40 | 0x8 });
      const data = new ArrayBuffer(32);
      new Float32Array(data, 0, 5).set([
        Number(v.center[0]),
        Number(v.center[1]),
        v.width,
        v.height,
        Number(v.scale) / v.height,
      ]);
      new Int32Array(data, 20, 1)[0] = v.iterations;
      device.queue.writeBuffer(uniforms, 0, data);
      const texture = device.createTexture({
        size: [v.width, v.height],
        format: 'rgba8unorm',
        usage: 0x10 | 0x1,
      });
      const bytesPerRow = Math.ceil((v.width * 4) / 256) * 256;
      const readback = device.createBuffer({ size: bytesPerRow * v.height, usage: 0x1 | 0x8 });
      const group = device.createBindGroup({
        layout: pipeline.getBindGroupLayout(0),
        entries: [{ binding: 0, resource: { buffer: uniforms } }],
      });
      const start = performance.now();
      const encoder = device.createCommandEncoder();
      const pass = encoder.beginRenderPass({
        colorAttachments: [{ view: texture.createView(), loadOp: 'clear', storeOp: 'store' }],
      });
      pass.setPipeline(pipeline);
      pass.setBindGroup(0, group);
      pass.draw(3);
      pass.end();
      encoder.copyTextureToBuffer({ texture }, { buffer: readback, bytesPerRow, rowsPerImage: v.height }, [
        v.width,
        v.height,
      ]);
      device.queue.submit([encoder.finish()]);
      await readback.mapAsync(1);
      new Uint8Array(readback.getMappedRange()).slice(0, 4);
      readback.unmap();
      const ms = performance.now() - start;
      device.destroy();
      return ms;
    },
    { code: MINIMAL_WGSL, v: view },
  );
}

interface CompileRow {
  readonly scene: string;
  readonly webgpu: number;
  readonly webgl2: number;
}

/** Every GPU scene at its defaults (escape-time scenes held to float32), at 64×36. */
function compileScenes(): { scene: string; doc: unknown }[] {
  const scenes: { scene: string; doc: unknown }[] = [];
  for (const fractal of fractals.all().filter((f) => f.kind !== 'line'))
    for (const coloring of colorings.all().filter((c) => c.appliesTo.includes(fractal.kind) && c.shader)) {
      const escape = fractal.kind === 'escape';
      const keyframe = {
        fractal: { type: fractal.id, ...(escape ? { iterations: 100 } : {}) },
        shader: { type: coloring.id },
        ...(escape ? { render: { method: 'complexPlot', precision: 'f32' } } : {}),
      };
      scenes.push({
        scene: `${fractal.id} × ${coloring.id}`,
        doc: { settings: { width: 64, height: 36 }, keyframes: [keyframe] },
      });
    }
  return scenes;
}

async function compileTimes(page: Page): Promise<CompileRow[]> {
  const rows: CompileRow[] = [];
  for (const { scene, doc } of compileScenes()) {
    const times: Record<string, number> = {};
    for (const backend of ['webgpu', 'webgl2']) {
      const result = await page.evaluate(([text, b]) => window.chaosRender!.rgba(text, { backend: b }), [
        JSON.stringify(doc),
        backend,
      ] as const);
      if (!result.ok) throw new Error(`${scene}: ${result.error}`);
      times[backend] = result.compileMs;
    }
    rows.push({ scene, webgpu: times.webgpu!, webgl2: times.webgl2! });
  }
  return rows;
}

const run = await withRenderPage(
  async (page) => {
    const adapter = await page.evaluate(async () => {
      const gpu = (
        navigator as unknown as {
          gpu?: { requestAdapter(): Promise<{ info?: Record<string, string> } | null> };
        }
      ).gpu;
      const info = (await gpu?.requestAdapter())?.info;
      return info ? `${info.vendor} ${info.architecture} ${info.description}`.trim() : 'none';
    });
    // a first render on each backend starts it (module loads, device, vertex stage) outside the timings, with
    // a program no timed scene shares (a real Julia power)
    const warmUp = {
      settings: { width: 8, height: 8 },
      keyframes: [{ fractal: { type: 'julia', power: 2.5 } }],
    };
    for (const backend of ['webgpu', 'webgl2'])
      await page.evaluate(([text, b]) => window.chaosRender!.rgba(text, { backend: b }), [
        JSON.stringify(warmUp),
        backend,
      ] as const);
    const compile = await compileTimes(page);
    const speed: { view: View; webgl2: number[]; webgpu: number[]; minimal: number[] }[] = [];
    for (const view of VIEWS) {
      const doc = documentOf(view);
      const row = { view, webgl2: [] as number[], webgpu: [] as number[], minimal: [] as number[] };
      // warm-up: compile both programs for this view
      await appMs(page, doc, 'webgl2');
      await appMs(page, doc, 'webgpu');
      for (let k = 0; k < REPEATS; k++) {
        row.webgl2.push(await appMs(page, doc, 'webgl2'));
        row.webgpu.push(await appMs(page, doc, 'webgpu'));
        row.minimal.push(await minimalMs(page, view));
      }
      speed.push(row);
    }
    // the first df64 view WebGPU is asked for runs the adapter's self-test (timed by the page)
    const df64: { view: View; webgl2: number[]; webgpu: number[]; compileMs: number | undefined }[] = [];
    for (const view of DF64_VIEWS) {
      const doc = df64DocumentOf(view);
      const row = {
        view,
        webgl2: [] as number[],
        webgpu: [] as number[],
        compileMs: undefined as number | undefined,
      };
      await appMs(page, doc, 'webgl2');
      // the first WebGPU render builds the df64 pipeline; an adapter that failed the self-test refuses the
      // view, and its row says so
      const first = await page.evaluate(([text]) => window.chaosRender!.rgba(text, { backend: 'webgpu' }), [
        JSON.stringify(doc),
      ] as const);
      const refused = !first.ok;
      if (first.ok) row.compileMs = first.compileMs;
      for (let k = 0; k < REPEATS; k++) {
        row.webgl2.push(await appMs(page, doc, 'webgl2'));
        if (!refused) row.webgpu.push(await appMs(page, doc, 'webgpu'));
      }
      df64.push(row);
    }
    const selfTest = await page.evaluate(() => {
      const entry = performance.getEntriesByName('chaos:df64-self-test')[0];
      const kept = localStorage.getItem('chaos:webgpu-df64');
      return {
        ms: entry?.duration,
        verdict: kept ? (JSON.parse(kept) as { check: unknown }).check : undefined,
      };
    });
    const bulb = { webgl2: [] as number[], webgpu: [] as number[] };
    await appMs(page, BULB, 'webgl2');
    await appMs(page, BULB, 'webgpu');
    for (let k = 0; k < REPEATS; k++) {
      bulb.webgl2.push(await appMs(page, BULB, 'webgl2'));
      bulb.webgpu.push(await appMs(page, BULB, 'webgpu'));
    }
    const perturbation: { view: View; webgl2: number[]; webgpu: number[] }[] = [];
    for (const view of PERTURBATION_VIEWS) {
      const doc = perturbationDocumentOf(view);
      const row = { view, webgl2: [] as number[], webgpu: [] as number[] };
      await appMs(page, doc, 'webgl2', 'perturbation');
      await appMs(page, doc, 'webgpu', 'perturbation');
      for (let k = 0; k < REPEATS; k++) {
        row.webgl2.push(await appMs(page, doc, 'webgl2', 'perturbation'));
        row.webgpu.push(await appMs(page, doc, 'webgpu', 'perturbation'));
      }
      perturbation.push(row);
    }
    const video = { webgl2: await videoRun(page, 'webgl2'), webgpu: await videoRun(page, 'webgpu') };
    return { adapter, compile, speed, bulb, df64, selfTest, perturbation, video };
  },
  join(ROOT, 'dist-bench-webgpu'),
);

const f = (ms: number) => `${ms.toFixed(0)} ms`;
const worst = Math.max(...run.compile.map((r) => r.webgpu));
const section = `## WebGPU against WebGL2 (\`npm run bench:webgpu\`)

Run ${new Date().toISOString()}, WebGPU adapter: ${run.adapter} (headless Chromium, \`--enable-unsafe-webgpu\`); WebGL2 on SwiftShader too. render.html, float32, RGBA read back in every figure; median of ${REPEATS}, backends interleaved.

| view | size | iterations | WebGL2 | WebGPU | minimal WGSL | WebGPU / WebGL2 | WebGPU / minimal WGSL |
|---|---|---|---|---|---|---|---|
${run.speed
  .map((r) => {
    const [a, b, c] = [median(r.webgl2), median(r.webgpu), median(r.minimal)];
    return `| ${r.view.name} | ${r.view.width}×${r.view.height} | ${r.view.iterations} | ${f(a)} | ${f(b)} | ${f(c)} | ${(b / a).toFixed(2)} | ${(b / c).toFixed(2)} |`;
  })
  .join('\n')}
| Mandelbulb (ray march, one light) | 640×480 | 10 | ${f(median(run.bulb.webgl2))} | ${f(median(run.bulb.webgpu))} | — | ${(median(run.bulb.webgpu) / median(run.bulb.webgl2)).toFixed(2)} | — |

Targets: WebGPU within 1.5× of WebGL2; overhead against the minimal WGSL shader ≤ 5 % on the escape-heavy view (ratio ≤ 1.05). The minimal shader draws once; the app draws in watchdog-sized tiles (sized by the tile pace, each read back), which is where its overhead goes. The machine is shared: runs differ by up to 5×, so only ratios within a run mean anything.

df64 (float-float) views, forced precision df64: WebGPU draws them only where the adapter passed its df64 self-test (error-free transforms and a df64 chain compared bit for bit). Self-test here: ${JSON.stringify(run.selfTest.verdict)}, ${run.selfTest.ms === undefined ? 'not timed' : f(run.selfTest.ms)} (compute module, pipeline, one dispatch and read-back, once per adapter).

| view | size | iterations | WebGL2 | WebGPU | WebGPU / WebGL2 | WebGPU pipeline ready |
|---|---|---|---|---|---|---|
${run.df64
  .map((r) => {
    const a = median(r.webgl2);
    if (!r.webgpu.length)
      return `| ${r.view.name} | ${r.view.width}×${r.view.height} | ${r.view.iterations} | ${f(a)} | refused | — | — |`;
    const b = median(r.webgpu);
    return `| ${r.view.name} | ${r.view.width}×${r.view.height} | ${r.view.iterations} | ${f(a)} | ${f(b)} | ${(b / a).toFixed(2)} | ${f(r.compileMs ?? NaN)} |`;
  })
  .join('\n')}

Deep views in forced perturbation (float32 deltas on the GPU, BLA, backward error; flagged pixels corrected on the CPU), the seahorse point −0.743643887037158704752191506114774 + 0.131825904205311970493132056385139i:

| view | size | iterations | WebGL2 | WebGPU | WebGPU / WebGL2 |
|---|---|---|---|---|---|
${run.perturbation
  .map((r) => {
    const [a, b] = [median(r.webgl2), median(r.webgpu)];
    return `| ${r.view.name} | ${r.view.width}×${r.view.height} | ${r.view.iterations} | ${f(a)} | ${f(b)} | ${(b / a).toFixed(2)} |`;
  })
  .join('\n')}

Video: the video benchmark's animation (\`bench/videoDocument.ts\`: ${run.video.webgl2.frames} frames, ${run.video.webgl2.width}×${run.video.webgl2.height}), frames rendered first, then encoded by WebCodecs; one run each. Frames reach the encoder as read-back RGBA on both backends: the app makes no \`VideoFrame\` from a canvas.

| backend | frames | render | encode | render / frame |
|---|---|---|---|---|
${(['webgl2', 'webgpu'] as const)
  .map((b) => {
    const v = run.video[b];
    return `| ${b} | ${v.frames} | ${f(v.renderMs)} | ${f(v.encodeMs)} | ${(v.renderMs / v.frames).toFixed(1)} ms |`;
  })
  .join('\n')}

Pipeline ready (shader module and \`createRenderPipelineAsync\` for WebGPU, compile and link for WebGL2), the first render of each scene's color program (every escape-time and ray-marched fractal × coloring at its defaults), 64×36: slowest WebGPU scene ${f(worst)} (target ≤ 300 ms).

| scene | WebGPU | WebGL2 |
|---|---|---|
${run.compile.map((r) => `| ${r.scene} | ${f(r.webgpu)} | ${f(r.webgl2)} |`).join('\n')}`;
writeSection('bench/results.md', 'webgpu', section);
console.log(section);
