import { sampleFrame } from '../../document/animation/timeline.ts';
import type { ChaosDocument } from '../../document/schema.ts';
import { offscreenDispatcher } from '../../renderers/dispatch.ts';
import { resolveLimit } from '../../scene/resolveLimit.ts';
import { frameRaise } from '../../scene/limitRaise.ts';
import { frameLevels } from '../../scene/frameLevels.ts';
import { awaitsDevice, keyframeScene } from '../../scene/sceneSpec.ts';
import type { VideoConfig } from './videoConfig.ts';

/**
 * Renders the frames of an animation off screen at the video's size (never the window's), through a
 * dispatcher of their own (so a GPU scene gets its own context, freed when the export ends).
 */
export interface FrameRenderer {
  /** RGBA8 rows from the top, width × height × 4 bytes. */
  render(frame: number, signal?: AbortSignal): Promise<Uint8Array>;
  /** Frees the GPU context at once (the export holds no GPU memory after this). */
  dispose(): void;
}

export function createFrameRenderer(doc: ChaosDocument, config: VideoConfig): FrameRenderer {
  const dispatcher = offscreenDispatcher();
  let disposed = false;
  const size = { width: config.width, height: config.height };
  return {
    async render(frame, signal) {
      if (disposed) throw new Error('the frame renderer was disposed');
      const keyframe = sampleFrame(doc, frame);
      // every interpolated frame chooses its own limit (a deep one's in a worker), raised by its own pixels
      const limit = await resolveLimit(keyframe, size, signal);
      let spec = keyframeScene(keyframe, size, dispatcher.device, undefined, limit);
      // a fitted palette reads the levels of the frame and those around it, so its colors do not flicker
      const levels = await frameLevels(doc, frame, spec, signal);
      if (levels) spec = keyframeScene(keyframe, size, dispatcher.device, levels, limit);
      const renderer = await dispatcher.rendererFor(spec);
      if (awaitsDevice(spec)) spec = keyframeScene(keyframe, size, renderer.device, levels, limit);
      const raise = frameRaise(spec);
      const { pixels } = await renderer.renderPixels(spec, {
        ...(signal ? { signal } : {}),
        ...(raise ? { raise } : {}),
      });
      return pixels!;
    },
    dispose() {
      disposed = true;
      dispatcher.dispose();
    },
  };
}
