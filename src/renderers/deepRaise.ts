import type { DeepChannels, DeepOptions, DeltaPasses, PixelCensus } from '../precision/pipeline/deepFrame.ts';
import type { IterationChoice } from '../scene/iterationLimit.ts';
import type { LimitRaise } from '../scene/limitRaise.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';

/** A deep frame's channels with the limit they ended at and the census of their own pixels. */
export interface LimitedChannels extends DeepChannels {
  readonly limit?: IterationChoice;
}

/**
 * `RenderOptions.raise` in the deep pipeline's terms (`DeepOptions.raiseLimit`): each census goes to the
 * caller's raise with the spec it is of; a returned spec's plan continues the frame, with the backend's
 * delta passes for its program (`passes`). `spec` is the spec the frame ended at, which colors it.
 */
export interface DeepLimitRaise {
  readonly options: Pick<DeepOptions, 'raiseLimit'>;
  readonly spec: SceneSpec;
  /** the channels with the final spec's limit and their census */
  limited(channels: DeepChannels): LimitedChannels;
}

export function deepLimitRaise(
  spec: SceneSpec,
  raise: LimitRaise | undefined,
  passes: (spec: SceneSpec) => DeltaPasses,
): DeepLimitRaise {
  let current = spec;
  const raiseLimit = (census: PixelCensus) => {
    const next = raise?.(census, current);
    if (!next?.deep) return undefined;
    current = next;
    return { plan: next.deep, gpu: passes(next) };
  };
  return {
    options: raise && spec.limit ? { raiseLimit } : {},
    get spec() {
      return current;
    },
    limited(channels) {
      const limit = current.limit;
      return limit ? { ...channels, limit: { ...limit, census: channels.census } } : channels;
    },
  };
}
