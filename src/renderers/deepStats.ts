import type { LimitedChannels } from './deepRaise.ts';
import type { RenderStats } from './renderer.ts';

/**
 * The render stats of a deep frame, the coloring pass's time and the image's read-back added, with the
 * limit it ended at where it has one (`deepRaise.ts`).
 */
export function deepRenderStats(channels: LimitedChannels, colorMs: number, readbackMs: number): RenderStats {
  return {
    ...(channels.limit ? { limit: channels.limit } : {}),
    ...(channels.raisedFrom !== undefined ? { raisedFrom: channels.raisedFrom } : {}),
    ...(channels.stats.resumed !== undefined ? { resumedPixels: channels.stats.resumed } : {}),
    ms: channels.ms + colorMs + readbackMs,
    compileMs: channels.compileMs,
    tiles: channels.draws,
    deep: { ...channels.stats, colorMs, readbackMs: channels.stats.readbackMs + readbackMs },
  };
}
