import { sampleFrame } from '../../document/animation/timeline.ts';
import type { ChaosDocument } from '../../document/schema.ts';
import { df64Verdict, measuredAuto } from '../../renderers/autoChoice.ts';
import {
  autoMayPick,
  chooseBackend,
  df64CheckWanted,
  offscreenDispatcher,
  type AutoChoice,
} from '../../renderers/dispatch.ts';
import type { BackendId } from '../../renderers/renderer.ts';
import { resolveLimit } from '../../scene/resolveLimit.ts';
import { frameRaise } from '../../scene/limitRaise.ts';
import { frameLevels } from '../../scene/frameLevels.ts';
import { awaitsDevice, keyframeScene } from '../../scene/sceneSpec.ts';
import type { VideoConfig } from './videoConfig.ts';

/**
 * Renders the frames of an animation off screen at the video's size (never the window's), through a
 * dispatcher of their own (so a GPU scene gets its own context, freed when the export ends), each frame by
 * the backend the document's `settings.backend` gives its scene, as a still's would be.
 */
export interface FrameRenderer {
  /** RGBA8 rows from the top, width × height × 4 bytes. */
  render(frame: number, signal?: AbortSignal): Promise<Uint8Array>;
  /** the backends that drew the frames so far, in the order they were first used */
  readonly backends?: readonly BackendId[];
  /** Frees the GPU context at once (the export holds no GPU memory after this). */
  dispose(): void;
}

export function createFrameRenderer(doc: ChaosDocument, config: VideoConfig): FrameRenderer {
  const dispatcher = offscreenDispatcher();
  let disposed = false;
  const size = { width: config.width, height: config.height };
  const requested = doc.settings.backend;
  // auto's measurement, taken once per export, at the first frame it could give to WebGPU
  let auto: Promise<AutoChoice> | undefined;
  const backends: BackendId[] = [];
  const backendOf = async (spec: Parameters<typeof chooseBackend>[1]): Promise<BackendId> => {
    const measured = autoMayPick(requested, spec) ? await (auto ??= measuredAuto()) : undefined;
    const df64 = df64CheckWanted(requested, spec, measured) ? await df64Verdict() : undefined;
    const choice = chooseBackend(requested, spec, measured, df64);
    if ('error' in choice) throw new Error(`settings.backend: ${choice.error}`);
    if (!backends.includes(choice.backend)) backends.push(choice.backend);
    return choice.backend;
  };
  return {
    backends,
    async render(frame, signal) {
      if (disposed) throw new Error('the frame renderer was disposed');
      const keyframe = sampleFrame(doc, frame);
      // every interpolated frame chooses its own limit (a deep one's in a worker), raised by its own pixels
      const limit = await resolveLimit(keyframe, size, signal);
      let spec = keyframeScene(keyframe, size, dispatcher.device, undefined, limit);
      // a fitted palette reads the levels of the frame and those around it, so its colors do not flicker
      const levels = await frameLevels(doc, frame, spec, signal);
      if (levels) spec = keyframeScene(keyframe, size, dispatcher.device, levels, limit);
      const renderer = await dispatcher.renderer(await backendOf(spec));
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
