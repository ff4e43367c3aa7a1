import { describe, expect, it } from 'vitest';
import { censusOptions, limitStats, raiseByRendering, rawCensus } from '../../src/renderers/limitCensus.ts';
import type { PixelOptions } from '../../src/renderers/renderer.ts';
import { AUTO_LIMIT_CAP, type IterationChoice, type LimitCensus } from '../../src/scene/iterationLimit.ts';
import type { SceneSpec } from '../../src/scene/sceneSpec.ts';

const choice = (iterations: number, mode: 'auto' | 'fixed' = 'auto'): IterationChoice => ({
  mode,
  iterations,
  census: { points: 100, proven: 10, atLimit: 2 },
  capped: false,
});
const spec = (iterations: number, mode: 'auto' | 'fixed' = 'auto') =>
  ({ iterations, limit: choice(iterations, mode) }) as unknown as SceneSpec;

describe('what a backend tells of a frame’s limit', () => {
  it('counts raw channels whose count is below 0 as at the limit', () => {
    // [count, class, nu, trap] per pixel: escaped at 5, at the limit, escaped at 1, at the limit
    const pixels = new Float32Array([5, 0, 5.2, 0, -1, 1, -1, 0, 1, 0, 1.1, 0, -1, 1, -1, 0]);
    expect(rawCensus(pixels)).toEqual({ points: 4, proven: 0, atLimit: 2 });
  });

  it('reports the final spec’s limit with the frame’s census, the start only when raised', () => {
    const census: LimitCensus = { points: 1000, proven: 400, atLimit: 3 };
    expect(limitStats({ spec: spec(4000), census, raisedFrom: 1000 })).toEqual({
      limit: { mode: 'auto', iterations: 4000, census, capped: false },
      raisedFrom: 1000,
    });
    expect(limitStats({ spec: spec(700, 'fixed'), census })).toEqual({
      limit: { mode: 'fixed', iterations: 700, census, capped: false },
    });
    // auto at its cap with more than its share at the limit says so
    const stuck = { points: 1000, proven: 0, atLimit: 500 };
    expect(limitStats({ spec: spec(AUTO_LIMIT_CAP), census: stuck }).limit?.capped).toBe(true);
    expect(limitStats({ spec: spec(AUTO_LIMIT_CAP, 'fixed'), census: stuck }).limit?.capped).toBe(false);
    // no limit to tell (not an escape-time view)
    expect(limitStats({ spec: { iterations: 10 } as unknown as SceneSpec, census })).toEqual({});
  });

  it('raises by rendering each raised spec again until the raise is done', async () => {
    const rendered: number[] = [];
    // the frame's pixels at the limit halve with each doubling; the raise stops at 10
    const frame = await raiseByRendering(
      spec(1000),
      (census, at) => (census.atLimit > 10 ? spec(at.iterations * 2) : undefined),
      async (at) => {
        rendered.push(at.iterations);
        return { points: 1000, proven: 0, atLimit: 40_000 / at.iterations };
      },
    );
    expect(rendered).toEqual([1000, 2000, 4000]);
    expect(frame.spec.iterations).toBe(4000);
    expect(frame.census.atLimit).toBe(10);
    expect(frame.raisedFrom).toBe(1000);
    const unraised = await raiseByRendering(
      spec(1000),
      () => undefined,
      async () => ({
        points: 1,
        proven: 0,
        atLimit: 0,
      }),
    );
    expect(unraised.raisedFrom).toBeUndefined();
    expect(unraised.spec.iterations).toBe(1000);
  });

  it("counts a streamed export's channels with none of its callbacks", () => {
    const signal = new AbortController().signal;
    const streamed: PixelOptions = {
      signal,
      tileBudget: 5e6,
      onTile: () => undefined,
      onProgress: () => undefined,
      maxTileHeight: 64,
    };
    // an `onTile` would take the raw tiles and leave no pixels to count
    expect(censusOptions(streamed)).toEqual({ signal, tileBudget: 5e6 });
    expect(censusOptions({})).toEqual({});
  });
});
