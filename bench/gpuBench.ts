import { parseDocument } from '../src/document/document.ts';
import { colorings, fractals } from '../src/registry/registry.ts';
import { GLRenderer } from '../src/renderers/webgl2/glRenderer.ts';
import { keyframeScene } from '../src/scene/sceneSpec.ts';
import { MinimalMandelbrot } from './minimalMandelbrot.ts';
import { median } from './stats.ts';

/** Runs in the benchmark page; `bench.ts` reads the results from `window.benchResults`. */
export interface ViewCase {
  readonly name: string;
  readonly center: [string, string];
  readonly scale: string;
  readonly width: number;
  readonly height: number;
  readonly iterations: number;
}

function sceneOf(view: ViewCase, fractal: Record<string, unknown> = { type: 'mandelbrot' }) {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { ...fractal, iterations: view.iterations },
        render: { center: view.center, scale: view.scale, precision: 'f32' },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width: view.width, height: view.height });
}

async function compareWithMinimal(views: readonly ViewCase[], repeats: number) {
  const appCanvas = document.createElement('canvas');
  const minimalCanvas = document.createElement('canvas');
  const app = new GLRenderer(appCanvas);
  const minimal = new MinimalMandelbrot(minimalCanvas);
  const rows = [];
  for (const view of views) {
    const spec = sceneOf(view);
    await app.renderToCanvas(spec); // warm-up: compile
    minimal.render(
      view.width,
      view.height,
      [Number(view.center[0]), Number(view.center[1])],
      Number(view.scale),
      view.iterations,
    );
    const appMs: number[] = [];
    const minimalMs: number[] = [];
    for (let k = 0; k < repeats; k++) {
      // Interleaved so drift on a noisy machine hits both alike.
      appMs.push((await app.renderToCanvas(spec)).ms);
      minimalMs.push(
        minimal.render(
          view.width,
          view.height,
          [Number(view.center[0]), Number(view.center[1])],
          Number(view.scale),
          view.iterations,
        ),
      );
    }
    const raw = await app.renderRaw(
      sceneOf({ ...view, width: Math.round(view.width / 4), height: Math.round(view.height / 4) }),
    );
    let bounded = 0;
    for (let p = 0; p < raw.pixels.length; p += 4) if (raw.pixels[p]! < 0) bounded++;
    rows.push({
      ...view,
      appMs: median(appMs),
      minimalMs: median(minimalMs),
      boundedFraction: bounded / (raw.pixels.length / 4),
    });
  }
  app.dispose();
  return rows;
}

async function compileTimes() {
  const rows = [];
  for (const fractal of fractals.all()) {
    if (fractal.kind !== 'escape') continue;
    for (const coloring of colorings.all()) {
      if (!coloring.appliesTo.includes('escape')) continue;
      const parsed = parseDocument({
        keyframes: [{ fractal: { type: fractal.id, iterations: 50 }, shader: { type: coloring.id } }],
      });
      if (!parsed.ok) continue;
      const canvas = document.createElement('canvas');
      const renderer = new GLRenderer(canvas);
      const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 64 });
      const stats = await renderer.renderToCanvas(spec);
      const bytes = GLRenderer.program(spec, 'color').source.length;
      rows.push({
        fractal: fractal.id,
        coloring: coloring.id,
        compileMs: stats.compileMs,
        sourceBytes: bytes,
      });
      renderer.dispose();
    }
  }
  return rows;
}

/** Ablation: the same view with each speed feature switched off, and with one draw instead of tiles. */
async function ablation(view: ViewCase, repeats: number) {
  const canvas = document.createElement('canvas');
  const renderer = new GLRenderer(canvas);
  const variants: { name: string; fractal: Record<string, unknown>; tileBudget?: number }[] = [
    { name: 'app (all on)', fractal: {} },
    { name: 'no periodicity', fractal: { periodicity: false } },
    { name: 'no interior check', fractal: { interiorCheck: false } },
    { name: 'neither', fractal: { periodicity: false, interiorCheck: false } },
    { name: 'app, one draw', fractal: {}, tileBudget: Infinity },
  ];
  const rows = [];
  for (const variant of variants) {
    const parsed = parseDocument({
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: view.iterations, ...variant.fractal },
          render: { center: view.center, scale: view.scale, precision: 'f32' },
        },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: view.width, height: view.height });
    const opts = variant.tileBudget === undefined ? {} : { tileBudget: variant.tileBudget };
    await renderer.renderToCanvas(spec, opts);
    const ms: number[] = [];
    for (let k = 0; k < repeats; k++) ms.push((await renderer.renderToCanvas(spec, opts)).ms);
    rows.push({ view: view.name, iterations: view.iterations, variant: variant.name, ms: median(ms) });
  }
  renderer.dispose();
  return rows;
}

/**
 * The Mandelbrot map typed as a formula, written out by components so that its normal form is not the power
 * map (which the formula plugin hands to the built-in program): this is the generated program's cost.
 */
const WRITTEN_OUT = 're(z)^2 - im(z)^2 + 2*i*re(z)*im(z) + c';

/**
 * The hand-written built-in Mandelbrot against the generated program of the same map, interleaved; also the
 * built-in without its cardioid and bulb test, which only the built-in knows (both keep periodicity checks).
 */
async function formulaComparison(views: readonly ViewCase[], repeats: number) {
  const renderer = new GLRenderer(document.createElement('canvas'));
  const rows = [];
  for (const view of views) {
    const scenes = {
      builtIn: sceneOf(view),
      noInterior: sceneOf(view, { type: 'mandelbrot', interiorCheck: false }),
      generated: sceneOf(view, { type: 'formula', formula: WRITTEN_OUT }),
    };
    const ms = { builtIn: [] as number[], noInterior: [] as number[], generated: [] as number[] };
    for (const spec of Object.values(scenes)) await renderer.renderToCanvas(spec);
    for (let k = 0; k < repeats; k++)
      for (const key of ['builtIn', 'noInterior', 'generated'] as const)
        ms[key].push((await renderer.renderToCanvas(scenes[key])).ms);
    rows.push({
      ...view,
      builtInMs: median(ms.builtIn),
      noInteriorMs: median(ms.noInterior),
      generatedMs: median(ms.generated),
    });
  }
  renderer.dispose();
  return { formula: WRITTEN_OUT, rows };
}

declare global {
  interface Window {
    runBench: (views: ViewCase[], repeats: number) => Promise<unknown>;
    runFormulaBench: (views: readonly ViewCase[], repeats: number) => Promise<unknown>;
  }
}

window.runBench = async (views, repeats) => ({
  comparison: await compareWithMinimal(views, repeats),
  compile: await compileTimes(),
  ablation: [...(await ablation(views[1]!, repeats)), ...(await ablation(views[3]!, repeats))],
  renderer: (() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const info = gl?.getExtension('WEBGL_debug_renderer_info');
    return info && gl ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : 'unknown';
  })(),
});

window.runFormulaBench = formulaComparison;
