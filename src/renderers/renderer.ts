import type { DeviceProfile } from '../precision/choose.ts';
import type { DeepStats } from '../precision/pipeline/deepFrame.ts';
import type { IterationChoice } from '../scene/iterationLimit.ts';
import type { LimitRaise } from '../scene/limitRaise.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';
import type { TileRect } from './tiles.ts';

/**
 * The one seam between what to draw and how: every caller (the view, thumbnails, PNG/raw export, video
 * frames, the command line's page) holds a `Renderer` from the dispatcher (`dispatch.ts`), never a concrete
 * backend. A backend draws scene specs; it reads nothing of the document.
 */
export type BackendId = 'webgl2' | 'webgpu' | 'canvas2d';

export interface RenderOptions {
  readonly signal?: AbortSignal;
  readonly onProgress?: (done: number, total: number) => void;
  /** a frame drawn in passes that refine it (a deep view on screen): as each starts, 1-based */
  readonly onPass?: (pass: number, passes: number) => void;
  /** pixel-iterations per draw (see `planTiles`) */
  readonly tileBudget?: number;
  /**
   * Iterations per draw where the backend can cut the escape loop (`webgl2/slices.ts`): such a frame keeps
   * its pixels' state, and the same view at a higher limit continues from it. Absent: cut only where the
   * tile budget demands it.
   */
  readonly sliceIterations?: number;
  /**
   * Raises an auto limit from the frame's own pixels (`scene/limitRaise.ts`): once a frame of an escape-time
   * spec with a `limit` is done, the backend passes the census its pixels leave; a returned spec (the same
   * view at a higher limit) continues the frame, the pixels that reached the limit going on from their
   * saved state while the others keep their counts, until the callback returns undefined.
   */
  readonly raise?: LimitRaise;
  /**
   * The canvas already shows this spec's picture (the app's quick first frame): a backend that draws the
   * frame again to count its pixels and raise its limit shows only the finished picture, not each tile as
   * it lands. On screen, each frame the page presents waits for the draws in flight, and a software GPU
   * reads the whole canvas back: a frame cut into many tiles would cost that read-back once per tile.
   */
  readonly pictureShown?: boolean;
}

export interface PixelOptions extends RenderOptions {
  /**
   * Takes each tile as it lands (GL orientation: `tile.y` from the bottom; rows of `rgba` from the top), so
   * a large export never holds the whole image; the result's `pixels` is undefined then. A promise holds
   * the next draw back until it settles (a streaming encoder's back-pressure).
   */
  readonly onTile?: (tile: TileRect, rgba: Uint8Array) => void | Promise<void>;
  /** tallest tile of the render (see `planTiles`): bands of a streamed export */
  readonly maxTileHeight?: number;
}

export interface RenderStats {
  /** wall time of the render */
  readonly ms: number;
  /** time spent compiling and linking programs for this render */
  readonly compileMs: number;
  /** draws the image was split into */
  readonly tiles: number;
  /** the limit a frame drawn in slices continued from (the same view's last frame), when it did */
  readonly continuedFrom?: number;
  /** present on a perturbation frame */
  readonly deep?: DeepStats;
  /**
   * The limit the frame ended at, with the census of its own pixels (not the probe's), where the backend
   * tells it: an escape-time frame of a spec with a `limit`.
   */
  readonly limit?: IterationChoice;
  /** the limit a frame raised by `RenderOptions.raise` started at */
  readonly raisedFrom?: number;
  /**
   * A raised frame whose pixels continued from their kept state (WebGPU's float32 plot, and deep frames):
   * the pixels its raises continued, summed over the raises; a frame raised by rendering again reports none.
   */
  readonly resumedPixels?: number;
}

export interface AccumulateOptions extends RenderOptions {
  readonly samples: number;
  /** after each sample is shown: samples done so far */
  readonly onSample?: (done: number) => void;
  /** after each tile of a sample is shown: pixels of this sample done, pixels per sample */
  readonly onTile?: (done: number, total: number) => void;
}

/** The GPU context went away under a render; its result would be incomplete. */
export class ContextLostError extends Error {
  override name = 'ContextLostError';
  constructor() {
    super('the GPU context was lost during the render (the GPU was reset or is busy); nothing was written');
  }
}

export interface Renderer {
  readonly backend: BackendId;
  /** what scene specs need to know of the device (where deep deltas run best) */
  readonly device: DeviceProfile;
  /** the GPU context is gone until the browser restores it */
  readonly contextLost: boolean;
  /** Called after a lost context comes back (the caller redraws then). */
  onContextRestored(listener: () => void): () => void;
  /** Draws the scene on the backend's canvas, resized to the scene's size. */
  renderToCanvas(spec: SceneSpec, opts?: RenderOptions): Promise<RenderStats>;
  /**
   * Starts the GPU's part of a frame of `spec` ahead of it, drawing nothing (a deep view's coloring program
   * compiles while its limit is still probed); a renderer with nothing to start leaves it out.
   */
  prepare?(spec: SceneSpec): void;
  /**
   * Averages `samples` jittered renders on the canvas, the running mean shown after each (the ray march's
   * anti-aliasing); resolves with the samples drawn.
   */
  accumulate(spec: SceneSpec, opts: AccumulateOptions): Promise<number>;
  /** RGBA8 rows from the top, off screen at the scene's size. */
  renderPixels(
    spec: SceneSpec,
    opts?: PixelOptions,
  ): Promise<{ pixels: Uint8Array | undefined; stats: RenderStats }>;
  /** Raw channels `[count, class, nu, trap]` as float32 rows from the top. */
  renderRaw(spec: SceneSpec, opts?: RenderOptions): Promise<{ pixels: Float32Array; stats: RenderStats }>;
  /** Vector output, for backends that draw primitives. */
  renderSvg?(spec: SceneSpec): string;
  dispose(): void;
}
