import { describe, expect, it } from 'vitest';
import { FIT_BINS } from '../../src/colorings/fit.ts';
import { parseDocument } from '../../src/document/document.ts';
import type { Keyframe } from '../../src/document/schema.ts';
import { deepChannels, type DeltaPasses } from '../../src/precision/pipeline/deepFrame.ts';
import type { IterationChoice } from '../../src/scene/iterationLimit.ts';
import { resolveLimit } from '../../src/scene/resolveLimit.ts';
import { coloringContext, keyframeScene, type SceneSpec } from '../../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../support/referenceCases.ts';

/**
 * The default coloring of a deep zoom (smooth, its palette fitted to the view) against the iteration limit:
 * each frame of a video computes its own levels, so a limit that rises between frames (auto) must not
 * recolor the pixels whose counts it did not change, and a view past double precision must still show its
 * counts. The frames are the CPU's double-delta perturbation, colored by the coloring's CPU reference.
 */
const SIZE = { width: 128, height: 72 };

const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

function seahorse(scale: string): Keyframe {
  const parsed = parseDocument({
    keyframes: [{ render: { method: 'complexPlot', center: SEAHORSE, scale } }],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc.keyframes[0]!;
}

/**
 * A frame's counts, continuous counts and colors (0–255 per channel) at the scene's limit, with the scene's
 * own levels.
 */
async function frame(spec: SceneSpec): Promise<{ counts: number[]; nus: number[]; colors: string[] }> {
  const { pixels } = await deepChannels(
    { plan: { ...spec.deep!, deltas: 'double' }, ...SIZE, keepTrap: false },
    noGpu,
  );
  const coloring = spec.coloring;
  const color = coloring.reference!(coloring.schema.parse(spec.keyframe.shader), coloringContext(spec));
  const counts: number[] = [];
  const nus: number[] = [];
  const colors: string[] = [];
  for (let k = 0; k < pixels.length; k += 4) {
    const ch = { count: pixels[k]!, cls: pixels[k + 1]!, nu: pixels[k + 2]!, trap: pixels[k + 3]! };
    counts.push(ch.count);
    nus.push(ch.nu);
    colors.push(
      color(ch, (k / 4) % SIZE.width, Math.floor(k / 4 / SIZE.width))
        .map((v) => Math.round(v * 255))
        .join(','),
    );
  }
  return { counts, nus, colors };
}

describe('the fitted palette of a deep zoom under a rising iteration limit', () => {
  it('keeps the colors of the pixels whose counts a doubled limit did not change', async () => {
    const keyframe = seahorse('1e-12');
    const chosen = (await resolveLimit(keyframe, SIZE))!;
    const doubled: IterationChoice = { ...chosen, iterations: 2 * chosen.iterations };
    const specs = [chosen, doubled].map((limit) =>
      keyframeScene(keyframe, SIZE, undefined, undefined, limit),
    );
    expect(specs.map((s) => s.iterations)).toEqual([chosen.iterations, 2 * chosen.iterations]);
    // each computes its own levels, as every frame of a video does
    expect(specs[0]!.viewLevels).toHaveLength(FIT_BINS + 1);
    const low = await frame(specs[0]!);
    const high = await frame(specs[1]!);
    // the coloring's inputs: a pixel whose count (and continuous count) the doubling left keeps its color
    let same = 0;
    let recolored = 0;
    low.counts.forEach((count, k) => {
      if (count !== high.counts[k] || low.nus[k] !== high.nus[k]) return;
      same++;
      if (low.colors[k] !== high.colors[k]) recolored++;
    });
    // the doubling let some pixels at the limit escape
    expect(same).toBeLessThan(low.counts.length);
    expect(same).toBeGreaterThan(0.95 * low.counts.length);
    expect(recolored).toBe(0);
  });

  it('shows the counts of a view past double precision in more than a few colors', async () => {
    const keyframe = seahorse('1e-20');
    const spec = keyframeScene(keyframe, SIZE, undefined, undefined, await resolveLimit(keyframe, SIZE));
    const { counts, colors } = await frame(spec);
    expect(new Set(counts).size).toBeGreaterThan(500);
    expect(new Set(colors).size).toBeGreaterThan(100);
  });
});
