/**
 * `npm run bench:limits`: what `iterations: "auto"` costs and buys, in one browser run. (1) The full view
 * with auto against the fixed 1000 it replaces, alternating, wall time of the page's whole request (scene
 * spec with its probe, draws, encoding). (2) A 30-frame zoom from the full view to 1e-20 at the seahorse
 * point with auto against the same zoom with hand-picked limits per keyframe, with the share of each auto
 * frame's probe points (not proven interior) at the limit, and the limit each frame ended at with the share
 * of its own pixels at it (the render page's result, where the backend raises from the frame's pixels).
 * The section sits between `<!-- limits -->`.
 */
import { join } from 'node:path';
import type { Page } from 'playwright';
import { ROOT, withRenderPage } from '../cli/app.ts';
import { parseDocument } from '../src/document/document.ts';
import { sampleFrame, timeline } from '../src/document/animation/timeline.ts';
import { atLimitShare } from '../src/scene/iterationLimit.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';
import { pixelToPoint } from '../src/core/pixelContract.ts';
import type { Keyframe } from '../src/document/schema.ts';
import { fractals } from '../src/registry/registry.ts';
import { complexPlotSchema } from '../src/renderMethods/complexPlot.ts';
import { writeSection } from './results.ts';
import { resolvedScene } from '../tests/support/resolvedScene.ts';

const ROUNDS = 9;
const FULL = { center: ['-0.5', '0'], scale: '3' };
/** The zoom's keyframes, and the limits a user who checked each segment's deepest frame would type. */
const ZOOM = [
  { scale: '3', iterations: 1000 },
  { scale: '1e-4', iterations: 2000 },
  { scale: '1e-8', iterations: 5000 },
  { scale: '1e-12', iterations: 8000 },
  { scale: '1e-16', iterations: 14_000 },
  { scale: '1e-20', iterations: 20_000 },
];
const FRAMES_PER_KEYFRAME = 6;

function fullView(iterations: number | 'auto') {
  return {
    settings: { width: 640, height: 360 },
    keyframes: [{ fractal: { type: 'mandelbrot', iterations }, render: { method: 'complexPlot', ...FULL } }],
  };
}

function zoom(auto: boolean) {
  return {
    settings: {
      width: 320,
      height: 180,
      fps: 30,
      framesPerKeyframe: FRAMES_PER_KEYFRAME,
      bitrate: 2_000_000,
    },
    keyframes: ZOOM.map((k) => ({
      fractal: { type: 'mandelbrot', iterations: auto ? 'auto' : k.iterations },
      render: { method: 'complexPlot', center: [...SEAHORSE], scale: k.scale },
    })),
  };
}

async function pngMs(page: Page, doc: unknown): Promise<number> {
  return page.evaluate(async (d) => {
    const start = performance.now();
    const result = await window.chaosRender!.png(d, {});
    if (!result.ok) throw new Error(result.error);
    return performance.now() - start;
  }, doc);
}

async function videoMs(page: Page, doc: unknown): Promise<{ ms: number; frames: number }> {
  return page.evaluate(async (d) => {
    const result = await window.chaosRender!.video(JSON.stringify(d), {
      encoder: 'webcodecs',
      separateStages: true,
    });
    if (!result.ok) throw new Error(result.error);
    return { ms: result.renderMs, frames: result.frames };
  }, doc);
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)]!;

interface FrameLimit {
  readonly iterations: number;
  readonly atLimit: number;
  readonly raisedFrom?: number;
}

/** Each frame of the auto zoom rendered alone by the render page: the limit it ended at and its pixels' share. */
async function imageLimits(page: Page): Promise<FrameLimit[]> {
  const parsed = parseDocument(zoom(true));
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const doc = parsed.doc;
  const limits: FrameLimit[] = [];
  for (let frame = 0; frame < timeline(doc).frames; frame++) {
    const single = { settings: doc.settings, keyframes: [sampleFrame(doc, frame)] };
    const limit = await page.evaluate(async (d) => {
      const result = await window.chaosRender!.rgba(d, {});
      if (!result.ok) throw new Error(result.error);
      return result.limit;
    }, JSON.stringify(single));
    if (!limit) throw new Error(`frame ${frame}: no limit reported`);
    limits.push(limit);
  }
  return limits;
}

/** The independent check's grid and how far past a frame's limit it iterates. */
const CHECK = { columns: 32, rows: 18, factor: 50, most: 300_000 };

/**
 * Of a frame's points on a grid of its own that escape within `CHECK.factor` times its limit, the share that
 * escape only past the limit: the non-interior pixels a frame leaves at its limit. Doubles only (shallow frames).
 */
function escapingPastLimit(keyframe: Keyframe, limit: number): number | undefined {
  const render = complexPlotSchema.parse(keyframe.render);
  const scale = Number(render.scale);
  if (!(scale > 1e-12)) return undefined;
  const fractal = fractals.require('mandelbrot');
  if (fractal.kind !== 'escape') return undefined;
  const params = fractal.schema.parse({
    type: 'mandelbrot',
    iterations: Math.min(CHECK.most, CHECK.factor * limit),
  });
  const at = fractal.reference(params, { needs: [] });
  const center = [Number(render.center[0]), Number(render.center[1])] as const;
  let escaping = 0;
  let past = 0;
  for (let j = 0; j < CHECK.rows; j++)
    for (let i = 0; i < CHECK.columns; i++) {
      const count = at(...pixelToPoint(i, j, CHECK.columns, CHECK.rows, center, scale, 0)).count;
      if (count >= 0) escaping++;
      if (count > limit) past++;
    }
  return escaping ? past / escaping : 0;
}

/** Each auto frame's limit and the share of its probe points at it, as the scene spec chose them. */
async function autoFrames() {
  const parsed = parseDocument(zoom(true));
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const doc = parsed.doc;
  const frames = [];
  for (let frame = 0; frame < timeline(doc).frames; frame++) {
    const keyframe = sampleFrame(doc, frame);
    const spec = await resolvedScene(keyframe, { width: 320, height: 180 });
    const past = atLimitShare(spec.limit!.census) > 0.01 ? escapingPastLimit(keyframe, spec.iterations) : 0;
    frames.push({ frame, scale: spec.keyframe.render.scale, limit: spec.limit!, past });
  }
  return frames;
}

async function main(): Promise<void> {
  const { full, video, images } = await withRenderPage(async (page) => {
    const full = { auto: [] as number[], fixed: [] as number[] };
    await pngMs(page, fullView(1000)); // warm-up: programs compiled, renderer started
    for (let r = 0; r < ROUNDS; r++) {
      full.fixed.push(await pngMs(page, fullView(1000)));
      full.auto.push(await pngMs(page, fullView('auto')));
    }
    const video = { hand: await videoMs(page, zoom(false)), auto: await videoMs(page, zoom(true)) };
    return { full, video, images: await imageLimits(page) };
  });
  const frames = await autoFrames();
  const worst = Math.max(...frames.map((f) => atLimitShare(f.limit.census)));
  const worstPast = Math.max(...frames.map((f) => f.past ?? 0));
  const worstImage = Math.max(...images.map((l) => l.atLimit));
  const fullRatio = median(full.auto) / median(full.fixed);
  const videoRatio = video.auto.ms / video.hand.ms;
  const frameRows = frames
    .filter(
      (f) =>
        f.frame % 3 === 0 ||
        f.frame === frames.length - 1 ||
        (f.past ?? 0) > 0.01 ||
        images[f.frame]!.raisedFrom !== undefined,
    )
    .map((f) => {
      const image = images[f.frame]!;
      const raised = image.raisedFrom !== undefined ? ` (raised from ${image.raisedFrom})` : '';
      return (
        `| ${f.frame} | ${Number(f.scale).toExponential(1)} | ${f.limit.iterations} | ` +
        `${(atLimitShare(f.limit.census) * 100).toFixed(1)} % | ` +
        `${f.past === undefined ? '–' : `${(f.past * 100).toFixed(1)} %`} | ` +
        `${image.iterations}${raised} | ${(image.atLimit * 100).toFixed(1)} % |`
      );
    })
    .join('\n');
  writeSection(
    join(ROOT, 'bench/results.md'),
    'limits',
    `## Iteration limits that follow the view (\`npm run bench:limits\`)

Run ${new Date().toISOString()}, one browser run, SwiftShader.

Full view (center −0.5, height 3), 640×360 PNG, whole request (scene spec with auto's probe, draws, encoding),
median of ${ROUNDS} alternating runs after a warm-up: fixed 1000 ${median(full.fixed).toFixed(0)} ms, auto
${median(full.auto).toFixed(0)} ms: **auto / fixed = ${fullRatio.toFixed(2)}** (target ≤ 1.1).

Zoom from height 3 to 1e-20 at the seahorse point, ${video.auto.frames} frames at 320×180 (keyframes at heights
${ZOOM.map((k) => k.scale).join(', ')}), frame render time: hand-picked limits per keyframe
(${ZOOM.map((k) => k.iterations).join(', ')}) ${video.hand.ms.toFixed(0)} ms, auto ${video.auto.ms.toFixed(0)} ms:
**auto / hand-picked = ${videoRatio.toFixed(2)}** (target ≤ 1.5). The most of any auto frame's probe points at its
limit: ${(worst * 100).toFixed(1)} %; those are points the probe has not proven interior, and most of them are
interior. Where that exceeds 1 % (and doubles resolve the frame), a ${CHECK.columns}×${CHECK.rows} grid of the frame's
own, iterated to ${CHECK.factor}× its limit (at most ${CHECK.most}), gives the share of its escaping points that escape
only past the limit: at most ${(worstPast * 100).toFixed(1)} % (target ≤ 1 % of the non-interior pixels). Each frame
rendered alone (the render page's rgba request, 320×180) ends at the limit in the last columns, raised where its own pixels
asked for it, with the share of its pixels not proven interior still at that limit: at most
${(worstImage * 100).toFixed(1)} % (the probe's share where a backend does not count the frame's pixels).

| frame | height | auto limit | probe points at the limit | escaping points past the limit | frame's limit | frame's pixels at it |
|---|---|---|---|---|---|---|
${frameRows}`,
  );
  console.log(
    `full view auto/fixed ${fullRatio.toFixed(2)}, zoom auto/hand ${videoRatio.toFixed(2)}, worst ${worst}`,
  );
}

await main();
