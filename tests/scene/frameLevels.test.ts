import { describe, expect, it } from 'vitest';
import { FIT_BINS } from '../../src/colorings/fit.ts';
import { sampleFrame, timeline } from '../../src/document/animation/timeline.ts';
import { parseDocument } from '../../src/document/document.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';
import { frameLevels, LEVELS_RADIUS, smoothLevels } from '../../src/scene/frameLevels.ts';
import {
  colorsWith,
  levelsApart,
  paletteFlicker,
  paletteJitter,
  referenceChannels,
} from '../support/paletteFlicker.ts';
import { SEAHORSE } from '../support/referenceCases.ts';
import { resolvedScene } from '../support/resolvedScene.ts';

const SIZE = { width: 32, height: 18 };

/** A zoom between two views in `frames` frames; `iterations` per keyframe (auto for both by default). */
function zoom(
  center: readonly [string, string],
  scales: readonly [string, string],
  frames: number,
  iterations: readonly [number | 'auto', number | 'auto'] = ['auto', 'auto'],
): ChaosDocument {
  const parsed = parseDocument({
    settings: { framesPerKeyframe: frames - 1, ...SIZE },
    keyframes: scales.map((scale, k) => ({
      fractal: { type: 'mandelbrot', iterations: iterations[k] },
      render: { method: 'complexPlot', center, scale },
    })),
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc;
}

/** Frame `n`'s levels in the video, from its scene as a still of it has it. */
async function levelsOf(doc: ChaosDocument, n: number): Promise<readonly number[] | undefined> {
  return frameLevels(doc, n, await resolvedScene(sampleFrame(doc, n), SIZE));
}

const rising = (levels: readonly number[]) =>
  levels.length === FIT_BINS + 1 &&
  levels.every(Number.isFinite) &&
  levels.every((level, k) => k === 0 || level >= levels[k - 1]!);

describe('frame levels', () => {
  it('keep a zoom video’s palette from flickering, and still follow the view', async () => {
    const doc = zoom(SEAHORSE, ['1e-3', '1e-5'], 73);
    const frames = await Promise.all(
      Array.from({ length: timeline(doc).frames }, async (_, n) => {
        // each frame as a still of its view: its own scene, its own levels
        const spec = await resolvedScene(sampleFrame(doc, n), SIZE);
        return { spec, channels: referenceChannels(spec), smoothed: await frameLevels(doc, n, spec) };
      }),
    );
    const own = frames.map((f) => f.spec.viewLevels);
    const smoothed = frames.map((f) => f.smoothed);
    expect(own.every((levels) => levels && rising(levels))).toBe(true);
    expect(smoothed.every((levels) => levels && rising(levels))).toBe(true);

    const refit = { flicker: paletteFlicker(frames, own), jitter: paletteJitter(frames, own) };
    const steady = { flicker: paletteFlicker(frames, smoothed), jitter: paletteJitter(frames, smoothed) };
    console.info(
      `palette step per frame (0–255): refit ${refit.flicker.toFixed(2)} (noise ${refit.jitter.toFixed(2)}), ` +
        `smoothed ${steady.flicker.toFixed(2)} (noise ${steady.jitter.toFixed(2)})`,
    );
    // what is left of the step is mostly the levels' drift as the view deepens; their noise all but goes
    expect(refit.flicker).toBeGreaterThan(8);
    expect(steady.flicker).toBeLessThan(0.8 * refit.flicker);
    expect(steady.jitter).toBeLessThan(0.2 * refit.jitter);

    // not frozen: the ends are their keyframes' stills, and every frame keeps close to its own fit
    const last = frames.length - 1;
    expect(smoothed[0]).toEqual(own[0]);
    expect(smoothed[last]).toEqual(own[last]);
    const span = levelsApart(own[0]!, own[last]!);
    expect(span).toBeGreaterThan(0.5);
    const apart = smoothed.map((levels, n) => levelsApart(levels!, own[n]!));
    expect(Math.max(...apart)).toBeLessThan(0.2 * span);
    expect(apart.reduce((a, b) => a + b, 0) / apart.length).toBeLessThan(0.05 * span);
  });

  it('leave a still its own levels, and a view that holds still its still’s', async () => {
    const still = zoom(SEAHORSE, ['1e-4', '1e-4'], 2);
    const single: ChaosDocument = { ...still, keyframes: still.keyframes.slice(0, 1) };
    const own = (await resolvedScene(single.keyframes[0]!, SIZE)).viewLevels;
    expect(own!.length).toBeGreaterThan(1);
    expect(await levelsOf(single, 0)).toEqual(own);
    const held = zoom(SEAHORSE, ['1e-4', '1e-4'], 2 * LEVELS_RADIUS);
    for (const n of [0, LEVELS_RADIUS, 2 * LEVELS_RADIUS - 1]) {
      const levels = await levelsOf(held, n);
      levels!.forEach((level, k) => expect(level).toBeCloseTo(own![k]!, 12));
    }
  });

  it('give no levels to a view with none, one level to a view of one count, steady ones across a jump of the limit', async () => {
    // every point of this zoom lies in the main cardioid: nothing escapes, and the coloring cycles
    const inside = zoom(['-0.1', '0'], ['0.01', '0.001'], 5);
    for (let n = 0; n < 5; n++) expect(await levelsOf(inside, n)).toBeUndefined();
    // far outside the set every point escapes at once: all one level, and colors that are numbers
    const outside = zoom(['10', '10'], ['0.01', '0.001'], 5);
    for (let n = 0; n < 5; n++) {
      const spec = await resolvedScene(sampleFrame(outside, n), SIZE);
      const levels = await frameLevels(outside, n, spec);
      expect(levels && rising(levels) && levels.every((level) => level === levels[0])).toBe(true);
      expect(colorsWith(spec, referenceChannels(spec), levels).every(Number.isFinite)).toBe(true);
    }
    // a fixed limit steps from 100 to 5000 halfway: the levels rise with it, finite and in order
    const jump = zoom(SEAHORSE, ['1e-3', '1e-4'], 9, [100, 5000]);
    const levels = await Promise.all(Array.from({ length: 9 }, (_, n) => levelsOf(jump, n)));
    expect(levels.every((l) => l && rising(l))).toBe(true);
    expect(levels[8]![FIT_BINS]!).toBeGreaterThan(levels[0]![FIT_BINS]!);
  });

  it('average a window of levels into rising, finite ones whatever its frames hold', () => {
    const flat = Array.from({ length: FIT_BINS + 1 }, () => 3);
    const ramp = (from: number) => Array.from({ length: FIT_BINS + 1 }, (_, k) => from + k / 4);
    const broken = ramp(2).map((level, k) => (k === 5 ? Number.NaN : level));
    const series = [
      ramp(1),
      undefined, // all interior
      flat, // all one count
      ramp(40), // the limit jumped
      broken,
      ramp(2),
    ];
    const usable = [ramp(1), flat, ramp(40), ramp(2)];
    for (let at = 0; at < series.length; at++) {
      const levels = smoothLevels(series, at);
      if (series[at] === undefined || series[at] === broken) expect(levels).toBeUndefined();
      else {
        expect(rising(levels!)).toBe(true);
        // a weighted mean: each level within the usable frames' own at that place
        levels!.forEach((level, k) => {
          expect(level).toBeGreaterThanOrEqual(Math.min(...usable.map((l) => l[k]!)) - 1e-12);
          expect(level).toBeLessThanOrEqual(Math.max(...usable.map((l) => l[k]!)) + 1e-12);
        });
      }
    }
    // a lone frame keeps its own levels exactly
    expect(smoothLevels([ramp(1)], 0)).toEqual(ramp(1));
  });
});
