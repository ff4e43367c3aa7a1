import type { Keyframe } from '../document/schema.ts';
import type { DocumentStore } from '../document/store.ts';
import type { DeviceProfile } from '../precision/choose.ts';
import type { DeepStats } from '../precision/pipeline/deepFrame.ts';
import {
  autoBackend,
  autoMayPick,
  BackendChoiceError,
  chooseBackend,
  df64CheckWanted,
  RenderDispatcher,
  type AutoChoice,
} from '../renderers/dispatch.ts';
import { df64Verdict, measuredAuto } from '../renderers/autoChoice.ts';
import type { Df64Check } from '../renderers/df64Check.ts';
import { storedMeasure } from '../renderers/backendMeasure.ts';
import type { BackendId, Renderer, RenderStats } from '../renderers/renderer.ts';
import { describeRenderFailure } from '../renderers/failure.ts';
import { DEFAULT_TILE_BUDGET } from '../renderers/tiles.ts';
import { rayMarchSchema } from '../renderMethods/rayMarch.ts';
import { awaitsDevice, keyframeScene, type SceneSpec } from '../scene/sceneSpec.ts';
import { frameLevels } from '../scene/frameLevels.ts';
import type { IterationChoice } from '../scene/iterationLimit.ts';
import {
  frameRaise,
  provisionalRaise,
  settledLimit,
  type LimitRaise,
  type ProbeAnswer,
} from '../scene/limitRaise.ts';
import { limitView, probesDeep } from '../scene/limitProbe.ts';
import { provisionalLimit, resolveLimit } from '../scene/resolveLimit.ts';
import { PreviewSize } from './previewSize.ts';
import { framedKeyframe, sameFraming, UNFRAMED, type Framing } from './framing.ts';
import type { KeyframeSelection } from './selection.ts';

export type Quality = 'preview' | 'full';
export type RenderState = 'rendering' | 'done' | 'error';

export interface RenderStatus {
  readonly state: RenderState;
  readonly quality: Quality;
  /** tiles drawn / tiles in this render */
  readonly progress: readonly [number, number];
  /** draw time of the last finished full-resolution render, ms */
  readonly lastMs: number | undefined;
  /** the scene drawn last (precision, notices, size) */
  readonly spec: SceneSpec | undefined;
  readonly error: string | undefined;
  /** anti-aliasing samples shown / planned while a ray-marched view refines; undefined otherwise */
  readonly samples: readonly [number, number] | undefined;
  /** the pass running / passes of a frame that fills in coarse to fine (a deep view); undefined otherwise */
  readonly passes: readonly [number, number] | undefined;
  /** the measured error of the last finished perturbation frame of `spec` */
  readonly deep: DeepStats | undefined;
  /** the GPU context was lost and did not come back: nothing draws until `retryGpu()` */
  readonly gpuLost: boolean;
  /** a full frame waits for its iteration limit (a deep view's probe, `resolveLimit`) */
  readonly choosingLimit: boolean;
  /** the backend that draws `spec` (`settings.backend` and the scene decide) */
  readonly backend: BackendId | undefined;
  /** with backend `auto`: why it drew (`autoBackend`) */
  readonly backendReason: string | undefined;
}

/** `auto`'s choice from the last device's kept measurement, if any. */
function lastAuto(): AutoChoice | undefined {
  const kept = storedMeasure();
  return kept ? autoBackend(kept) : undefined;
}

/** How long a lost GPU context may take to come back before the view says so (a GPU reset takes ~1 s). */
export const CONTEXT_RESTORE_WAIT_MS = 4000;
export const GPU_LOST_MESSAGE =
  'The GPU context was lost and has not come back (the GPU was reset, or the browser took it away). ' +
  'Your document is unchanged; press Retry to draw it on a new context.';

type Waiter = { resolve: (v: { ms: number }) => void; reject: (e: Error) => void };

/** What an idle task (a thumbnail) renders with: the view's own renderers and device. */
export interface IdleRenderers {
  device(): DeviceProfile | undefined;
  /** the backend `settings.backend` gives the spec, as for the view's frames (a message where it cannot) */
  rendererFor(spec: Pick<SceneSpec, 'renderer' | 'precision' | 'deep'>): Promise<Renderer>;
}

/**
 * The main view: draws the shown keyframe into one of two canvases (WebGL2, or Canvas2D for drawings: a
 * canvas that gave out a WebGL context cannot give a 2D one). One render is in flight at a time and only the
 * newest request waits behind it, so a moving view never queues stale frames. While the view moves it
 * draws at reduced resolution, sized from the measured cost of the last preview; when it settles it refines.
 */
export class RenderView {
  readonly element: HTMLElement;
  #glCanvas: HTMLCanvasElement;
  readonly drawCanvas: HTMLCanvasElement;
  readonly #dispatcher: RenderDispatcher;
  #gpu: Promise<Renderer> | undefined;
  /** the main canvas's WebGL2 context when the first frame created it; the three.js renderer adopts it */
  #context: WebGL2RenderingContext | undefined;
  /** the three.js renderer exists (and redraws after a context loss itself) */
  #threeReady = false;
  #running = false;
  #pending: Quality | undefined;
  #controller: AbortController | undefined;
  #runningQuality: Quality = 'full';
  #moving = false;
  #drawn = false;
  readonly #preview = new PreviewSize();
  #override: Keyframe | undefined;
  #framing: Framing = UNFRAMED;
  /** the count levels of the last full frame, held while the view moves (see `keyframeScene`) */
  #levels: readonly number[] | undefined;
  /** the iteration limit of the last full frame, held while the view moves likewise */
  #limit: IterationChoice | undefined;
  #overrideSize: { width: number; height: number } | undefined;
  /** the animation frame the override is, whose levels it is colored with (`frameLevels`) */
  #overrideFrame: number | undefined;
  #status: RenderStatus = {
    state: 'rendering',
    quality: 'full',
    progress: [0, 0],
    lastMs: undefined,
    spec: undefined,
    error: undefined,
    samples: undefined,
    passes: undefined,
    deep: undefined,
    gpuLost: false,
    choosingLimit: false,
    backend: undefined,
    backendReason: undefined,
  };
  /**
   * What `auto` picks: from the last device's kept measurement until this page has measured (or checked
   * that it is this device's); undefined: none kept, WebGL2 meanwhile.
   */
  #auto: AutoChoice | undefined = lastAuto();
  #measuring = false;
  /** the WebGPU adapter's df64 self-test verdict, asked for by the first df64 view WebGPU may draw */
  #df64: Promise<Df64Check | undefined> | undefined;
  #lostTimer: ReturnType<typeof setTimeout> | undefined;
  readonly #statusListeners = new Set<(status: RenderStatus) => void>();
  #waiters: Waiter[] = [];
  /** size of the latest full-resolution frame, drawn or in flight */
  #fullSize: { width: number; height: number } | undefined;
  readonly #idleTasks: (() => Promise<void>)[] = [];

  constructor(
    host: HTMLElement,
    readonly store: DocumentStore,
    readonly selection: KeyframeSelection,
  ) {
    this.element = host;
    this.#glCanvas = this.#newGlCanvas();
    this.drawCanvas = document.createElement('canvas');
    this.drawCanvas.className = 'view-canvas';
    host.append(this.#glCanvas, this.drawCanvas);
    this.#glCanvas.dataset.role = 'main';
    this.drawCanvas.hidden = true;
    this.#dispatcher = new RenderDispatcher({
      webgl2: () => this.#glCanvas,
      canvas2d: () => this.drawCanvas,
      // WebGPU frames are presented through a 2D context, like drawings
      webgpu: () => this.drawCanvas,
      context: () => this.#context,
    });
    this.#setState('rendering');
    store.subscribe(() => this.request());
    selection.subscribe(() => this.request());
    // The observer also fires once when it starts: a frame already being drawn at this size is not stale.
    new ResizeObserver(() => {
      const size = this.#size('full');
      const last = this.#fullSize;
      if (last && last.width === size.width && last.height === size.height) return;
      this.request();
    }).observe(host);
  }

  /** The WebGL2 canvas (a new one after `retryGpu()`). */
  get glCanvas(): HTMLCanvasElement {
    return this.#glCanvas;
  }

  #newGlCanvas(): HTMLCanvasElement {
    const canvas = document.createElement('canvas');
    canvas.className = 'view-canvas';
    canvas.addEventListener('webglcontextlost', (event) => {
      // Without preventDefault the browser never restores the context.
      event.preventDefault();
      this.#controller?.abort();
      this.#setState('rendering'); // the picture is gone until the context returns and redraws
      clearTimeout(this.#lostTimer);
      this.#lostTimer = setTimeout(() => this.#contextStayedLost(canvas), CONTEXT_RESTORE_WAIT_MS);
    });
    canvas.addEventListener('webglcontextrestored', () => {
      clearTimeout(this.#lostTimer);
      if (this.#status.gpuLost) this.#emit({ gpuLost: false, error: undefined });
      // Once three.js runs the context, its renderer asks for the redraw (after recompiling its programs).
      if (!this.#threeReady) this.request('full');
    });
    return canvas;
  }

  /** The context did not come back: say so, and fail whoever waits for a frame (the document is untouched). */
  #contextStayedLost(canvas: HTMLCanvasElement): void {
    if (canvas !== this.#glCanvas) return;
    this.#emit({ gpuLost: true, error: GPU_LOST_MESSAGE });
    if (!this.#running && this.#pending === undefined) this.#fail(GPU_LOST_MESSAGE);
  }

  /**
   * Starts over on a new canvas and context after a context that stayed lost (a lost context cannot be
   * recreated on its canvas); the document and the view's state are kept.
   */
  retryGpu(): void {
    clearTimeout(this.#lostTimer);
    this.#controller?.abort();
    const old = this.#glCanvas;
    const fresh = this.#newGlCanvas();
    fresh.hidden = old.hidden;
    if (old.dataset.role) fresh.dataset.role = old.dataset.role;
    old.replaceWith(fresh);
    this.#glCanvas = fresh;
    // the old renderer's objects belong to the lost context: nothing to free, nothing to reuse
    this.#dispatcher.forget('webgl2');
    this.#gpu = undefined;
    this.#context = undefined;
    this.#threeReady = false;
    this.#fullSize = undefined;
    this.#emit({ gpuLost: false, error: undefined });
    this.request('full');
  }

  /** The canvas showing the current scene (it carries `data-render-state`). */
  get canvas(): HTMLCanvasElement {
    return this.drawCanvas.hidden ? this.#glCanvas : this.drawCanvas;
  }

  get status(): RenderStatus {
    return this.#status;
  }

  onStatus(listener: (status: RenderStatus) => void): () => void {
    this.#statusListeners.add(listener);
    listener(this.#status);
    return () => this.#statusListeners.delete(listener);
  }

  /** The keyframe on screen: the selected one, or a frame between keyframes during playback. */
  shownKeyframe(): Keyframe {
    return this.#override ?? this.store.document.keyframes[this.selection.index]!;
  }

  /**
   * Shows a frame between keyframes instead of the selected keyframe (playback), optionally at a reduced
   * size; resolves once it is drawn. `frame`: the animation's frame it is, whose fitted palette then follows
   * the frames around it as the video's does. `undefined` returns to the selected keyframe.
   */
  showFrame(
    keyframe: Keyframe | undefined,
    size?: { width: number; height: number },
    frame?: number,
  ): Promise<void> {
    this.#override = keyframe;
    this.#overrideSize = keyframe ? size : undefined;
    this.#overrideFrame = keyframe ? frame : undefined;
    this.request('full');
    return this.whenRendered().then(() => undefined);
  }

  /** Where panels leave the canvas free: the selected keyframe is drawn centered there. */
  setFraming(framing: Framing): void {
    if (sameFraming(framing, this.#framing)) return;
    this.#framing = framing;
    if (!this.#override) this.request();
  }

  /**
   * The keyframe as drawn: the shown one, framed in the free area. A playback frame is not framed: it is
   * the animation's own picture, at the size the export has.
   */
  #drawnKeyframe(): Keyframe {
    const shown = this.shownKeyframe();
    if (this.#override) return shown;
    const size = { width: this.element.clientWidth, height: this.element.clientHeight };
    return framedKeyframe(shown, size, this.#framing);
  }

  setMoving(moving: boolean): void {
    if (this.#moving === moving) return;
    this.#moving = moving;
    if (!moving) this.request('full');
  }

  /** Asks for a frame of the current state; the newest request replaces any that has not started. */
  request(quality: Quality = this.#moving ? 'preview' : 'full'): void {
    this.#pending =
      quality === 'full' || this.#pending === 'full' ? (this.#moving ? 'preview' : 'full') : 'preview';
    // A full render in flight is now stale: cancel it at its next tile. A preview is one short draw.
    if (this.#running && this.#runningQuality === 'full') this.#controller?.abort();
    this.#setState('rendering');
    queueMicrotask(() => void this.#pump());
  }

  /** Resolves with the draw time of the next finished full-resolution render (now, if one is on screen). */
  whenRendered(): Promise<{ ms: number }> {
    // 'done' means the latest frame is on screen at full resolution, also while a thumbnail renders.
    if (this.#status.state === 'done' && this.#pending === undefined) {
      return Promise.resolve({ ms: this.#status.lastMs ?? 0 });
    }
    return new Promise((resolve, reject) => this.#waiters.push({ resolve, reject }));
  }

  /**
   * Runs a task (a thumbnail) when no frame of the main view is waiting; it is handed the renderer of a
   * spec and the device scene specs should be chosen for.
   */
  whenIdle<T>(task: (renderers: IdleRenderers) => Promise<T>): Promise<T> {
    return new Promise((resolve, reject) => {
      const renderers: IdleRenderers = {
        device: () => this.#dispatcher.device,
        rendererFor: (spec) => this.#rendererOf(spec),
      };
      this.#idleTasks.push(() => task(renderers).then(resolve, reject));
      queueMicrotask(() => void this.#pump());
    });
  }

  /**
   * Measures the backends once the view is idle (the probe loads neither renderer, and returns the kept
   * measurement while the device's names are those it was taken on); frames until then draw with the
   * last kept choice, or WebGL2. Where the measurement picks another backend, the view is drawn again.
   */
  #measureBackends(): void {
    if (this.#measuring) return;
    this.#measuring = true;
    void this.whenIdle(() => measuredAuto()).then((choice) => {
      const before = this.#auto?.backend ?? 'webgl2';
      this.#auto = choice;
      const auto = this.#status.backendReason !== undefined;
      if (auto && choice.backend !== before) this.request('full');
      else if (auto) this.#emit({ backendReason: choice.reason });
    });
  }

  #renderer(): Promise<Renderer> {
    this.#gpu ??= this.#createRenderer();
    return this.#gpu;
  }

  /** The renderer of the backend `settings.backend` gives the spec, as for the view's frames. */
  async #rendererOf(spec: Pick<SceneSpec, 'renderer' | 'precision' | 'deep'>): Promise<Renderer> {
    const choice = await this.#choose(spec);
    if ('error' in choice) throw new BackendChoiceError(`settings.backend: ${choice.error}`);
    return choice.backend === 'webgl2' ? this.#renderer() : this.#dispatcher.renderer(choice.backend);
  }

  /** `chooseBackend` for the view, with the df64 self-test's verdict where the spec needs it (run once). */
  async #choose(
    spec: Pick<SceneSpec, 'renderer' | 'precision' | 'deep'>,
  ): Promise<ReturnType<typeof chooseBackend>> {
    const requested = this.store.document.settings.backend;
    if (!df64CheckWanted(requested, spec, this.#auto)) return chooseBackend(requested, spec, this.#auto);
    this.#df64 ??= df64Verdict().then((check) => {
      if (!check) this.#df64 = undefined; // not run: asked again by the next df64 frame
      return check;
    });
    return chooseBackend(requested, spec, this.#auto, await this.#df64);
  }

  async #createRenderer(): Promise<Renderer> {
    try {
      // three.js cannot set itself up on a lost context: it adopts the first frame's context once it is back
      const context = this.#context;
      if (context?.isContextLost()) {
        await new Promise((resolve) =>
          this.#glCanvas.addEventListener('webglcontextrestored', resolve, { once: true }),
        );
      }
      const renderer = await this.#dispatcher.renderer('webgl2');
      performance.mark('chaos:renderer-ready');
      this.#threeReady = true;
      renderer.onContextRestored(() => this.request('full'));
      return renderer;
    } catch (error) {
      this.#gpu = undefined; // the next frame tries again
      throw error;
    }
  }

  /**
   * A deep view's frame waits for the renderer (whose WebGL context is one long task of the browser's), its
   * coloring program and the workers of its orbit and pixels, and, where its limit is chosen before it (a
   * cached choice, a playback frame), for the probe of its limit: the first deep frame starts these at once,
   * beside that wait.
   */
  #prepareDeep(keyframe: Keyframe, size: { width: number; height: number }, signal: AbortSignal): void {
    const view = limitView(keyframe, size);
    if (!view || !probesDeep(view)) return;
    void import('../precision/pipeline/deepFrame.ts').then(
      (deep) => deep.prepareDeepFrame(),
      () => undefined, // the frame's own import reports a failed load
    );
    // past the first deep frame the renderer is made, and the frame compiles what it lacks itself
    if (this.#gpu) return;
    // WebGPU draws every deep view it is given (`chooseBackend`): no WebGL2 renderer is made for one
    const requested = this.store.document.settings.backend;
    if (requested === 'webgpu' || (requested === 'auto' && this.#auto?.backend === 'webgpu')) return;
    if (!this.#context) {
      // the drawing buffer is made at the frame's size: resized by the first image, it is made again
      if (this.#glCanvas.width !== size.width) this.#glCanvas.width = size.width;
      if (this.#glCanvas.height !== size.height) this.#glCanvas.height = size.height;
    }
    // the frame's own wait reports a failure
    void this.#renderer().then(
      (renderer) => {
        // the scene at the limit the probe starts from: its coloring program is the final limit's
        if (signal.aborted || renderer.contextLost || !renderer.prepare) return;
        const spec = keyframeScene(keyframe, size, renderer.device);
        const choice = chooseBackend(this.store.document.settings.backend, spec, this.#auto);
        if ('backend' in choice && choice.backend === 'webgl2') renderer.prepare(spec);
      },
      () => undefined,
    );
  }

  /** A deep view's reference orbit, started while the renderer its frame waits for is made. */
  #prefetchOrbit(spec: SceneSpec, signal: AbortSignal): void {
    const plan = spec.deep;
    if (!plan) return;
    const frame = {
      plan,
      width: spec.width,
      height: spec.height,
      keepTrap: spec.coloring.needs.includes('trap'),
    };
    void import('../precision/pipeline/deepFrame.ts').then(
      (deep) => deep.prefetchOrbit(frame, signal),
      () => undefined, // the frame's own import reports a failed load
    );
  }

  #size(quality: Quality): { width: number; height: number } {
    if (this.#overrideSize && this.#override) return this.#overrideSize;
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const width = Math.max(1, Math.round(this.element.clientWidth * ratio));
    const height = Math.max(1, Math.round(this.element.clientHeight * ratio));
    return quality === 'full' ? { width, height } : this.#preview.of({ width, height });
  }

  async #pump(): Promise<void> {
    if (this.#running) return;
    const quality = this.#pending;
    if (quality === undefined) {
      // thumbnails wait until the view settles: between two previews they would halve the frame rate
      if (this.#moving) return;
      const task = this.#idleTasks.shift();
      if (!task) return;
      this.#running = true;
      try {
        await task();
      } finally {
        this.#running = false;
        // a task (a thumbnail) may finish in microtasks alone: yield, or a long queue of them is one long task
        setTimeout(() => void this.#pump(), 0);
      }
      return;
    }
    this.#pending = undefined;
    this.#running = true;
    this.#runningQuality = quality;
    const controller = new AbortController();
    this.#controller = controller;
    let spec: SceneSpec | undefined;
    const started = performance.now();
    try {
      const size = this.#size(quality);
      if (quality === 'full') this.#fullSize = size;
      let held = quality === 'preview' ? this.#levels : undefined;
      const keyframe = this.#drawnKeyframe();
      // a preview keeps the settled frame's limit; a full frame's deep probe runs in a worker meanwhile
      let heldLimit = this.#limit;
      // a cancelled frame's probe tells nothing more
      if (this.#status.choosingLimit) this.#emit({ choosingLimit: false });
      // a deep view's frame starts at a provisional limit, its auto probe (`probing`) beside it
      const provisional =
        quality === 'full' && this.#overrideFrame === undefined
          ? provisionalLimit(keyframe, size)
          : undefined;
      let probing: Promise<ProbeAnswer> | undefined;
      let answer: ProbeAnswer | undefined;
      let drawing = true;
      if (provisional) {
        heldLimit = provisional;
        this.#prepareDeep(keyframe, size, controller.signal);
        if (provisional.mode === 'auto') {
          const probeStart = performance.now();
          // the limit is still being chosen while the frame fills in at its provisional one
          this.#emit({ choosingLimit: true });
          const chosen = () => {
            if (this.#controller === controller) this.#emit({ choosingLimit: false });
          };
          probing = resolveLimit(keyframe, size, controller.signal).then((choice) => {
            chosen();
            // beside the frame, not before it: its own name, so the time to a first image tells them apart
            performance.measure('chaos:limit-probe-beside', { start: probeStart });
            answer = { choice };
            // a lower limit than the frame's is not reached by raising it: the view is drawn again at it
            const lower = choice && (choice.mode !== 'auto' || choice.iterations < provisional.iterations);
            if (lower && drawing && this.#controller === controller) this.request('full');
            return answer;
          });
          // awaited after the frame, or dropped with a cancelled one
          probing.catch(chosen);
        }
      } else if (quality === 'full') {
        this.#emit({ choosingLimit: true });
        const probeStart = performance.now();
        try {
          const probe = resolveLimit(keyframe, size, controller.signal);
          this.#prepareDeep(keyframe, size, controller.signal);
          heldLimit = await probe;
          performance.measure('chaos:limit-probe', { start: probeStart });
          if (this.#overrideFrame !== undefined) {
            // a playback frame's palette follows the frames around it, as the video's does
            const still = keyframeScene(keyframe, size, this.#dispatcher.device, undefined, heldLimit);
            held = await frameLevels(this.store.document, this.#overrideFrame, still, controller.signal);
          }
        } catch (error) {
          if (controller.signal.aborted) return;
          throw error;
        } finally {
          this.#emit({ choosingLimit: false });
        }
      }
      spec = keyframeScene(keyframe, size, this.#dispatcher.device, held, heldLimit);
      if (provisional) this.#prefetchOrbit(spec, controller.signal);
      // the device of the backend that draws the view: a WebGPU view makes no WebGL2 renderer to ask
      if (awaitsDevice(spec))
        spec = keyframeScene(keyframe, size, (await this.#rendererOf(spec)).device, held, heldLimit);
      if (quality === 'full') {
        this.#levels = spec.viewLevels;
        this.#limit = spec.limit;
      }
      // a full frame raises an auto limit from its own pixels; the spec it ends at is the one shown
      const raise =
        quality !== 'full'
          ? undefined
          : spec.limit?.provisional
            ? provisionalRaise(spec, () => answer)
            : frameRaise(spec);
      let final = spec;
      const tracked: LimitRaise | undefined =
        raise &&
        ((census, at) => {
          const next = raise(census, at);
          if (next) final = next;
          return next;
        });
      this.#emit({
        quality,
        progress: [0, 0],
        spec,
        error: undefined,
        samples: undefined,
        passes: undefined,
        deep: undefined,
      });
      // the probe's answer when the frame's first census asked for it: the frame met it
      let met = false;
      const asked: LimitRaise | undefined =
        tracked &&
        ((census, at) => {
          met ||= answer !== undefined;
          return tracked(census, at);
        });
      const stats = await this.#draw(spec, quality, controller.signal, asked);
      drawing = false;
      if (stats === undefined) {
        // cancelled, or the GPU context is gone until it returns (or, past the wait, for good)
        if (this.#status.gpuLost && this.#pending === undefined) this.#fail(GPU_LOST_MESSAGE);
        return;
      }
      if (probing && !met) {
        // the frame ended before its probe answered: unless the probe chose none (the frame's provisional
        // limit is then the view's), the view is drawn again at its choice, raised from there
        const late = await probing.catch((error: unknown) => {
          if (controller.signal.aborted) return undefined;
          throw error;
        });
        if (!late || controller.signal.aborted) return;
        if (late.choice) {
          this.#pending ??= 'full';
          return;
        }
      }
      const { ms } = stats;
      // User Timing entries: frame rate while moving and time to first picture can be read in devtools or tests
      performance.measure(`chaos:${quality}`, { start: started });
      this.#markDrawn();
      if (stats.limit) {
        // the limit the frame ended at, with its own pixels' census: shown, and held by the previews
        const { limit, notice } = settledLimit(stats.limit, answer);
        this.#limit = limit;
        const shown: SceneSpec = { ...final, notices: notice ? [...final.notices, notice] : final.notices };
        if (limit) this.#emit({ spec: { ...shown, limit } });
        else this.#emit({ spec: (({ limit: _, ...view }) => view)(shown) });
      }
      if (quality === 'preview') {
        this.#preview.record(performance.now() - started);
        if (!this.#moving && this.#pending === undefined) this.#pending = 'full';
        return;
      }
      this.#emit({ lastMs: ms, deep: stats.deep });
      if (this.#pending === undefined) {
        this.#setState('done');
        const waiters = this.#waiters;
        this.#waiters = [];
        for (const waiter of waiters) waiter.resolve({ ms });
      }
    } catch (error) {
      // the error's own text is for the console; the user reads what failed and what to do
      console.error('render failed', error);
      const message = describeRenderFailure(error, spec ?? {});
      this.#emit({ error: message, ...(spec ? { spec } : {}) });
      if (this.#pending === undefined) this.#fail(message);
    } finally {
      this.#running = false;
      void this.#pump();
    }
  }

  /** The first picture is up (for measuring the time to it). */
  #markDrawn(): void {
    if (this.#drawn) return;
    this.#drawn = true;
    performance.mark('chaos:first-frame');
  }

  /**
   * Draws one frame, raising its limit with `raise`; its draw time (ms), deep stats and limit, or undefined
   * when it was cancelled.
   */
  async #draw(
    spec: SceneSpec,
    quality: Quality,
    signal: AbortSignal,
    raise: LimitRaise | undefined,
  ): Promise<Pick<RenderStats, 'ms' | 'deep' | 'limit'> | undefined> {
    const onProgress = (done: number, total: number) => this.#emit({ progress: [done, total], quality });
    const requested = this.store.document.settings.backend;
    const choice = await this.#choose(spec);
    if (signal.aborted) return undefined;
    if ('error' in choice) throw new BackendChoiceError(`settings.backend: ${choice.error}`);
    this.#emit({ backend: choice.backend, backendReason: choice.reason });
    if (autoMayPick(requested, spec)) this.#measureBackends();
    if (choice.backend === 'webgpu') {
      const renderer = await this.#dispatcher.renderer('webgpu');
      if (signal.aborted) return undefined;
      const samples = quality === 'full' ? accumulatedSamples(spec) : 1;
      if (samples > 1)
        return { ms: await this.#accumulate(renderer, spec, samples, signal, this.drawCanvas) };
      const stats = await renderer.renderToCanvas(spec, { signal, onProgress, ...(raise ? { raise } : {}) });
      this.#show(this.drawCanvas);
      return { ms: stats.ms - stats.compileMs, ...(stats.limit ? { limit: stats.limit } : {}) };
    }
    if (spec.renderer === 'canvas2d') {
      const renderer = await this.#dispatcher.rendererFor(spec);
      if (signal.aborted) return undefined;
      const { ms } = await renderer.renderToCanvas(spec, { onProgress });
      this.#show(this.drawCanvas);
      return { ms };
    }
    let shown: { tileBudget: number; pictureShown: true } | undefined;
    if (!this.#gpu && quality === 'full') {
      const ms = await this.#firstFrame(spec, signal, onProgress);
      if (ms === undefined) return undefined;
      if (ms !== 'three') {
        if (!raise) return { ms };
        // Only the three.js renderer counts a frame's own pixels: an auto limit's first picture stays up
        // while it draws the frame again, raised. It draws in the first picture's tiles (the default
        // budget), which this GPU has just drawn: with the picture up no tile has to land quickly, and a
        // pace that has timed nothing yet would cut a large frame into so many draws that their fixed
        // cost outweighs the iterations. Nor does it report progress: each change of the page makes the
        // compositor wait for the draws in flight (and read the canvas back, on a software GPU).
        shown = { pictureShown: true, tileBudget: DEFAULT_TILE_BUDGET };
      }
    }
    const gl = await this.#renderer();
    if (gl.contextLost || signal.aborted) return undefined;
    try {
      const samples = quality === 'full' ? accumulatedSamples(spec) : 1;
      if (samples > 1) return { ms: await this.#accumulate(gl, spec, samples, signal) };
      const onPass = (pass: number, passes: number) => this.#emit({ passes: [pass, passes] });
      const stats = await gl.renderToCanvas(spec, {
        signal,
        onPass,
        ...(raise ? { raise } : {}),
        ...(shown ?? { onProgress }),
      });
      this.#show(this.#glCanvas);
      return {
        ms: stats.ms - stats.compileMs,
        ...(stats.deep ? { deep: stats.deep } : {}),
        ...(stats.limit ? { limit: stats.limit } : {}),
      };
    } catch (error) {
      if (signal.aborted || gl.contextLost) return undefined;
      throw error;
    }
  }

  /**
   * The first WebGL2 frame, drawn without three.js (`firstFrame.ts`) in the canvas's context; three.js is
   * loaded afterwards and adopts that context. `'three'`: the scene needs the three.js renderer.
   */
  async #firstFrame(
    spec: SceneSpec,
    signal: AbortSignal,
    onProgress: (done: number, total: number) => void,
  ): Promise<number | undefined | 'three'> {
    if (accumulatedSamples(spec) > 1) return 'three';
    const first = await import('../renderers/webgl2/firstFrame.ts');
    if (!first.drawsFirstFrame(spec)) return 'three';
    if (signal.aborted || this.#gpu) return this.#gpu ? 'three' : undefined;
    if (!this.#context) {
      this.#context = first.firstFrameContext(this.#glCanvas, spec) ?? undefined;
      performance.mark('chaos:context-ready');
    }
    if (!this.#context) return 'three'; // three.js reports the missing WebGL2
    if (this.#context.isContextLost()) return undefined; // drawn when it is restored
    const stats = await first.drawFirstFrame(this.#context, spec, { signal, onProgress });
    if (stats === 'unsupported') return 'three';
    if (stats === 'aborted') return undefined;
    this.#show(this.#glCanvas);
    this.#markDrawn();
    // three.js loads and takes the context over now that the picture is up, before the next frame needs it
    void this.#renderer().catch(() => undefined);
    return stats.ms;
  }

  /**
   * The settled picture of a ray-marched view: jittered samples averaged on the GPU, each its own draw, the
   * running mean on screen after each one. A move of the view aborts it before the next sample.
   */
  async #accumulate(
    gl: Renderer,
    spec: SceneSpec,
    samples: number,
    signal: AbortSignal,
    canvas = this.#glCanvas,
  ): Promise<number> {
    const start = performance.now();
    this.#emit({ samples: [0, samples], progress: [0, samples] });
    await gl.accumulate(spec, {
      samples,
      signal,
      onTile: (done, total) => {
        this.#show(canvas);
        const sample = this.#status.samples?.[0] ?? 0;
        this.#emit({ progress: [sample * total + done, samples * total] });
      },
      onSample: (done) => this.#emit({ samples: [done, samples] }),
    });
    return performance.now() - start;
  }

  #show(canvas: HTMLCanvasElement): void {
    const other = canvas === this.#glCanvas ? this.drawCanvas : this.#glCanvas;
    if (!canvas.hidden && other.hidden) return;
    canvas.hidden = false;
    other.hidden = true;
    canvas.dataset.role = 'main';
    delete other.dataset.role;
    canvas.dataset.renderState = this.#status.state;
    delete other.dataset.renderState;
  }

  #fail(message: string): void {
    this.#setState('error');
    const waiters = this.#waiters;
    this.#waiters = [];
    for (const waiter of waiters) waiter.reject(new Error(message));
  }

  #setState(state: RenderState): void {
    this.canvas.dataset.renderState = state;
    if (state !== this.#status.state) this.#emit({ state });
  }

  #emit(patch: Partial<RenderStatus>): void {
    this.#status = { ...this.#status, ...patch };
    for (const listener of [...this.#statusListeners]) listener(this.#status);
  }
}

/** Samples the settled picture averages: the document's `samples` for ray marching, one for the rest. */
function accumulatedSamples(spec: SceneSpec): number {
  if (spec.method.id !== 'rayMarch' || !spec.program) return 1;
  const params = rayMarchSchema.safeParse(spec.keyframe.render);
  return params.success ? params.data.samples : 1;
}
