import type { DeviceProfile } from '../precision/choose.ts';
import type { SceneSpec } from '../scene/sceneSpec.ts';
import { df64Refusal, type Df64Check } from './df64Check.ts';
import type { BackendId, Renderer } from './renderer.ts';

/**
 * The one dispatcher: which backend draws a scene spec, each loaded on first use (a drawing never loads
 * three.js, a shallow view never loads the deep-zoom code), one renderer per backend and surface.
 */
export interface Surfaces {
  /** the canvas a WebGL2 context lives on (an OffscreenCanvas when nothing is shown) */
  readonly webgl2: () => HTMLCanvasElement | OffscreenCanvas;
  /** the canvas drawings go to */
  readonly canvas2d: () => HTMLCanvasElement | OffscreenCanvas;
  /** the canvas WebGPU frames are presented on (through a 2D context); absent: off screen only */
  readonly webgpu?: () => HTMLCanvasElement | OffscreenCanvas;
  /** a WebGL2 context that already drew on `webgl2` (the first frame), for the renderer to adopt */
  readonly context?: () => WebGL2RenderingContext | undefined;
}

export interface DispatchOptions {
  /**
   * Replace a renderer whose context is lost with a new one (and context) at the next request, instead of
   * waiting for the browser to restore it: for off-screen work, which has no view to redraw on restore.
   */
  readonly replaceLost?: boolean;
}

export class RenderDispatcher {
  readonly #surfaces: Surfaces;
  readonly #options: DispatchOptions;
  readonly #renderers = new Map<BackendId, Promise<Renderer>>();
  readonly #ready = new Map<BackendId, Renderer>();

  constructor(surfaces: Surfaces, options: DispatchOptions = {}) {
    this.#surfaces = surfaces;
    this.#options = options;
  }

  /** The renderer that draws `spec` (its backend started on first use). */
  rendererFor(spec: Pick<SceneSpec, 'renderer'>): Promise<Renderer> {
    return this.renderer(spec.renderer);
  }

  renderer(backend: BackendId): Promise<Renderer> {
    const ready = this.#ready.get(backend);
    if (this.#options.replaceLost && ready?.contextLost) {
      ready.dispose();
      this.#ready.delete(backend);
      this.#renderers.delete(backend);
    }
    let renderer = this.#renderers.get(backend);
    if (!renderer) {
      renderer = this.#start(backend).then(
        (started) => {
          this.#ready.set(backend, started);
          return started;
        },
        (error: unknown) => {
          this.#renderers.delete(backend); // the next frame tries again
          throw error;
        },
      );
      this.#renderers.set(backend, renderer);
    }
    return renderer;
  }

  /** The GPU's profile once the GPU backend has started (scene specs choose deep precision from it). */
  get device(): DeviceProfile | undefined {
    return this.#ready.get('webgl2')?.device;
  }

  /** A backend's renderer if it has started, without starting it. */
  started(backend: BackendId): Renderer | undefined {
    return this.#ready.get(backend);
  }

  async #start(backend: BackendId): Promise<Renderer> {
    if (backend === 'canvas2d') {
      const { DrawingRenderer } = await import('./canvas2d/index.ts');
      return new DrawingRenderer(this.#surfaces.canvas2d());
    }
    if (backend === 'webgpu') {
      const { GPURenderer } = await import('./webgpu/gpuRenderer.ts');
      return GPURenderer.create(this.#surfaces.webgpu?.());
    }
    const { GLRenderer } = await import('./webgl2/glRenderer.ts');
    performance.mark('chaos:renderer-loaded');
    return new GLRenderer(this.#surfaces.webgl2(), this.#surfaces.context?.());
  }

  /**
   * Drops a backend's renderer without freeing it (its objects belong to a context that is gone), so the
   * next request starts a new one on a new surface.
   */
  forget(backend: BackendId): void {
    this.#ready.delete(backend);
    this.#renderers.delete(backend);
  }

  dispose(): void {
    for (const renderer of this.#ready.values()) renderer.dispose();
    this.#ready.clear();
    this.#renderers.clear();
  }
}

/** A backend `chooseBackend` refused, thrown by a view that draws: its message is the refusal, for the user. */
export class BackendChoiceError extends Error {
  override name = 'BackendChoiceError';
}

/** `settings.backend`: `auto` lets the scene and the device decide; the others force a backend. */
export type BackendRequest = 'auto' | 'webgl2' | 'webgpu';

/**
 * One small probe render's time on each backend of this device (`backendProbe.ts`); no adapter: undefined.
 * Where the WebGL2 renderer or the WebGPU adapter is a software rasterizer (`isSoftwareGpu`) nothing is timed:
 * `auto` keeps WebGL2 there whatever a probe would say (a browser without an adapter is timed on WebGL2 alone).
 */
export type BackendMeasure =
  | { readonly software: true }
  | { readonly software: false; readonly webgl2Ms: number; readonly webgpuMs: number | undefined };

/** What `auto` picks for the views WebGPU draws, and why (the status bar and the render result say it). */
export interface AutoChoice {
  readonly backend: 'webgl2' | 'webgpu';
  readonly reason: string;
}

/**
 * `auto` picks WebGPU only where it measured clearly faster than WebGL2: the probe is one small scene, and
 * WebGL2 is the path that draws every scene (df64 on any device). On a software rasterizer it never does: both
 * backends run on the CPU there, and what the probe leaves out (compiling a scene's larger programs, the
 * deep compute passes) costs WebGPU more.
 */
const WEBGPU_AT_MOST = 0.8;

/** The backend `auto` picks from this device's measurement (undefined: none yet). Pure. */
export function autoBackend(measure: BackendMeasure | undefined): AutoChoice {
  if (!measure) return { backend: 'webgl2', reason: 'auto: webgl2, not measured yet' };
  if (measure.software) return { backend: 'webgl2', reason: 'auto: webgl2, software rasterizer' };
  if (measure.webgpuMs === undefined) return { backend: 'webgl2', reason: 'auto: webgl2, no WebGPU adapter' };
  const ratio = measure.webgpuMs / Math.max(measure.webgl2Ms, 1e-3);
  const times = `${ratio.toFixed(2)}× webgl2`;
  return ratio <= WEBGPU_AT_MOST
    ? { backend: 'webgpu', reason: `auto: webgpu, measured ${times}` }
    : { backend: 'webgl2', reason: `auto: webgl2, webgpu measured ${times}` };
}

type DispatchedSpec = Pick<SceneSpec, 'renderer' | 'precision' | 'deep'>;

/**
 * Whether WebGPU draws the scene: every escape-time and ray-marched one (float32, df64 where the adapter
 * passed the df64 self-test, perturbation with its deltas as compute passes or on the CPU).
 */
function webgpuDraws(spec: DispatchedSpec): boolean {
  return spec.renderer !== 'canvas2d';
}

const isDf64 = (spec: DispatchedSpec): boolean => spec.deep === undefined && spec.precision === 'df64';

/** Whether `auto` would ask the device's measurement for this scene (the others never load the probe). */
export function autoMayPick(requested: BackendRequest, spec: DispatchedSpec): boolean {
  return requested === 'auto' && webgpuDraws(spec);
}

/**
 * Whether the choice needs the adapter's df64 self-test (`webgpu/df64SelfTest.ts`, loaded then only): a
 * df64 view that WebGPU is asked for, or that `auto`'s measurement would give it. Never a float32 frame.
 */
export function df64CheckWanted(
  requested: BackendRequest,
  spec: DispatchedSpec,
  auto: AutoChoice | undefined,
): boolean {
  return (
    webgpuDraws(spec) &&
    isDf64(spec) &&
    (requested === 'webgpu' || (requested === 'auto' && auto?.backend === 'webgpu'))
  );
}

/**
 * Which backend draws a scene: line drawings are Canvas2D's whatever is asked; `webgl2` gives WebGL2;
 * `webgpu` gives WebGPU where it draws the scene and otherwise a message, never a quiet fallback; `auto`
 * gives what `auto` (the device's measurement, `autoBackend`) picked where WebGPU draws the scene, else
 * WebGL2, with the reason. A df64 view goes to WebGPU only on an adapter that passed the df64 self-test
 * (`df64`, its verdict; undefined: not run yet): a forced `webgpu` on one that failed gets a message naming
 * the operation, `auto` gives WebGL2 until the test passed. Pure, and loads no backend: the adapter itself
 * is checked when the WebGPU renderer starts (`WebGPUUnavailableError`), and the WebGPU renderer runs the
 * self-test itself before a df64 frame the verdict was not known for.
 */
export function chooseBackend(
  requested: BackendRequest,
  spec: DispatchedSpec,
  auto?: AutoChoice,
  df64?: Df64Check,
): { readonly backend: BackendId; readonly reason?: string } | { readonly error: string } {
  if (spec.renderer === 'canvas2d') return { backend: 'canvas2d' };
  if (requested === 'webgl2') return { backend: 'webgl2' };
  if (requested === 'auto') {
    const picked = auto ?? autoBackend(undefined);
    if (!isDf64(spec) || picked.backend !== 'webgpu') return picked;
    if (!df64) return { backend: 'webgl2', reason: 'auto: webgl2, the df64 self-test of webgpu has not run' };
    if (!df64.passed)
      return { backend: 'webgl2', reason: `auto: webgl2, webgpu failed its df64 self-test (${df64.failed})` };
    return { backend: 'webgpu', reason: `${picked.reason}, df64 self-test passed` };
  }
  if (isDf64(spec) && df64 && !df64.passed) return { error: df64Refusal(df64) };
  return { backend: 'webgpu' };
}

/** A dispatcher for off-screen work (exports, video frames): every surface its own OffscreenCanvas. */
export function offscreenDispatcher(options: DispatchOptions = {}): RenderDispatcher {
  // the canvas only hosts the context: every export draws into render targets of the scene's size
  return new RenderDispatcher(
    { webgl2: () => new OffscreenCanvas(1, 1), canvas2d: () => new OffscreenCanvas(1, 1) },
    options,
  );
}
