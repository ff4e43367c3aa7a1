import type { RendererId } from '../plugins/types.ts';
import type { LimitReport } from '../scene/iterationLimit.ts';
import type { EncoderChoice, EncoderName, VideoProgress } from './video/exportVideo.ts';
import type { VideoFormat } from './video/videoConfig.ts';

/**
 * The contract of `render.html`: `window.chaosRender`, driven by the command line, the browser tests and
 * any other batch tool. Results are plain JSON (bytes travel as base64) so they cross `page.evaluate`.
 */

/** Overrides applied to the document before it is validated; each lands on the field it names. */
export interface RenderRequestOptions {
  /** index into `keyframes` (default 0) */
  readonly keyframe?: number;
  /** `settings.width` */
  readonly width?: number;
  /** `settings.height` */
  readonly height?: number;
  /** `keyframes[k].render.precision` */
  readonly precision?: string;
  /** `settings.backend` */
  readonly backend?: string;
  /**
   * Iterations per draw of a float32 escape-time view (raw channels and RGBA): the frame keeps each pixel's
   * state, and the same view asked again at a higher limit continues from it (`continuedFrom`).
   */
  readonly sliceIterations?: number;
}

export interface RenderFailure {
  readonly ok: false;
  /** one line naming the field or the problem, e.g. `keyframes[0].fractal.iterations: expected an integer ≥ 1` */
  readonly error: string;
}

export interface RenderInfo {
  readonly ok: true;
  readonly width: number;
  readonly height: number;
  /** the render itself (draws and read-back), without page start-up or encoding */
  readonly renderMs: number;
  /** shader compile and link time inside this render (0 when the program was cached) */
  readonly compileMs: number;
  readonly tiles: number;
  /** the limit this frame continued from (the same view's previous frame), when it did */
  readonly continuedFrom?: number;
  /** a raised frame continued from its kept state: the pixels its raises continued (`RenderStats`) */
  readonly resumedPixels?: number;
  /** the backend that actually drew ('webgl2', 'webgpu', 'canvas2d') */
  readonly backend: string;
  /** with backend `auto`: why it drew ("auto: webgpu, measured 0.70× webgl2") */
  readonly backendReason?: string;
  /** the precision actually used ('f32', ...) */
  readonly precision: string;
  readonly renderer: RendererId;
  readonly notices: readonly string[];
  /** perturbation renders: pixels the GPU marked unreliable and the CPU recomputed with double deltas */
  readonly corrected?: number;
  /** perturbation renders: where the time went */
  readonly deep?: DeepRenderInfo;
  /**
   * escape-time views: the iteration limit used (auto's choice or the fixed one) and the share of the
   * frame's own pixels at it (the probe's where the backend does not tell it); `raisedFrom`: the limit the
   * frame started at when its own pixels raised it; `decidedAt`: the size of the same view whose pixels
   * raised it, for a frame too large to continue its own (`scene/limitRaise.ts` `censusSize`)
   */
  readonly limit?: LimitReport & {
    readonly raisedFrom?: number;
    readonly decidedAt?: { readonly width: number; readonly height: number };
  };
}

export interface DeepRenderInfo {
  /** the reference orbit (worker), its length, and the BLA tables built from it */
  readonly referenceMs: number;
  readonly referenceLength: number;
  readonly blaMs: number;
  readonly blaLevels: number;
  /** the delta iteration (GPU passes or the CPU's worker pool) */
  readonly iterateMs: number;
  /** the CPU recomputation of the unreliable pixels */
  readonly correctMs: number;
  /** the coloring pass, and the GPU read-backs (the passes' channels, the colored image) */
  readonly colorMs: number;
  readonly readbackMs: number;
  /** the largest backward error of the counts, in pixels: each is the exact count of a point this close */
  readonly backwardMax: number;
}

export type RenderResult<T> = (RenderInfo & T) | RenderFailure;

export interface Base64Payload {
  readonly base64: string;
}

/** Options of `video`: the command line and browser tests export whole animations through it. */
export interface VideoRequestOptions {
  readonly format?: VideoFormat;
  readonly encoder?: EncoderChoice;
  /** video size (default: the document's resolution, or its width × height) */
  readonly width?: number;
  readonly height?: number;
  /** `settings.backend` for this export (default: the document's) */
  readonly backend?: string;
  /** render all frames before encoding, so `encodeMs` is the encoder's alone */
  readonly separateStages?: boolean;
  /** names the export, so `videoStatus(id)` can follow it and `cancelVideo(id)` stop it */
  readonly id?: string;
}

/** Where an export named by `id` stands: its last progress and how it ended. */
export interface VideoStatus {
  readonly state: 'running' | 'done' | 'cancelled' | 'failed';
  /** frames rendered so far */
  readonly frame: number;
  readonly frames: number;
  readonly stage: VideoProgress['stage'] | 'starting';
}

export type VideoResult =
  | {
      readonly ok: true;
      readonly base64: string;
      readonly mimeType: string;
      readonly format: VideoFormat;
      readonly encoder: EncoderName;
      readonly frames: number;
      readonly width: number;
      readonly height: number;
      readonly fps: number;
      readonly ms: number;
      readonly renderMs: number;
      readonly encodeMs: number;
      /** the backends that drew the frames (`settings.backend`, chosen per frame as for a still) */
      readonly backends: readonly string[];
    }
  | RenderFailure;

export interface ChaosRenderApi {
  readonly version: 1;
  /** PNG file bytes at the document's resolution (or the overrides'). */
  png(doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<Base64Payload>>;
  /**
   * The same PNG streamed: its bytes go, base64 in pieces of a few MB and in order, to `window[sink]`, which
   * is awaited before the next piece, so memory stays bounded at any size. `bytes`: the file's length.
   */
  pngTo(
    doc: unknown,
    sink: string,
    opts?: RenderRequestOptions,
  ): Promise<RenderResult<{ readonly bytes: number }>>;
  /** "Export data": little-endian float32, W×H×2 interleaved `[count, class]`, rows from the top. */
  raw(doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<Base64Payload>>;
  /** RGBA8 pixels, rows from the top (what the PNG holds, undecoded). */
  rgba(doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<Base64Payload>>;
  /** Little-endian float32, W×H×4 `[count, class, nu, trap]`, rows from the top. */
  channels(doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<Base64Payload>>;
  /** SVG text of a line drawing (render method `draw`). */
  svg(doc: unknown, opts?: RenderRequestOptions): Promise<RenderResult<{ readonly svg: string }>>;
  /** The whole animation as a video file (`video/videoRequest.ts` serves it). */
  video(doc: unknown, opts?: VideoRequestOptions): Promise<VideoResult>;
  /** Progress and outcome of the export started with `{ id }` (undefined for an unknown id). */
  videoStatus(id: string): VideoStatus | undefined;
  /** Stops the export started with `{ id }` at once and frees it; false when none of that id runs. */
  cancelVideo(id: string): boolean;
}

declare global {
  interface Window {
    /** Set by `render.html` once the page is ready to take requests. */
    chaosRender?: ChaosRenderApi;
  }
}
