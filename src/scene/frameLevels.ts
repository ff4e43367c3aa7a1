import { sampleFrame, timeline } from '../document/animation/timeline.ts';
import type { ChaosDocument } from '../document/schema.ts';
import type { ViewSize } from '../plugins/types.ts';
import { resolveLimit } from './resolveLimit.ts';
import { keyframeScene } from './sceneSpec.ts';

/**
 * The count levels of an animation's frame, for a coloring that fits its palette to the view: each frame's
 * own levels (`scene/viewLevels.ts`, which samples the view on a coarse grid) averaged with its neighbours'.
 * A frame's own levels are noisy, above all their top, which only the grid's few highest points decide;
 * refitted every frame, the palette would shift by that noise from one frame to the next and the colors
 * flicker. The average is over a window centred on the frame, in the levels' own log-count space, so the
 * palette still follows the view: a steady drift of the levels passes through a centred window unchanged.
 * Near the animation's ends the window narrows to stay centred, and the first and last frames keep their own
 * levels: a video starts and ends on the stills of its first and last keyframes.
 *
 * Pure: the same document, frame and size always give the same levels, so the video export, the command
 * line and the app's playback agree. A still (a one-frame animation) keeps the levels of its own view.
 */

/** Frames on each side of a frame that its levels are averaged with. */
export const LEVELS_RADIUS = 8;
/** Width of the average's Gaussian weights, in frames: the window's far ends weigh about a hundredth. */
const LEVELS_SIGMA = LEVELS_RADIUS / 3;

type Levels = readonly number[];

/**
 * The levels of frame `at` of a series of frames' own levels: their weighted mean over the window centred on
 * it (as wide as the series allows on both sides), of the frames that have levels. Undefined where the frame
 * has none of its own (nothing of its view escaped, or doubles no longer resolve it: its coloring cycles, as
 * a still of the view would).
 */
export function smoothLevels(series: readonly (Levels | undefined)[], at: number): Levels | undefined {
  const own = series[at];
  const usable = (levels: Levels | undefined): levels is Levels =>
    levels !== undefined && levels.length === own?.length && levels.every(Number.isFinite);
  if (!usable(own)) return undefined;
  const sum = new Array<number>(own.length).fill(0);
  let weights = 0;
  const radius = Math.min(LEVELS_RADIUS, at, series.length - 1 - at);
  for (let f = at - radius; f <= at + radius; f++) {
    const levels = series[f];
    if (!usable(levels)) continue;
    const w = Math.exp(-0.5 * ((f - at) / LEVELS_SIGMA) ** 2);
    weights += w;
    levels.forEach((level, k) => (sum[k]! += w * level));
  }
  // quantiles rise, and so does any weighted mean of rising series; the frame's own weight is 1
  return sum.map((s) => s / weights);
}

/** Each frame's own levels, kept per document and size: a frame is the neighbour of the next ones. */
const ownLevels = new WeakMap<ChaosDocument, Map<string, Map<number, Levels | undefined>>>();

function framesOf(doc: ChaosDocument, size: ViewSize): Map<number, Levels | undefined> {
  let sizes = ownLevels.get(doc);
  if (!sizes) ownLevels.set(doc, (sizes = new Map()));
  const key = `${size.width}x${size.height}`;
  let frames = sizes.get(key);
  if (!frames) sizes.set(key, (frames = new Map()));
  return frames;
}

/**
 * A frame's own levels: those of its scene at the limit it renders with, as a still of the frame would have
 * them (a limit whose probe runs apart is resolved first, as the frame's own render does).
 */
async function frameOwnLevels(
  doc: ChaosDocument,
  frame: number,
  size: ViewSize,
  signal?: AbortSignal,
): Promise<Levels | undefined> {
  const frames = framesOf(doc, size);
  if (frames.has(frame)) return frames.get(frame);
  const keyframe = sampleFrame(doc, frame);
  const levels = keyframeScene(
    keyframe,
    size,
    undefined,
    undefined,
    await resolveLimit(keyframe, size, signal),
  ).viewLevels;
  frames.set(frame, levels);
  return levels;
}

/**
 * The levels frame `frame` of the document's animation is colored with at output size `size`; undefined
 * where its coloring does not fit the view, or its view gives no levels. Rejects with `RenderAborted` once
 * `signal` fires.
 */
export async function frameLevels(
  doc: ChaosDocument,
  frame: number,
  size: ViewSize,
  signal?: AbortSignal,
): Promise<Levels | undefined> {
  const last = timeline(doc).frames - 1;
  const at = Math.min(Math.max(Math.round(frame), 0), last);
  const own = await frameOwnLevels(doc, at, size, signal);
  if (!own) return undefined;
  const radius = Math.min(LEVELS_RADIUS, at, last - at);
  const series: (Levels | undefined)[] = [];
  for (let f = at - radius; f <= at + radius; f++)
    series.push(f === at ? own : await frameOwnLevels(doc, f, size, signal));
  return smoothLevels(series, radius);
}
