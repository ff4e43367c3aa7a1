import type { ChaosDocument } from '../../document/schema.ts';
import type { BackendId } from '../../renderers/renderer.ts';
import type { EncoderFactory, FrameEncoder } from './encoders/encoder.ts';
import { createFrameRenderer, type FrameRenderer } from './frames.ts';
import { videoConfig, type VideoConfig, type VideoOverrides } from './videoConfig.ts';
import { EncoderChoiceError, VideoFailure } from './videoFailure.ts';

/**
 * Video export: every frame of the animation is sampled from the document (`sampleFrame`), rendered off
 * screen at the video's size and fed to an encoder: WebCodecs + mediabunny where the browser encodes the
 * codec, ffmpeg.wasm otherwise (and always for GIF). Encoders are imported only when an export starts.
 */
export type EncoderChoice = 'auto' | 'webcodecs' | 'ffmpeg';
export type EncoderName = FrameEncoder['name'];

export interface VideoProgress {
  readonly stage: 'rendering' | 'encoding';
  /** frames rendered so far */
  readonly frame: number;
  readonly frames: number;
  readonly elapsedMs: number;
  /** estimated time left, once a frame has been timed */
  readonly etaMs: number | undefined;
  readonly encoder: EncoderName;
}

export interface ExportVideoOptions extends VideoOverrides {
  readonly encoder?: EncoderChoice;
  readonly signal?: AbortSignal;
  readonly onProgress?: (progress: VideoProgress) => void;
  /** Render every frame before encoding starts, so encode time is measured alone (the benchmark). */
  readonly separateStages?: boolean;
  /** Replaces the frame source or the encoder (another renderer, a test's fakes). */
  readonly frameRenderer?: (doc: ChaosDocument, config: VideoConfig) => FrameRenderer;
  readonly encoderFactory?: EncoderFactory;
}

export interface VideoStats {
  readonly config: VideoConfig;
  readonly encoder: EncoderName;
  /** time spent rendering frames */
  readonly renderMs: number;
  /** time spent in the encoder (waiting on it, flushing, muxing), not overlapping rendering */
  readonly encodeMs: number;
  readonly ms: number;
  /** the backends that drew the frames (`settings.backend` chooses per frame, as for a still) */
  readonly backends: readonly BackendId[];
}

function aborted(signal: AbortSignal | undefined): Error {
  const reason: unknown = signal?.reason;
  return reason instanceof Error && reason.name === 'AbortError'
    ? reason
    : new DOMException('video export cancelled', 'AbortError');
}

async function openEncoder(config: VideoConfig, choice: EncoderChoice): Promise<FrameEncoder> {
  if (choice !== 'ffmpeg' && config.codec !== 'gif') {
    const { createWebCodecsEncoder, webCodecsSupports } = await import('./encoders/webcodecs.ts');
    if (await webCodecsSupports(config)) return createWebCodecsEncoder(config);
    if (choice === 'webcodecs') {
      throw new EncoderChoiceError(
        `This browser's WebCodecs cannot encode ${config.codec} at ${config.width}×${config.height}: ` +
          'choose the encoder auto or ffmpeg, or another size.',
      );
    }
  } else if (choice === 'webcodecs') {
    throw new EncoderChoiceError('WebCodecs has no GIF encoder: choose the encoder auto or ffmpeg.');
  }
  const { createFfmpegEncoder } = await import('./encoders/ffmpeg.ts');
  return createFfmpegEncoder(config);
}

export async function exportVideoWithStats(
  doc: ChaosDocument,
  opts: ExportVideoOptions = {},
): Promise<{ blob: Blob; stats: VideoStats }> {
  const { signal, onProgress } = opts;
  const config = videoConfig(doc, opts);
  if (signal?.aborted) throw aborted(signal);
  const start = performance.now();
  const frames = (opts.frameRenderer ?? createFrameRenderer)(doc, config);
  let encoder: FrameEncoder | undefined;
  // Cancel stops at once: the encoder is torn down from the abort event, not at the next frame.
  const onAbort = () => void encoder?.cancel();
  signal?.addEventListener('abort', onAbort);
  let renderMs = 0;
  let encodeMs = 0;
  try {
    const size = { width: config.width, height: config.height };
    // a failure says its stage and frame; an encoder choice that cannot work says so itself
    const staged = async <T>(stage: VideoFailure['stage'], frame: number, run: () => Promise<T>) => {
      try {
        return await run();
      } catch (error) {
        if (signal?.aborted || error instanceof EncoderChoiceError) throw error;
        throw new VideoFailure(stage, frame, size, error);
      }
    };
    encoder = await staged('encode', 0, () =>
      (opts.encoderFactory ?? ((c: VideoConfig) => openEncoder(c, opts.encoder ?? 'auto')))(config),
    );
    const name = encoder.name;
    if (signal?.aborted) throw aborted(signal);
    const report = (stage: VideoProgress['stage'], frame: number, etaMs: number | undefined) =>
      onProgress?.({
        stage,
        frame,
        frames: config.frames,
        elapsedMs: performance.now() - start,
        etaMs,
        encoder: name,
      });
    const eta = (done: number, stages: number) =>
      ((performance.now() - start) / done) * (config.frames * stages - done);
    const render = async (n: number) => {
      const t = performance.now();
      const rgba = await staged('render', n, () => frames.render(n, signal));
      renderMs += performance.now() - t;
      return rgba;
    };
    const encode = async (rgba: Uint8Array, n: number) => {
      if (signal?.aborted) throw aborted(signal);
      const t = performance.now();
      await staged('encode', n, () => encoder!.add(rgba, n));
      encodeMs += performance.now() - t;
    };
    if (opts.separateStages) {
      const all: Uint8Array[] = [];
      for (let n = 0; n < config.frames; n++) {
        all.push(await render(n));
        report('rendering', n + 1, eta(n + 1, 2));
      }
      for (let n = 0; n < config.frames; n++) {
        await encode(all[n]!, n);
        report('encoding', config.frames, eta(config.frames + n + 1, 2));
      }
    } else {
      for (let n = 0; n < config.frames; n++) {
        await encode(await render(n), n);
        report('rendering', n + 1, eta(n + 1, 1));
      }
    }
    const t = performance.now();
    const finishing = encoder;
    const blob = await staged('encode', config.frames - 1, () =>
      finishing.finish((fraction) => report('encoding', config.frames, fraction < 1 ? undefined : 0)),
    );
    encodeMs += performance.now() - t;
    if (signal?.aborted) throw aborted(signal);
    const backends = frames.backends ?? [];
    return {
      blob,
      stats: { config, encoder: name, renderMs, encodeMs, ms: performance.now() - start, backends },
    };
  } catch (error) {
    await encoder?.cancel();
    throw signal?.aborted ? aborted(signal) : error;
  } finally {
    signal?.removeEventListener('abort', onAbort);
    frames.dispose();
  }
}

/** The animation as a video file (MP4 by default; WebM or GIF by `format` or the document's codec). */
export async function exportVideo(doc: ChaosDocument, opts: ExportVideoOptions = {}): Promise<Blob> {
  return (await exportVideoWithStats(doc, opts)).blob;
}
