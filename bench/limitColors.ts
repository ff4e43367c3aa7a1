/**
 * `npx tsx bench/limitColors.ts`: whether auto's iteration limit makes a zoom's colors flicker, written to
 * `bench/limitColors.md`. A zoom into the seahorse point with the default coloring (smooth, its palette
 * fitted to the view), each frame computing its own limit and levels as a still of it does, against the
 * same frames at four times the limit auto chose there. Per frame: the share of pixels whose counts the higher
 * limit left as they were but whose colors it changed, the mean color difference between the two renders,
 * and for each video the mean color difference from the frame before (scaled into this one, nearest pixel):
 * a limit that flickers raises auto's above the other's. Then slower zooms, as videos with many frames per
 * keyframe play them, each frame fitted to its own levels (as a still of it is), to the levels the video
 * gives it (`scene/frameLevels.ts`: its own averaged with its neighbours'), or cycled: how much the fit
 * itself moves the colors from frame to frame, and its flicker (`tests/support/paletteFlicker.ts`: a
 * frame's pixels colored with its levels against the levels of the frame before). CPU only: double-delta
 * perturbation and the coloring's CPU reference, at a small size.
 */
import { writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { sampleFrame, timeline } from '../src/document/animation/timeline.ts';
import { parseDocument } from '../src/document/document.ts';
import type { ChaosDocument, Keyframe } from '../src/document/schema.ts';
import type { EscapeChannels, ViewSize } from '../src/plugins/types.ts';
import { deepChannels, type DeltaPasses } from '../src/precision/pipeline/deepFrame.ts';
import { complexPlotSchema } from '../src/renderMethods/complexPlot.ts';
import { frameLevels } from '../src/scene/frameLevels.ts';
import { resolveLimit } from '../src/scene/resolveLimit.ts';
import { keyframeScene, type SceneSpec } from '../src/scene/sceneSpec.ts';
import { colorsWith, paletteFlicker, paletteJitter } from '../tests/support/paletteFlicker.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';

const WIDTH = 160;
const HEIGHT = 90;
/** The zoom: scales from 10^FROM to 10^TO, FRAMES of them, evenly in the log. */
const FROM = -10;
const TO = -20;
const FRAMES = 21;
/** The comparison's limit, as a multiple of auto's. */
const HIGHER = 4;
/** Slower zooms, as videos with many frames per keyframe play them: the fitted mappings against cycling. */
const SLOW = [
  { from: -10, to: -12, frames: 25, width: WIDTH, height: HEIGHT, rows: true },
  { from: -10, to: -12, frames: 97, width: 96, height: 54, rows: false },
] as const;
type Zoom = (typeof SLOW)[number];

const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

function keyframe(scale: string, iterations: number | 'auto'): Keyframe {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center: SEAHORSE, scale },
        shader: { type: 'smooth', fit: 'view' },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc.keyframes[0]!;
}

interface Frame {
  readonly counts: Float32Array;
  readonly nu: Float32Array;
  readonly channels: EscapeChannels[];
  /** RGB, 0–255 */
  readonly colors: ArrayLike<number>;
}

/** The scene's frame: double deltas at its limit (whatever precision the GPU would take), its own levels. */
async function render(spec: SceneSpec, scale: string): Promise<Frame> {
  const { width, height } = spec;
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
      width,
      height,
      keepTrap: false,
    },
    noGpu,
  );
  const counts = new Float32Array(width * height);
  const nu = new Float32Array(width * height);
  const channels: EscapeChannels[] = [];
  for (let k = 0; k < width * height; k++) {
    const ch = { count: pixels[4 * k]!, cls: pixels[4 * k + 1]!, nu: pixels[4 * k + 2]!, trap: 0 };
    counts[k] = ch.count;
    nu[k] = ch.nu;
    channels.push(ch);
  }
  const colors = Uint8ClampedArray.from(colorsWith(spec, channels, spec.viewLevels), Math.round);
  return { counts, nu, channels, colors };
}

/** Mean absolute difference of two images' colors (0–255), `b` read at `from(k)` (a pixel index). */
function meanDiff(
  a: ArrayLike<number>,
  b: ArrayLike<number>,
  from: (k: number) => number = (k) => k,
): number {
  const pixels = a.length / 3;
  let sum = 0;
  for (let k = 0; k < pixels; k++) {
    const m = from(k);
    for (let c = 0; c < 3; c++) sum += Math.abs(a[3 * k + c]! - b[3 * m + c]!);
  }
  return sum / (3 * pixels);
}

/**
 * Pixel `k` of a frame of `size` at the point it shows in the frame `zoom` times wider (same center),
 * nearest pixel.
 */
function outward(zoom: number, size: ViewSize = { width: WIDTH, height: HEIGHT }): (k: number) => number {
  const { width, height } = size;
  return (k) => {
    const i = k % width;
    const j = Math.floor(k / width);
    const at = (p: number, side: number) =>
      Math.min(side - 1, Math.max(0, Math.floor((p + 0.5 - side / 2) / zoom + side / 2)));
    return at(j, height) * width + at(i, width);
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

/** A frame with auto's limit and its own levels, its scene as a still of it makes it. */
async function autoFrame(scale: string): Promise<{ spec: SceneSpec; frame: Frame }> {
  const auto = keyframe(scale, 'auto');
  const size = { width: WIDTH, height: HEIGHT };
  const spec = keyframeScene(auto, size, undefined, undefined, await resolveLimit(auto, size));
  return { spec, frame: await render(spec, scale) };
}

/** A zoom as a video: two keyframes (auto limits), `frames` frames from the first to the second. */
function zoomDocument(zoom: Zoom, fit: 'view' | 'cycle'): ChaosDocument {
  const parsed = parseDocument({
    settings: { framesPerKeyframe: zoom.frames - 1, width: zoom.width, height: zoom.height },
    keyframes: [zoom.from, zoom.to].map((e) => ({
      fractal: { type: 'mandelbrot', iterations: 'auto' },
      render: { method: 'complexPlot', center: SEAHORSE, scale: `1e${e}` },
      shader: { type: 'smooth', fit },
    })),
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc;
}

interface VideoFrame {
  /** the frame as a still: its own limit and levels */
  readonly spec: SceneSpec;
  readonly channels: readonly EscapeChannels[];
  /** colors with its own levels, with the video's, and cycled (the same counts: the limit is the frame's) */
  readonly colors: {
    readonly own: Float64Array;
    readonly video: Float64Array;
    readonly cycled: Float64Array;
  };
  readonly levels: { readonly own?: readonly number[]; readonly video?: readonly number[] };
}

/** The frames, and the milliseconds spent on their still scenes (limit probe, own levels) and video levels. */
async function zoomVideo(
  zoom: Zoom,
): Promise<{ frames: VideoFrame[]; ms: { still: number; levels: number } }> {
  const doc = zoomDocument(zoom, 'view');
  const size = { width: zoom.width, height: zoom.height };
  const frames: VideoFrame[] = [];
  const ms = { still: 0, levels: 0 };
  for (let n = 0; n < timeline(doc).frames; n++) {
    const keyframe = sampleFrame(doc, n);
    let start = performance.now();
    const spec = keyframeScene(keyframe, size, undefined, undefined, await resolveLimit(keyframe, size));
    ms.still += performance.now() - start;
    const { channels } = await render(spec, complexPlotSchema.parse(keyframe.render).scale);
    start = performance.now();
    const video = await frameLevels(doc, n, spec);
    ms.levels += performance.now() - start;
    frames.push({
      spec,
      channels,
      colors: {
        own: colorsWith(spec, channels, spec.viewLevels),
        video: colorsWith(spec, channels, video),
        cycled: colorsWith(spec, channels, undefined),
      },
      levels: { ...(spec.viewLevels ? { own: spec.viewLevels } : {}), ...(video ? { video } : {}) },
    });
  }
  return { frames, ms };
}

const mean = (v: readonly number[]) => v.reduce((a, b) => a + b, 0) / v.length;

/** Each slower zoom with each mapping: the step frame by frame, and the palette's flicker. */
async function slowZooms(): Promise<string[]> {
  const lines = [
    '## Slower zooms: the palette fitted per frame, as the video fits it, and cycled',
    '',
    'Zooms into the same point with auto limits, as videos with many frames per keyframe play them. Each frame',
    'colored from the same counts three ways: fitted to its own levels (as a still of the frame is: "refit"),',
    'to the levels the video gives it (its own averaged with those of the frames around it, ' +
      '`scene/frameLevels.ts`: "video"),',
    'or cycled (`fit: "cycle"`). "step": as above, the mean color difference from the frame before. "flicker": the',
    "palette's part of the step, the frame's pixels colored with its levels against the levels of the frame",
    'before (the same counts); "noise": its part that is no steady drift, the levels against the mean of those',
    'of the frames before and after (`tests/support/paletteFlicker.ts`).',
    '',
  ];
  for (const zoom of SLOW) {
    const { frames, ms } = await zoomVideo(zoom);
    const factor = 10 ** ((zoom.from - zoom.to) / (zoom.frames - 1));
    const at = outward(factor, { width: zoom.width, height: zoom.height });
    const steps = { own: [] as number[], video: [] as number[], cycled: [] as number[] };
    const flicker = { own: [] as number[], video: [] as number[] };
    const rows: string[] = [];
    for (let n = 1; n < frames.length; n++) {
      const [a, b] = [frames[n]!, frames[n - 1]!];
      for (const way of ['own', 'video', 'cycled'] as const)
        steps[way].push(meanDiff(a.colors[way], b.colors[way], at));
      for (const way of ['own', 'video'] as const)
        flicker[way].push(paletteFlicker([b, a], [b.levels[way], a.levels[way]]));
      rows.push(
        `| ${Number(complexPlotSchema.parse(a.spec.keyframe.render).scale).toExponential(4)} | ${a.spec.iterations} | ` +
          `${steps.own.at(-1)!.toFixed(2)} | ${steps.video.at(-1)!.toFixed(2)} | ${steps.cycled.at(-1)!.toFixed(2)} | ` +
          `${flicker.own.at(-1)!.toFixed(2)} | ${flicker.video.at(-1)!.toFixed(2)} |`,
      );
    }
    const noise = {
      own: paletteJitter(
        frames,
        frames.map((f) => f.levels.own),
      ),
      video: paletteJitter(
        frames,
        frames.map((f) => f.levels.video),
      ),
    };
    lines.push(
      `### 1e${zoom.from} to 1e${zoom.to} in ${zoom.frames} frames of ${zoom.width}×${zoom.height} (×${factor.toFixed(3)} a frame)`,
      '',
      ...(zoom.rows
        ? [
            '| scale | auto limit | step refit | step video | step cycled | flicker refit | flicker video |',
            '| ---: | ---: | ---: | ---: | ---: | ---: | ---: |',
            ...rows,
            '',
          ]
        : []),
      `Mean step: refit ${mean(steps.own).toFixed(2)}, video ${mean(steps.video).toFixed(2)}, cycled ` +
        `${mean(steps.cycled).toFixed(2)}. Flicker: refit ${mean(flicker.own).toFixed(2)}, video ` +
        `${mean(flicker.video).toFixed(2)} (${((100 * mean(flicker.video)) / mean(flicker.own)).toFixed(0)} %); ` +
        `its noise: refit ${noise.own.toFixed(2)}, video ${noise.video.toFixed(2)} ` +
        `(${((100 * noise.video) / noise.own).toFixed(0)} %). CPU per frame, in order as the export goes: ` +
        `its still's scene (limit probe, own levels) ${(ms.still / frames.length).toFixed(0)} ms, the video's ` +
        `levels ${(ms.levels / frames.length).toFixed(0)} ms more (a neighbour sampled; the still's own ` +
        'levels are then often the neighbour sampling of the frames before, cached).',
      '',
    );
    console.log(lines.at(-2));
  }
  return lines;
}

async function main(): Promise<void> {
  const rows: string[] = [];
  const { scales, zoom } = zoomScales(FROM, TO, FRAMES);
  let last: { auto: Frame; higher: Frame } | undefined;
  let totals = { recolored: 0, same: 0, moved: 0, autoStep: 0, higherStep: 0, steps: 0 };
  for (const scale of scales) {
    const { spec: autoSpec, frame: a } = await autoFrame(scale);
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
      auto: meanDiff(a.colors, last.auto.colors, outward(zoom)),
      higher: meanDiff(h.colors, last.higher.colors, outward(zoom)),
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
        `${((100 * moved) / (WIDTH * HEIGHT)).toFixed(2)} % | ${recolored} | ${meanDiff(a.colors, h.colors).toFixed(2)} | ` +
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
    ...(await slowZooms()),
  ];
  writeFileSync(resolve(import.meta.dirname, 'limitColors.md'), lines.join('\n'));
  console.log(lines.slice(-2).join('\n'));
}

await main();
