import { pixelToPoint } from '../../src/core/pixelContract.ts';
import type { EscapeChannels } from '../../src/plugins/types.ts';
import { complexPlotSchema } from '../../src/renderMethods/complexPlot.ts';
import { coloringContext, type SceneSpec } from '../../src/scene/sceneSpec.ts';

/**
 * How much a fitted palette makes a video flicker: the mean color difference (0–255 per channel) between a
 * frame's pixels colored with its own levels and with the levels of the frame before, the counts being the
 * same. It is the palette's part of the change from one frame to the next, apart from what the view shows:
 * a steady drift of the levels as the view zooms counts in it, and noise in them on top (`paletteJitter`).
 */

/** A scene's view at its size by its fractal's CPU reference, in double precision, row by row. */
export function referenceChannels(spec: SceneSpec): EscapeChannels[] {
  if (spec.fractal.kind !== 'escape') throw new Error(`${spec.fractal.id} is not an escape-time fractal`);
  const fractal = spec.fractal;
  const at = fractal.reference(
    fractal.withLimit(fractal.schema.parse(spec.keyframe.fractal), spec.iterations),
    {
      needs: spec.coloring.needs,
    },
  );
  const view = complexPlotSchema.parse(spec.keyframe.render);
  const center: [number, number] = [Number(view.center[0]), Number(view.center[1])];
  const channels: EscapeChannels[] = [];
  for (let j = 0; j < spec.height; j++)
    for (let i = 0; i < spec.width; i++)
      channels.push(
        at(...pixelToPoint(i, j, spec.width, spec.height, center, Number(view.scale), view.rotation)),
      );
  return channels;
}

/** RGB 0–255 of `channels` by the scene's coloring (its CPU reference) with its palette fitted to `levels`. */
export function colorsWith(
  spec: SceneSpec,
  channels: readonly EscapeChannels[],
  levels: readonly number[] | undefined,
): Float64Array {
  const color = spec.coloring.reference!(
    spec.coloring.schema.parse(spec.keyframe.shader),
    coloringContext({ iterations: spec.iterations, ...(levels ? { viewLevels: levels } : {}) }),
  );
  const out = new Float64Array(3 * channels.length);
  channels.forEach((ch, k) =>
    color(ch, k % spec.width, Math.floor(k / spec.width)).forEach((v, c) => (out[3 * k + c] = 255 * v)),
  );
  return out;
}

/** The mean color difference, 0–255 per channel, of a frame's `channels` colored with `levels` and `before`. */
export function paletteStep(
  spec: SceneSpec,
  channels: readonly EscapeChannels[],
  levels: readonly number[] | undefined,
  before: readonly number[] | undefined,
): number {
  const a = colorsWith(spec, channels, levels);
  const b = colorsWith(spec, channels, before);
  let sum = 0;
  for (let k = 0; k < a.length; k++) sum += Math.abs(a[k]! - b[k]!);
  return sum / a.length;
}

/** The mean `paletteStep` over a video's frames after the first: `levels[n]` colors frame n. */
export function paletteFlicker(
  frames: readonly { readonly spec: SceneSpec; readonly channels: readonly EscapeChannels[] }[],
  levels: readonly (readonly number[] | undefined)[],
): number {
  let sum = 0;
  for (let n = 1; n < frames.length; n++)
    sum += paletteStep(frames[n]!.spec, frames[n]!.channels, levels[n], levels[n - 1]);
  return sum / Math.max(1, frames.length - 1);
}

/**
 * The noise in `paletteFlicker`: frame n colored with `levels[n]` against the mean of its neighbours' levels,
 * which a steady drift of the levels meets exactly; over the frames that have both neighbours.
 */
export function paletteJitter(
  frames: readonly { readonly spec: SceneSpec; readonly channels: readonly EscapeChannels[] }[],
  levels: readonly (readonly number[] | undefined)[],
): number {
  let sum = 0;
  for (let n = 1; n + 1 < frames.length; n++) {
    const [before, after] = [levels[n - 1], levels[n + 1]];
    const between = before && after ? before.map((level, k) => (level + after[k]!) / 2) : undefined;
    sum += paletteStep(frames[n]!.spec, frames[n]!.channels, levels[n], between);
  }
  return sum / Math.max(1, frames.length - 2);
}

/** Mean absolute difference of two level sets, in the log counts they are. */
export function levelsApart(a: readonly number[], b: readonly number[]): number {
  return a.reduce((sum, level, k) => sum + Math.abs(level - b[k]!), 0) / a.length;
}
