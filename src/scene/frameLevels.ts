import { throwIfAborted, yieldToBrowser } from '../core/work.ts';
import { sampleFrame, timeline } from '../document/animation/timeline.ts';
import type { ChaosDocument, Keyframe } from '../document/schema.ts';
import type { ViewSize } from '../plugins/types.ts';
import { fractals } from '../registry/registry.ts';
import { AUTO_LIMIT_CAP, type IterationChoice } from './iterationLimit.ts';
import { keyframeScene, type SceneSpec } from './sceneSpec.ts';

/**
 * The count levels of an animation's frame, for a coloring that fits its palette to the view: the frame's
 * own levels (`scene/viewLevels.ts`, which samples the view on a coarse grid) averaged with those of the
 * frames around it. A frame's own levels are noisy, above all their top, which only the grid's few highest
 * points decide; refitted every frame, the palette would shift by that noise from one frame to the next and
 * the colors flicker. The average is over a window centred on the frame, in the levels' own log-count
 * space, so the palette still follows the view: a steady drift of the levels passes through a centred window
 * unchanged. Near the animation's ends the window narrows to stay centred, and the first and last frames
 * keep their own levels: a video starts and ends on the stills of its first and last keyframes.
 *
 * A neighbour's levels are sampled without choosing its limit, so a frame costs one sampling more than its
 * still, not a probe per neighbour: at its fixed limit, or for auto as far as the sampling's work allows. A
 * deep auto limit is sampled that far anyway, and a shallower one leaves so few points running that the
 * levels, whose top leaves out the view's highest share (`FIT_TOP_SHARE`), barely see them escape further.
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
 * The levels of frame `at` of a series of frames' levels: their weighted mean over the window centred on it
 * (as wide as the series allows on both sides), of the frames that have levels. Undefined where the frame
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

/** A neighbour's limit as its levels are sampled at (see above); undefined for a fractal with none. */
function unprobedLimit(keyframe: Keyframe): IterationChoice | undefined {
  const fractal = fractals.require(keyframe.fractal.type);
  if (fractal.kind !== 'escape') return undefined;
  const requested = fractal.iterations(fractal.schema.parse(keyframe.fractal));
  const census = { points: 0, proven: 0, atLimit: 0 };
  return requested === 'auto'
    ? { mode: 'auto', iterations: AUTO_LIMIT_CAP, census, capped: false }
    : { mode: 'fixed', iterations: requested, census, capped: false };
}

/** Neighbours' levels, kept per document and size: a frame is the neighbour of the frames around it. */
const neighbours = new WeakMap<ChaosDocument, Map<string, Map<number, Levels | undefined>>>();

function neighboursOf(doc: ChaosDocument, size: ViewSize): Map<number, Levels | undefined> {
  let sizes = neighbours.get(doc);
  if (!sizes) neighbours.set(doc, (sizes = new Map()));
  const key = `${size.width}x${size.height}`;
  let frames = sizes.get(key);
  if (!frames) sizes.set(key, (frames = new Map()));
  return frames;
}

/**
 * The levels frame `frame` of the document's animation is colored with, from `spec`, the frame's scene as a
 * still of it has it (its own levels, or none: then undefined). Each neighbour not sampled before is one
 * sampling on this thread, with a turn for the page after it; rejects with `RenderAborted` once `signal`
 * fires.
 */
export async function frameLevels(
  doc: ChaosDocument,
  frame: number,
  spec: SceneSpec,
  signal?: AbortSignal,
): Promise<Levels | undefined> {
  const own = spec.viewLevels;
  if (!own) return undefined;
  const last = timeline(doc).frames - 1;
  const at = Math.min(Math.max(Math.round(frame), 0), last);
  const radius = Math.min(LEVELS_RADIUS, at, last - at);
  const size = { width: spec.width, height: spec.height };
  const known = neighboursOf(doc, size);
  const series: (Levels | undefined)[] = [];
  for (let f = at - radius; f <= at + radius; f++) {
    if (f !== at && !known.has(f)) {
      const keyframe = sampleFrame(doc, f);
      known.set(f, keyframeScene(keyframe, size, undefined, undefined, unprobedLimit(keyframe)).viewLevels);
      await yieldToBrowser();
      throwIfAborted(signal, 'frame levels');
    }
    series.push(f === at ? own : known.get(f));
  }
  return smoothLevels(series, radius);
}
