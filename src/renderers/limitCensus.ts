import {
  AUTO_AT_LIMIT_SHARE,
  AUTO_LIMIT_CAP,
  atLimitShare,
  type IterationChoice,
  type LimitCensus,
} from '../scene/iterationLimit.ts';
import type { LimitRaise } from '../scene/limitRaise.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';
import type { RenderOptions, RenderStats } from './renderer.ts';

/**
 * What the backends tell of a frame's own limit (`RenderStats.limit`), and how a backend that cannot continue
 * a frame's pixels from their state honours `RenderOptions.raise`: it renders the frame's channels, takes
 * their census, and renders again at each raised limit.
 */

/** A frame's final spec after its raises, the census of its pixels there, and the limit it started at. */
export interface RaisedFrame {
  readonly spec: SceneSpec;
  readonly census: LimitCensus;
  readonly raisedFrom?: number;
}

/** The limit report of a frame: the final spec's limit with the census of its own pixels. */
export function limitStats(frame: RaisedFrame): Pick<RenderStats, 'limit' | 'raisedFrom'> {
  const choice = frame.spec.limit;
  if (!choice) return {};
  const limit: IterationChoice = {
    mode: choice.mode,
    iterations: frame.spec.iterations,
    census: frame.census,
    // auto ended at its cap with more than its share still at the limit
    capped:
      choice.mode === 'auto' &&
      frame.spec.iterations >= AUTO_LIMIT_CAP &&
      atLimitShare(frame.census) > AUTO_AT_LIMIT_SHARE,
  };
  return { limit, ...(frame.raisedFrom !== undefined ? { raisedFrom: frame.raisedFrom } : {}) };
}

/**
 * The census of raw channels (`[count, class, nu, trap]` per pixel): a count below 0 did not escape. The
 * channels do not tell a pixel proven bounded from one at the limit, so every such pixel counts at the
 * limit; a raise over interior points stops at its first fruitless doubling (`scene/limitRaise.ts`).
 */
export function rawCensus(pixels: Float32Array): LimitCensus {
  const points = pixels.length / 4;
  let atLimit = 0;
  for (let p = 0; p < points; p++) if (pixels[4 * p]! < 0) atLimit++;
  return { points, proven: 0, atLimit };
}

/**
 * Raises `spec` by rendering: `census` renders a spec and counts its pixels; each spec `raise` returns is
 * rendered again from the start, until it returns undefined.
 */
export async function raiseByRendering(
  spec: SceneSpec,
  raise: LimitRaise,
  census: (spec: SceneSpec) => Promise<LimitCensus>,
  from?: number,
): Promise<RaisedFrame> {
  let current = spec;
  let raisedFrom = from;
  for (;;) {
    const counted = await census(current);
    const next = raise(counted, current);
    if (!next) return { spec: current, census: counted, ...(raisedFrom !== undefined ? { raisedFrom } : {}) };
    raisedFrom ??= current.iterations;
    current = next;
  }
}

/**
 * The options of a render that only counts a frame's raw channels: its signal and tile budget, none of the
 * frame's own callbacks (a streamed export's `onTile` would take the channels and leave none to count).
 */
export function censusOptions(opts: RenderOptions): RenderOptions {
  return {
    ...(opts.signal ? { signal: opts.signal } : {}),
    ...(opts.tileBudget !== undefined ? { tileBudget: opts.tileBudget } : {}),
  };
}
