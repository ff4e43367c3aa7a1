/**
 * `npx tsx bench/limitColors.ts`: whether auto's iteration limit makes a zoom's colors flicker, written to
 * `bench/limitColors.md`. A zoom into the seahorse point with the default coloring (smooth, its palette
 * fitted to the view), each frame computing its own limit and levels as a video frame does, against the same
 * frames at four times the limit auto chose there. Per frame: the share of pixels whose counts the higher
 * limit left as they were but whose colors it changed, the mean color difference between the two renders,
 * and for each video the mean color difference from the frame before (scaled into this one, nearest pixel):
 * a limit that flickers raises auto's above the other's. Then a slower zoom, as a video with many frames
 * per keyframe plays it, with the fitted mapping against the cycling one: how much the fit itself moves the
 * colors from frame to frame. CPU only: double-delta perturbation and the coloring's CPU reference, at a
 * small size.
 */
import { writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { parseDocument } from '../src/document/document.ts';
import type { Keyframe } from '../src/document/schema.ts';
import { deepChannels, type DeltaPasses } from '../src/precision/pipeline/deepFrame.ts';
import { resolveLimit } from '../src/scene/resolveLimit.ts';
import { coloringContext, keyframeScene, type SceneSpec } from '../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';

const WIDTH = 160;
const HEIGHT = 90;
/** The zoom: scales from 10^FROM to 10^TO, FRAMES of them, evenly in the log. */
const FROM = -10;
const TO = -20;
const FRAMES = 21;
/** The comparison's limit, as a multiple of auto's. */
const HIGHER = 4;
/** A slower zoom, as a video with many frames per keyframe plays it: the fitted mapping against cycling. */
const SLOW = { from: -10, to: -12, frames: 25 };

const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

function keyframe(scale: string, iterations: number | 'auto', fit: 'view' | 'cycle' = 'view'): Keyframe {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center: SEAHORSE, scale },
        shader: { type: 'smooth', fit },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc.keyframes[0]!;
}

interface Frame {
  readonly counts: Float32Array;
  readonly nu: Float32Array;
  /** RGB, 0–255 */
  readonly colors: Uint8ClampedArray;
}

/** The scene's frame: double deltas at its limit (whatever precision the GPU would take), its own levels. */
async function render(spec: SceneSpec, scale: string): Promise<Frame> {
  const { pixels } = await deepChannels(
    {
      plan: {
        plane: 'parameter',
        power: 2,
        center: SEAHORSE,
        scale,
        rotation: 0,
        maxiter: spec.iterations,
        bailout: 2,
        deltas: 'double',
        correction: 'pool',
      },
      width: WIDTH,
      height: HEIGHT,
      keepTrap: false,
    },
    noGpu,
  );
  const color = spec.coloring.reference!(
    spec.coloring.schema.parse(spec.keyframe.shader),
    coloringContext(spec),
  );
  const counts = new Float32Array(WIDTH * HEIGHT);
  const nu = new Float32Array(WIDTH * HEIGHT);
  const colors = new Uint8ClampedArray(3 * WIDTH * HEIGHT);
  for (let k = 0; k < WIDTH * HEIGHT; k++) {
    const ch = { count: pixels[4 * k]!, cls: pixels[4 * k + 1]!, nu: pixels[4 * k + 2]!, trap: 0 };
    counts[k] = ch.count;
    nu[k] = ch.nu;
    color(ch, k % WIDTH, Math.floor(k / WIDTH)).forEach((v, c) => (colors[3 * k + c] = Math.round(v * 255)));
  }
  return { counts, nu, colors };
}

/** Mean absolute difference of two frames' colors (0–255), `b` read at `from(k)` (a pixel index). */
function meanDiff(a: Frame, b: Frame, from: (k: number) => number = (k) => k): number {
  let sum = 0;
  for (let k = 0; k < WIDTH * HEIGHT; k++) {
    const m = from(k);
    for (let c = 0; c < 3; c++) sum += Math.abs(a.colors[3 * k + c]! - b.colors[3 * m + c]!);
  }
  return sum / (3 * WIDTH * HEIGHT);
}

/** Pixel `k` of a frame at the point it shows in the frame `zoom` times wider (same center), nearest pixel. */
function outward(zoom: number): (k: number) => number {
  return (k) => {
    const i = k % WIDTH;
    const j = Math.floor(k / WIDTH);
    const at = (p: number, side: number) =>
      Math.min(side - 1, Math.max(0, Math.floor((p + 0.5 - side / 2) / zoom + side / 2)));
    return at(j, HEIGHT) * WIDTH + at(i, WIDTH);
  };
}

/** The scales of a zoom from 10^from to 10^to, evenly in the log, and the zoom factor between frames. */
function zoomScales(from: number, to: number, frames: number): { scales: string[]; zoom: number } {
  const step = (to - from) / (frames - 1);
  return {
    scales: Array.from({ length: frames }, (_, f) => (10 ** (from + f * step)).toExponential(4)),
    zoom: 10 ** -step,
  };
}

/** A frame with auto's limit, its scene as a video frame makes it. */
async function autoFrame(scale: string, fit: 'view' | 'cycle'): Promise<{ spec: SceneSpec; frame: Frame }> {
  const auto = keyframe(scale, 'auto', fit);
  const size = { width: WIDTH, height: HEIGHT };
  const spec = keyframeScene(auto, size, undefined, undefined, await resolveLimit(auto, size));
  return { spec, frame: await render(spec, scale) };
}

/** The mean step of the slow zoom with each mapping, frame by frame. */
async function slowZoom(): Promise<string[]> {
  const { scales, zoom } = zoomScales(SLOW.from, SLOW.to, SLOW.frames);
  const steps = { view: [] as number[], cycle: [] as number[] };
  for (const fit of ['view', 'cycle'] as const) {
    let last: Frame | undefined;
    for (const scale of scales) {
      const { frame } = await autoFrame(scale, fit);
      if (last) steps[fit].push(meanDiff(frame, last, outward(zoom)));
      last = frame;
    }
  }
  const mean = (v: number[]) => v.reduce((a, b) => a + b, 0) / v.length;
  const rows = scales
    .slice(1)
    .map((scale, k) => `| ${scale} | ${steps.view[k]!.toFixed(2)} | ${steps.cycle[k]!.toFixed(2)} |`);
  return [
    `## A slower zoom: the fitted mapping against cycling`,
    '',
    `From 1e${SLOW.from} to 1e${SLOW.to} in ${SLOW.frames} frames (×${zoom.toFixed(3)} a frame), auto limits, the`,
    'step (as above) of the default fitted mapping and of the cycling one (`fit: "cycle"`).',
    '',
    '| scale | step fitted | step cycled |',
    '| ---: | ---: | ---: |',
    ...rows,
    '',
    `Mean step: fitted ${mean(steps.view).toFixed(2)}, cycled ${mean(steps.cycle).toFixed(2)}.`,
    '',
  ];
}

async function main(): Promise<void> {
  const rows: string[] = [];
  const { scales, zoom } = zoomScales(FROM, TO, FRAMES);
  let last: { auto: Frame; higher: Frame } | undefined;
  let totals = { recolored: 0, same: 0, moved: 0, autoStep: 0, higherStep: 0, steps: 0 };
  for (const scale of scales) {
    const { spec: autoSpec, frame: a } = await autoFrame(scale, 'view');
    const higherSpec = keyframeScene(keyframe(scale, HIGHER * autoSpec.iterations), {
      width: WIDTH,
      height: HEIGHT,
    });
    const h = await render(higherSpec, scale);
    let same = 0;
    let moved = 0;
    let recolored = 0;
    let atLimit = 0;
    for (let k = 0; k < WIDTH * HEIGHT; k++) {
      if (a.counts[k]! < 0 && h.counts[k]! >= 0) atLimit++;
      if (a.counts[k] !== h.counts[k]) continue;
      if (a.nu[k] !== h.nu[k]) {
        moved++;
        continue;
      }
      same++;
      const c = 3 * k;
      if (
        a.colors[c] !== h.colors[c] ||
        a.colors[c + 1] !== h.colors[c + 1] ||
        a.colors[c + 2] !== h.colors[c + 2]
      )
        recolored++;
    }
    const steps = last && {
      auto: meanDiff(a, last.auto, outward(zoom)),
      higher: meanDiff(h, last.higher, outward(zoom)),
    };
    totals = {
      recolored: totals.recolored + recolored,
      same: totals.same + same,
      moved: totals.moved + moved,
      autoStep: totals.autoStep + (steps?.auto ?? 0),
      higherStep: totals.higherStep + (steps?.higher ?? 0),
      steps: totals.steps + (steps ? 1 : 0),
    };
    rows.push(
      `| ${scale} | ${autoSpec.iterations} | ${autoSpec.viewLevels ? 'fitted' : 'cycled'} | ${((100 * atLimit) / (WIDTH * HEIGHT)).toFixed(2)} % | ` +
        `${((100 * moved) / (WIDTH * HEIGHT)).toFixed(2)} % | ${recolored} | ${meanDiff(a, h).toFixed(2)} | ` +
        `${steps ? steps.auto.toFixed(2) : '—'} | ${steps ? steps.higher.toFixed(2) : '—'} |`,
    );
    console.log(rows[rows.length - 1]);
    last = { auto: a, higher: h };
  }
  const lines = [
    '# Colors of a zoom under auto iteration limits',
    '',
    `\`npx tsx bench/limitColors.ts\`: the seahorse point from 1e${FROM} to 1e${TO}, ${FRAMES} frames of ${WIDTH}×${HEIGHT},`,
    `default coloring (smooth, palette fitted to the view), each frame with its own limit and levels; "×${HIGHER}" is`,
    `the same frame at ${HIGHER} times auto's limit. Colors 0–255 per channel. "ν moved": pixels with the same count`,
    'at both limits whose continuous count differs (the pipeline iterates them against another reference orbit);',
    '"recolored": pixels with the same count and continuous count at both limits whose color differs (what the',
    'coloring makes of the limit). "step": mean color difference from the frame before, scaled into this one',
    '(nearest pixel). "levels": the palette fitted to the view, or cycled where the CPU sampling of the view no',
    'longer resolves it.',
    '',
    `| scale | auto limit | levels | auto at limit, escaping by ×${HIGHER} | ν moved | recolored | mean Δ auto vs ×${HIGHER} | step auto | step ×${HIGHER} |`,
    '| ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |',
    ...rows,
    '',
    `Over the zoom: ${totals.recolored} of ${totals.same} pixels with the same channels recolored ` +
      `(${totals.moved} more with the same count had their continuous count moved); mean step auto ` +
      `${(totals.autoStep / totals.steps).toFixed(2)}, ×${HIGHER} ${(totals.higherStep / totals.steps).toFixed(2)}.`,
    '',
    ...(await slowZoom()),
  ];
  writeFileSync(resolve(import.meta.dirname, 'limitColors.md'), lines.join('\n'));
  console.log(lines.slice(-2).join('\n'));
}

await main();
