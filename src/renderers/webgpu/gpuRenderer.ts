import { throwIfAborted, yieldToBrowser } from '../../core/work.ts';
import type { DeviceProfile } from '../../precision/choose.ts';
import type { AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import type { OutputMode, SceneSpec } from '../../scene/sceneSpec.ts';
import type { LimitCensus } from '../../scene/iterationLimit.ts';
import type { LimitRaise } from '../../scene/limitRaise.ts';
import {
  ContextLostError,
  type AccumulateOptions,
  type PixelOptions,
  type Renderer,
  type RenderOptions,
  type RenderStats,
} from '../renderer.ts';
import { df64Refusal } from '../df64Check.ts';
import { censusOptions, limitStats, raiseByRendering, rawCensus, type RaisedFrame } from '../limitCensus.ts';
import { stateKey, stateLimit } from '../slicePlan.ts';
import { jitteredScene, sampleJitter } from '../sampleJitter.ts';
import { isSoftwareGpu } from '../softwareGpu.ts';
import { TilePace } from '../tilePace.ts';
import { MAX_TILE_SIDE, placeTile, planTiles, type TileRect } from '../tiles.ts';
import {
  adapterName,
  BUFFER_COPY_DST,
  BUFFER_MAP_READ,
  BUFFER_UNIFORM,
  MAP_READ,
  navigatorGpu,
  TEXTURE_COPY_SRC,
  TEXTURE_RENDER_ATTACHMENT,
  type GpuAdapter,
  type GpuBuffer,
  type GpuDevice,
  type GpuRenderPipeline,
  type GpuShaderModule,
  type GpuTextureFormat,
} from './gpuTypes.ts';
import {
  continuation,
  keptPlan,
  keptPrograms,
  KeptState,
  type KeptCensus,
  type KeptPlan,
  type SliceUniforms,
} from './keptFrame.ts';
import { wgslKeptDeltaProgram, wgslSceneProgram } from './sceneProgram.ts';
import { packUniforms, uniformLayout, type UniformLayout } from './uniformLayout.ts';

/** WebGPU is missing, or offers no adapter: a forced `webgpu` request fails with this, never falls back. */
export class WebGPUUnavailableError extends Error {
  override name = 'WebGPUUnavailableError';
}

/** A module that does not compile, or a pipeline or command the device rejects: the device's own words. */
export class WebGPUValidationError extends Error {
  override name = 'WebGPUValidationError';
}

/** A df64 view on an adapter whose compiler failed the df64 self-test (`df64SelfTest.ts`). */
export class WebGPUDf64Error extends Error {
  override name = 'WebGPUDf64Error';
}

/** One adapter and device; `lost` turns true once the device is gone (never submitted to again). */
interface GpuContext {
  readonly adapter: GpuAdapter;
  readonly device: GpuDevice;
  lost: boolean;
  readonly whenLost: Promise<unknown>;
  /** an uncaptured error the device raised since the last check */
  uncaptured: string | undefined;
  readonly pipelines: Map<string, Promise<{ pipeline: GpuRenderPipeline; layout: UniformLayout }>>;
  vertex: GpuShaderModule | undefined;
}

async function acquire(): Promise<GpuContext> {
  const gpu = navigatorGpu();
  if (!gpu)
    throw new WebGPUUnavailableError('backend webgpu: this browser has no WebGPU (navigator.gpu is missing)');
  const adapter = await gpu.requestAdapter({ powerPreference: 'high-performance' });
  if (!adapter) throw new WebGPUUnavailableError('backend webgpu: the browser offers no WebGPU adapter');
  const device = await adapter.requestDevice({
    requiredLimits: { maxTextureDimension2D: adapter.limits.maxTextureDimension2D },
  });
  const context: GpuContext = {
    adapter,
    device,
    lost: false,
    whenLost: device.lost.then(() => {
      context.lost = true;
    }),
    uncaptured: undefined,
    pipelines: new Map(),
    vertex: undefined,
  };
  device.addEventListener('uncapturederror', (event) => {
    context.uncaptured ??=
      (event as Event & { error?: { message?: string } }).error?.message ?? 'unknown error';
  });
  return context;
}

/** The two targets: RGBA8 colors; RGBA32F raw channels, and colors that are averaged before they are rounded. */
type Target = 'rgba8' | 'float';
const FORMATS: Readonly<Record<Target, { format: GpuTextureFormat; bytes: number }>> = {
  rgba8: { format: 'rgba8unorm', bytes: 4 },
  float: { format: 'rgba32float', bytes: 16 },
};

/** Takes each tile as it lands (GL orientation, rows from the top: RGBA8 bytes or float32 values), and the count. */
type TileSink = (
  tile: TileRect,
  rows: Uint8Array | Float32Array,
  done: number,
  total: number,
) => void | Promise<void>;

/** How often a render starts over on a new device before it gives up with `ContextLostError`. */
const MAX_DEVICE_RETRIES = 2;

/**
 * The WebGPU backend: full-screen passes from the WGSL twins into textures, read back tile by tile.
 * The image is shown by copying the pixels to a 2D canvas, which works everywhere (a `webgpu` canvas
 * context is not available to every headless or sandboxed browser). When the device is lost (a GPU reset,
 * `destroy()`), the tiles not yet delivered are drawn again on a new adapter and device with rebuilt pipelines; a
 * render fails with `ContextLostError` only if that keeps happening.
 */
export class GPURenderer implements Renderer {
  readonly backend = 'webgpu';
  readonly pace: TilePace;
  #context: GpuContext;
  #acquiring: Promise<GpuContext> | undefined;
  #context2d: CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D | undefined;
  readonly #canvas: HTMLCanvasElement | OffscreenCanvas;
  readonly #device: DeviceProfile;
  readonly #restoreListeners = new Set<() => void>();

  private constructor(context: GpuContext, canvas: HTMLCanvasElement | OffscreenCanvas) {
    this.#context = context;
    this.#canvas = canvas;
    const name = adapterName(context.adapter);
    this.#device = { softwareGl: isSoftwareGpu(name), renderer: name };
    this.pace = new TilePace(this.#device.softwareGl);
  }

  /** Requests an adapter and device; fails with `WebGPUUnavailableError` where there is none. */
  static async create(
    canvas: HTMLCanvasElement | OffscreenCanvas = new OffscreenCanvas(1, 1),
  ): Promise<GPURenderer> {
    return new GPURenderer(await acquire(), canvas);
  }

  get device(): DeviceProfile {
    return this.#device;
  }

  /** The device draws; a lost one is replaced at the next render, so the renderer itself is never lost. */
  get contextLost(): boolean {
    return false;
  }

  onContextRestored(listener: () => void): () => void {
    this.#restoreListeners.add(listener);
    return () => this.#restoreListeners.delete(listener);
  }

  /**
   * The assembled WGSL module of a scene (pure). Its pipeline is made with `createRenderPipelineAsync` on
   * first use and cached by the source, per device.
   */
  static program(spec: SceneSpec, output: OutputMode): AssembledProgram {
    return wgslSceneProgram(spec, output);
  }

  async renderToCanvas(spec: SceneSpec, opts: RenderOptions = {}): Promise<RenderStats> {
    if (opts.raise && !spec.deep) {
      const present = this.#presenter(spec);
      const kept = await this.#renderKept(spec, 'color', 'rgba8', opts, (tile, rows) =>
        present(tile, rows as Uint8Array),
      );
      if (kept) return kept.stats;
      const { raise, ...rest } = opts;
      const raised = await this.#raise(spec, raise, rest);
      return { ...(await this.renderToCanvas(raised.spec, rest)), ...limitStats(raised) };
    }
    const present = this.#presenter(spec);
    const { stats } = await this.#render(spec, 'color', 'rgba8', opts, (tile, rows) =>
      present(tile, rows as Uint8Array),
    );
    return stats;
  }

  /**
   * Averages `samples` jittered renders (the ray march's anti-aliasing, `sampleJitter`): each sample drawn
   * into float targets in the usual tiles, the running mean kept in float32 and shown, rounded, tile by tile.
   */
  async accumulate(spec: SceneSpec, opts: AccumulateOptions): Promise<number> {
    const present = this.#presenter(spec);
    const mean = new Float32Array(spec.width * spec.height * 4);
    const options: RenderOptions = {
      ...(opts.signal ? { signal: opts.signal } : {}),
      ...(opts.tileBudget ? { tileBudget: opts.tileBudget } : {}),
    };
    for (let k = 0; k < opts.samples; k++) {
      const weight = 1 / (k + 1);
      const blend: TileSink = (tile, rows, done, total) => {
        const top = spec.height - tile.y - tile.height;
        const rgba = new Uint8Array(tile.width * tile.height * 4);
        const rowLength = tile.width * 4;
        for (let row = 0; row < tile.height; row++) {
          const at = ((top + row) * spec.width + tile.x) * 4;
          for (let q = 0; q < rowLength; q++) {
            // the first sample replaces the mean outright (weight 1), as the WebGL2 blend does
            const value = mean[at + q]! + (rows[row * rowLength + q]! - mean[at + q]!) * weight;
            mean[at + q] = value;
            rgba[row * rowLength + q] = Math.round(Math.min(Math.max(value, 0), 1) * 255);
          }
        }
        present(tile, rgba);
        opts.onTile?.(done, total);
      };
      await this.#render(jitteredScene(spec, sampleJitter(k)), 'color', 'float', options, blend);
      opts.onSample?.(k + 1);
    }
    return opts.samples;
  }

  async renderPixels(
    spec: SceneSpec,
    opts: PixelOptions = {},
  ): Promise<{ pixels: Uint8Array | undefined; stats: RenderStats }> {
    if (opts.raise && !spec.deep) {
      const consumer = opts.onTile;
      const kept = await this.#renderKept(
        spec,
        'color',
        'rgba8',
        opts,
        consumer && ((tile, rows) => consumer(tile, rows as Uint8Array)),
      );
      if (kept) return { pixels: kept.pixels as Uint8Array | undefined, stats: kept.stats };
      const { raise, ...rest } = opts;
      const raised = await this.#raise(spec, raise, rest);
      const out = await this.renderPixels(raised.spec, rest);
      return { pixels: out.pixels, stats: { ...out.stats, ...limitStats(raised) } };
    }
    const consumer = opts.onTile;
    const sink: TileSink | undefined = consumer
      ? (tile, rows) => consumer(tile, rows as Uint8Array)
      : undefined;
    const { pixels, stats } = await this.#render(spec, 'color', 'rgba8', opts, sink);
    return { pixels: pixels as Uint8Array | undefined, stats };
  }

  async renderRaw(
    spec: SceneSpec,
    opts: RenderOptions = {},
  ): Promise<{ pixels: Float32Array; stats: RenderStats }> {
    if (opts.raise && !spec.deep) {
      const kept = await this.#renderKept(spec, 'raw', 'float', opts);
      if (kept) return { pixels: kept.pixels as Float32Array, stats: kept.stats };
      const { raise, ...rest } = opts;
      let last: { pixels: Float32Array; stats: RenderStats } | undefined;
      const raised = await raiseByRendering(spec, raise, async (current) => {
        last = await this.renderRaw(current, rest);
        return rawCensus(last.pixels);
      });
      return { pixels: last!.pixels, stats: { ...last!.stats, ...limitStats(raised) } };
    }
    const { pixels, stats } = await this.#render(spec, 'raw', 'float', opts);
    return { pixels: pixels as Float32Array, stats };
  }

  /**
   * The final spec of a frame raised by `raise` whose state is not kept (see `keptPlan`): each raised limit
   * renders the frame's raw channels again from the start to count them. `from`: the limit the frame
   * started at, where a kept frame's raise ends here.
   */
  #raise(spec: SceneSpec, raise: LimitRaise, opts: RenderOptions, from?: number): Promise<RaisedFrame> {
    return raiseByRendering(
      spec,
      raise,
      async (current) => rawCensus((await this.renderRaw(current, censusOptions(opts))).pixels),
      from,
    );
  }

  /**
   * A frame whose limit may be raised, its state kept (`keptFrame.ts`), or undefined where it cannot be
   * (the caller raises it by rendering again). A lost device starts the frame again on a new one, unless
   * tiles have reached `sink` already.
   */
  async #renderKept(
    spec: SceneSpec,
    output: OutputMode,
    target: Target,
    opts: RenderOptions & Pick<PixelOptions, 'maxTileHeight'>,
    sink?: TileSink,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats } | undefined> {
    if (spec.precision !== 'f32') return undefined;
    for (let retries = 0; ; retries++) {
      const context = await this.#live();
      const plan = keptPlan(
        spec,
        output,
        opts.tileBudget ?? this.pace.budget(),
        context.device.limits.maxStorageBufferBindingSize,
        opts.sliceIterations,
      );
      if (!plan) return undefined;
      const delivered = { tiles: 0 };
      const counted: TileSink | undefined = sink && ((...args) => (delivered.tiles++, sink(...args)));
      try {
        return await this.#kept(context, spec, output, target, plan, opts, counted);
      } catch (error) {
        if (!context.lost) await Promise.race([context.whenLost, new Promise((r) => setTimeout(r, 50))]);
        if (!context.lost || error instanceof WebGPUValidationError) throw error;
        if (retries >= MAX_DEVICE_RETRIES || delivered.tiles > 0) throw new ContextLostError();
        for (const listener of this.#restoreListeners) listener();
      }
    }
  }

  /**
   * Iterates every tile of a kept frame in slices into its state buffer, one short submission per slice
   * (what a watchdog times), each tile's last slice writing its output; the GPU census of the state raises
   * the limit, and every tile continues only its running pixels to the next (a pixel escaped or proven
   * keeps its state); the outputs of the pass the census ends go to `sink` or the image.
   */
  async #kept(
    context: GpuContext,
    spec: SceneSpec,
    output: OutputMode,
    target: Target,
    plan: KeptPlan,
    opts: RenderOptions & Pick<PixelOptions, 'maxTileHeight'>,
    sink?: TileSink,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats }> {
    const { raise: given, ...rest } = opts;
    const raise = given!;
    const start = performance.now();
    const budget = opts.tileBudget ?? this.pace.budget();
    const maxSide = Math.min(context.device.limits.maxTextureDimension2D, MAX_TILE_SIDE);
    const points = spec.width * spec.height;
    // reading and writing the state costs about an iteration a pixel: whole-frame draws where that fits
    const wide = (maxHeight?: number) =>
      planTiles(spec.width, spec.height, 1, { budget, maxSide, ...(maxHeight ? { maxHeight } : {}) });
    const state = new KeptState(context.device, () => context.lost, spec);
    const key = stateKey(spec);
    const owned: TileResources[] = [];
    const resourcesOf = async (
      program: AssembledProgram,
      tiles: readonly TileRect[],
      into: Target,
    ): Promise<TileResources> => {
      const compileStart = performance.now();
      const built = await this.#pipeline(context, program, into);
      compileMs += performance.now() - compileStart;
      const width = Math.max(...tiles.map((t) => t.width));
      const height = Math.max(...tiles.map((t) => t.height));
      let resources = owned.find((r) => r.built === built && r.fits(width, height));
      if (!resources) {
        const { format, bytes } = FORMATS[into];
        resources = new TileResources(context, built, format, bytes, width, height, state.buffer);
        owned.push(resources);
      }
      return resources;
    };
    let current = spec;
    let kept = plan;
    const bands = opts.maxTileHeight !== undefined ? { maxHeight: opts.maxTileHeight } : {};
    // a pass over every pixel: tiles and slices of the frame's plan
    const sliced = () => planTiles(spec.width, spec.height, plan.length, { budget, maxSide, ...bands });
    let tiles = sliced();
    let length = plan.length;
    let from = 0;
    let compileMs = 0;
    let draws = 0;
    let resumedPixels = 0;
    let raisedFrom: number | undefined;
    try {
      let census: LimitCensus;
      // each tile's output at the pass's limit, kept until the census tells that no raise follows
      let outputs: (Uint8Array | Float32Array)[];
      let deferred: boolean;
      for (;;) {
        // The raw program iterates into 8-bit targets: its output is discarded, so no slice pays for the
        // coloring or for float stores; each tile's last slice writes the output and is read back.
        const iterating = await resourcesOf(kept.iterate, tiles, 'rgba8');
        const writing = await resourcesOf(kept.program, tiles, target);
        const top = stateLimit(current);
        const slices: { k: number; first: number; end: number; slot: number }[] = [];
        // a tile's first slice takes the remainder, so the last one, which also reads back, is never short
        const count = Math.ceil((top - from) / length);
        const edge = (i: number) => (i === 0 ? from : top - (count - i) * length);
        for (let k = 0; k < tiles.length; k++)
          for (let i = 0; i < count; i++)
            slices.push({ k, first: edge(i), end: edge(i + 1), slot: slices.length % 2 });
        outputs = [];
        // a pass in one draw a slice keeps its output in the target until the census tells it is the last
        deferred = tiles.length === 1;
        // one slice queued while the one before runs, so the GPU never waits for the page
        let pending:
          { slice: (typeof slices)[number]; done: Promise<void> | undefined; warm: boolean } | undefined;
        let lastDone = performance.now();
        let censused: Promise<KeptCensus> | undefined;
        for (let n = 0; n <= slices.length; n++) {
          throwIfAborted(opts.signal);
          const slice = slices[n];
          let submitted: typeof pending;
          if (!slice) {
            // queued behind the last slice: its read-back and the census's wait for the GPU overlap
            censused = state.census(current);
            censused.catch(() => undefined);
          } else {
            const uniforms = { s_first: slice.first, s_end: slice.end };
            const tile = tiles[slice.k]!;
            const last = slice.end === top;
            const resources = last ? writing : iterating;
            const copied = last && !deferred;
            if (last) writing.submit(tile, current, kept.program, copied ? slice.slot : undefined, uniforms);
            else iterating.submit(tile, current, kept.iterate, undefined, uniforms);
            const done = copied ? undefined : context.device.queue.onSubmittedWorkDone();
            submitted = { slice, done, warm: resources.drawn };
            resources.drawn = true;
          }
          if (pending) {
            const tile = tiles[pending.slice.k]!;
            if (pending.done) await pending.done;
            else {
              const data = await writing.read(tile, pending.slice.slot);
              outputs[pending.slice.k] = rowsOf(target, data);
            }
            if (context.lost) throw new ContextLostError();
            const now = performance.now();
            // the first draw of a pipeline may time its compilation, not the GPU; a continuation's draws
            // cost what their few running pixels iterate, not their planned worst case
            if (pending.warm && from === 0)
              this.pace.record(
                tile.width * tile.height * (pending.slice.end - pending.slice.first),
                now - lastDone,
              );
            lastDone = now;
            draws++;
            if (slice?.k !== pending.slice.k) {
              opts.onProgress?.(pending.slice.k + 1, tiles.length);
              await yieldToBrowser();
            }
          }
          pending = submitted;
        }
        const counted = await censused!;
        const next = raise(counted.census, current);
        if (!next) {
          census = counted.census;
          if (deferred) {
            writing.copyOut(tiles[0]!, 0);
            const data = await writing.read(tiles[0]!, 0);
            outputs[0] = rowsOf(target, data);
          }
          break;
        }
        raisedFrom ??= current.iterations;
        const nextPlan = keptPrograms(next, output);
        if (!nextPlan || next.width !== spec.width || next.height !== spec.height) {
          // a raised spec the state cannot draw: raised by rendering again from there
          const raised = await this.#raise(next, raise, rest, raisedFrom);
          const out = await this.#render(raised.spec, output, target, rest, sink);
          return { pixels: out.pixels, stats: { ...out.stats, ...limitStats(raised) } };
        }
        // the same escape program at a higher limit continues the state; another one starts again
        if (stateKey(next) === key) {
          resumedPixels += counted.running;
          from = top;
          const span = stateLimit(next) - top;
          const plan2 = continuation(points, counted.running, span, plan.length, budget);
          length = plan2.length;
          tiles = plan2.whole ? wide(opts.maxTileHeight) : sliced();
        } else {
          from = 0;
          length = plan.length;
          tiles = sliced();
        }
        current = next;
        kept = { ...nextPlan, length: plan.length };
      }
      const all = sink
        ? undefined
        : target === 'float'
          ? new Float32Array(spec.width * spec.height * 4)
          : new Uint8Array(spec.width * spec.height * 4);
      for (let k = 0; k < tiles.length; k++) {
        if (all) placeTile(all, outputs[k]!, tiles[k]!, spec);
        else await sink!(tiles[k]!, outputs[k]!, k + 1, tiles.length);
      }
      const raised = raisedFrom !== undefined ? { raisedFrom } : {};
      const stats: RenderStats = {
        ms: performance.now() - start,
        compileMs,
        tiles: draws,
        ...(raisedFrom !== undefined ? { resumedPixels } : {}),
        ...limitStats({ spec: current, census, ...raised }),
      };
      return { pixels: all, stats };
    } finally {
      for (const resources of owned) resources.destroy();
      state.destroy();
    }
  }

  /** Puts RGBA8 tiles on the canvas (resized to the scene) through its 2D context. */
  #presenter(spec: SceneSpec): (tile: TileRect, rgba: Uint8Array) => void {
    const canvas = this.#canvas;
    if (canvas.width !== spec.width || canvas.height !== spec.height) {
      canvas.width = spec.width;
      canvas.height = spec.height;
      this.#context2d = undefined;
    }
    this.#context2d ??=
      (canvas.getContext('2d') as CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D | null) ??
      undefined;
    const context = this.#context2d;
    if (!context) throw new Error('backend webgpu: the view canvas has no 2D context to present on');
    return (tile, rgba) => {
      const pixels = new Uint8ClampedArray(rgba.buffer as ArrayBuffer, rgba.byteOffset, rgba.length);
      context.putImageData(
        new ImageData(pixels, tile.width, tile.height),
        tile.x,
        spec.height - tile.y - tile.height,
      );
    };
  }

  dispose(): void {
    if (!this.#context.lost) this.#context.device.destroy();
    this.#restoreListeners.clear();
  }

  /**
   * Draws a df64 view only where the adapter passed the df64 self-test (run once on this device, or kept):
   * the dispatcher refuses a failed adapter before; this is the renderer's own guarantee.
   */
  async #df64Passed(context: GpuContext): Promise<void> {
    const { adapterDf64Check } = await import('./df64SelfTest.ts');
    const check = await adapterDf64Check(context.adapter, context.device);
    if (!check.passed) throw new WebGPUDf64Error(df64Refusal(check));
  }

  /** The live context, a new one once the device is lost. */
  async #live(): Promise<GpuContext> {
    if (!this.#context.lost) return this.#context;
    this.#acquiring ??= acquire().finally(() => {
      this.#acquiring = undefined;
    });
    this.#context = await this.#acquiring;
    return this.#context;
  }

  async #pipeline(
    context: GpuContext,
    program: AssembledProgram,
    target: Target,
  ): Promise<{ pipeline: GpuRenderPipeline; layout: UniformLayout }> {
    const key = pipelineKey(program, target);
    let entry = context.pipelines.get(key);
    if (!entry) {
      entry = buildPipeline(context, program, target);
      context.pipelines.set(key, entry);
      // a failure is not cached: the next frame reports it again instead of a stale promise
      entry.catch(() => context.pipelines.delete(key));
    }
    return entry;
  }

  /** Draws a scene in tiles; each goes to `sink`, or into the whole image that is returned. */
  async #render(
    spec: SceneSpec,
    output: OutputMode,
    target: Target,
    opts: RenderOptions & Pick<PixelOptions, 'maxTileHeight'>,
    sink?: TileSink,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats }> {
    if (!spec.program)
      throw new Error(`backend webgpu: render method ${spec.method.id} draws no pixels on the GPU`);
    if (spec.deep) return this.#renderDeep(spec, output, target, opts, sink);
    if (spec.precision !== 'f32' && spec.precision !== 'df64')
      throw new Error(
        `backend webgpu: draws float32, df64 and perturbation views; this view needs ${spec.precision} (use webgl2 or auto)`,
      );
    const program = GPURenderer.program(spec, output);
    const { format, bytes } = FORMATS[target];
    const start = performance.now();
    let context = await this.#live();
    if (spec.precision === 'df64') await this.#df64Passed(context);
    const maxSide = Math.min(context.device.limits.maxTextureDimension2D, MAX_TILE_SIDE);
    const tiles = planTiles(spec.width, spec.height, spec.pixelCost, {
      budget: opts.tileBudget ?? this.pace.budget(),
      maxSide,
      ...(opts.maxTileHeight !== undefined ? { maxHeight: opts.maxTileHeight } : {}),
    });
    const tileW = Math.max(...tiles.map((t) => t.width));
    const tileH = Math.max(...tiles.map((t) => t.height));
    const all = sink
      ? undefined
      : target === 'float'
        ? new Float32Array(spec.width * spec.height * 4)
        : new Uint8Array(spec.width * spec.height * 4);
    let compileMs = 0;
    let retries = 0;
    let resources: TileResources | undefined;
    // Two tiles in flight: the next is queued before the last is read back, so the GPU never waits for the
    // page. Tiles are consumed in order; after a lost device, drawing starts again at the first unconsumed.
    let next = 0;
    let consumed = 0;
    let pending: { readonly k: number; readonly slot: number } | undefined;
    let lastDone = performance.now();
    try {
      while (consumed < tiles.length) {
        throwIfAborted(opts.signal);
        try {
          if (!resources || resources.context !== context) {
            resources?.destroy();
            const compileStart = performance.now();
            const built = await this.#pipeline(context, program, target);
            compileMs += performance.now() - compileStart;
            resources = new TileResources(context, built, format, bytes, tileW, tileH);
            lastDone = performance.now();
          }
          let submitted: typeof pending;
          if (next < tiles.length) {
            submitted = { k: next, slot: next % 2 };
            resources.submit(tiles[next]!, spec, program, submitted.slot);
            next++;
          }
          if (pending) {
            const tile = tiles[pending.k]!;
            const data = await resources.read(tile, pending.slot);
            const now = performance.now();
            this.pace.record(tile.width * tile.height * spec.pixelCost, now - lastDone);
            lastDone = now;
            const rows = rowsOf(target, data);
            if (all) placeTile(all, rows, tile, spec);
            else await sink!(tile, rows, pending.k + 1, tiles.length);
            consumed++;
            opts.onProgress?.(consumed, tiles.length);
            if (consumed < tiles.length) await yieldToBrowser();
          }
          pending = submitted;
        } catch (error) {
          // a lost device rejects what was in flight: wait for `lost` to settle, then draw those tiles again
          if (!context.lost) await Promise.race([context.whenLost, new Promise((r) => setTimeout(r, 50))]);
          if (!context.lost || error instanceof WebGPUValidationError) throw error;
          if (++retries > MAX_DEVICE_RETRIES) throw new ContextLostError();
          resources?.destroy();
          resources = undefined;
          next = consumed;
          pending = undefined;
          context = await this.#live();
          for (const listener of this.#restoreListeners) listener();
        }
      }
    } finally {
      resources?.destroy();
    }
    return { pixels: all, stats: { ms: performance.now() - start, compileMs, tiles: tiles.length } };
  }

  /**
   * A deep frame: corrected channels by `precision/pipeline/deepFrame.ts` with this device's compute
   * passes (`deepPasses.ts`, both loaded with the first deep view), then colored on the GPU. The correction
   * needs the whole image, so it arrives as one tile. A lost device starts the frame again on a new one.
   */
  async #renderDeep(
    spec: SceneSpec,
    output: OutputMode,
    target: Target,
    opts: RenderOptions,
    sink?: TileSink,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats }> {
    const [{ deepChannels }, { gpuDeltaPasses, colorChannels }, { deepRenderStats }, { deepLimitRaise }] =
      await Promise.all([
        import('../../precision/pipeline/deepFrame.ts'),
        import('./deepPasses.ts'),
        import('../deepStats.ts'),
        import('../deepRaise.ts'),
      ]);
    const frame = {
      plan: spec.deep!,
      width: spec.width,
      height: spec.height,
      keepTrap: spec.coloring.needs.includes('trap'),
    };
    for (let retries = 0; ; retries++) {
      const context = await this.#live();
      const host = { device: context.device, lost: () => context.lost, softwareGpu: this.#device.softwareGl };
      try {
        const passesOf = (s: SceneSpec) =>
          gpuDeltaPasses(
            host,
            (keep) => (keep ? wgslKeptDeltaProgram(s) : GPURenderer.program(s, 'raw')),
            opts.tileBudget,
          );
        const raise = deepLimitRaise(spec, opts.raise, passesOf);
        const channels = raise.limited(
          await deepChannels(frame, passesOf(spec), { ...opts, ...raise.options }),
        );
        if (output === 'raw') return { pixels: channels.pixels, stats: deepRenderStats(channels, 0, 0) };
        // colored once, at the limit the frame ended at
        const color = GPURenderer.program(raise.spec, 'color');
        const colored = await colorChannels(host, color, spec, channels.pixels);
        const stats = deepRenderStats(channels, colored.colorMs, colored.readbackMs);
        const rows = target === 'float' ? Float32Array.from(colored.rgba, (v) => v / 255) : colored.rgba;
        if (!sink) return { pixels: rows, stats };
        await sink({ x: 0, y: 0, width: spec.width, height: spec.height }, rows, 1, 1);
        return { pixels: undefined, stats };
      } catch (error) {
        if (!context.lost) await Promise.race([context.whenLost, new Promise((r) => setTimeout(r, 50))]);
        if (!context.lost) throw error;
        if (retries >= MAX_DEVICE_RETRIES) throw new ContextLostError();
        for (const listener of this.#restoreListeners) listener();
      }
    }
  }
}

/** A read-back tile's rows as the target's channels: floats or bytes. */
function rowsOf(target: Target, data: ArrayBuffer): Float32Array | Uint8Array {
  return target === 'float' ? new Float32Array(data) : new Uint8Array(data);
}

function pipelineKey(program: AssembledProgram, target: Target): string {
  return `${FORMATS[target].format}\n${program.source}`;
}

/** Shader module, compilation messages and an asynchronous pipeline: validation failures become messages. */
async function buildPipeline(
  context: GpuContext,
  program: AssembledProgram,
  target: Target,
): Promise<{ pipeline: GpuRenderPipeline; layout: UniformLayout }> {
  const { device } = context;
  const layout = uniformLayout(program.uniformDecls ?? []);
  device.pushErrorScope('validation');
  context.vertex ??= device.createShaderModule({ code: chunkLibraries.wgsl['common/fullScreen']! });
  const fragment = device.createShaderModule({ code: program.source });
  const info = await fragment.getCompilationInfo();
  const errors = info.messages.filter((m) => m.type === 'error');
  if (errors.length) {
    await device.popErrorScope();
    throw new WebGPUValidationError(
      `WGSL ${program.chunks.at(-1)}: ${errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join('; ')}`,
    );
  }
  let pipeline: GpuRenderPipeline;
  try {
    pipeline = await device.createRenderPipelineAsync({
      layout: 'auto',
      vertex: { module: context.vertex, entryPoint: 'vertexMain' },
      fragment: {
        module: fragment,
        entryPoint: 'fragmentMain',
        targets: [{ format: FORMATS[target].format }],
      },
      primitive: { topology: 'triangle-list' },
    });
  } catch (error) {
    await device.popErrorScope();
    throw new WebGPUValidationError(`WebGPU pipeline: ${(error as Error).message}`);
  }
  const scope = await device.popErrorScope();
  if (scope) throw new WebGPUValidationError(`WebGPU: ${scope.message}`);
  return { pipeline, layout };
}

/**
 * A render's target texture, two readback buffers (a tile drawn while the one before is read) and uniform
 * buffer, sized for its largest tile. Queue order keeps them apart: a tile's copy precedes the next draw, and
 * each uniform write lands between the submits it separates.
 */
class TileResources {
  readonly #texture;
  /** readback buffers by slot, made on first use (a kept frame's slices read nothing back) */
  readonly #readback: GpuBuffer[] = [];
  readonly #uniforms;
  readonly #bindGroup;
  readonly #bytesPerRow: number;
  readonly #size: readonly [number, number];
  /** a draw has been queued with these resources (a software GPU may compile at its first) */
  drawn = false;

  constructor(
    readonly context: GpuContext,
    readonly built: { readonly pipeline: GpuRenderPipeline; readonly layout: UniformLayout },
    format: GpuTextureFormat,
    readonly bytes: number,
    width: number,
    height: number,
    state?: GpuBuffer,
  ) {
    const { device } = context;
    this.#size = [width, height];
    // rows of a texture-to-buffer copy are 256-byte aligned
    this.#bytesPerRow = Math.ceil((width * bytes) / 256) * 256;
    this.#texture = device.createTexture({
      size: [width, height],
      format,
      usage: TEXTURE_RENDER_ATTACHMENT | TEXTURE_COPY_SRC,
    });

    this.#uniforms = device.createBuffer({
      size: built.layout.size,
      usage: BUFFER_UNIFORM | BUFFER_COPY_DST,
    });
    this.#bindGroup = device.createBindGroup({
      layout: built.pipeline.getBindGroupLayout(0),
      entries: [this.#uniforms, ...(state ? [state] : [])].map((buffer, binding) => ({
        binding,
        resource: { buffer },
      })),
    });
  }

  /** Whether a tile of this size fits the target. */
  fits(width: number, height: number): boolean {
    return width <= this.#size[0] && height <= this.#size[1];
  }

  /**
   * Queues one tile's draw and its copy into readback buffer `slot` (none: a slice of a kept frame, whose
   * output is its state); `slice` sets the slice uniforms of a kept program.
   */
  submit(
    tile: TileRect,
    spec: SceneSpec,
    program: AssembledProgram,
    slot: number | undefined,
    slice?: SliceUniforms,
  ): void {
    const { device } = this.context;
    if (this.context.lost) throw new ContextLostError();
    const values = {
      ...program.uniforms,
      ...slice,
      u_imageSize: [spec.width, spec.height],
      u_tileOrigin: [tile.x, spec.height - tile.y - tile.height],
    };
    device.queue.writeBuffer(this.#uniforms, 0, packUniforms(this.built.layout, values));
    const encoder = device.createCommandEncoder();
    const pass = encoder.beginRenderPass({
      colorAttachments: [
        {
          view: this.#texture.createView(),
          loadOp: 'clear',
          storeOp: 'store',
          clearValue: { r: 0, g: 0, b: 0, a: 0 },
        },
      ],
    });
    pass.setPipeline(this.built.pipeline);
    pass.setBindGroup(0, this.#bindGroup);
    pass.setViewport(0, 0, tile.width, tile.height, 0, 1);
    pass.setScissorRect(0, 0, tile.width, tile.height);
    pass.draw(3);
    pass.end();
    if (slot !== undefined)
      encoder.copyTextureToBuffer(
        { texture: this.#texture },
        { buffer: this.#readbackBuffer(slot), bytesPerRow: this.#bytesPerRow, rowsPerImage: tile.height },
        [tile.width, tile.height],
      );
    device.queue.submit([encoder.finish()]);
  }

  #readbackBuffer(slot: number): GpuBuffer {
    this.#readback[slot] ??= this.context.device.createBuffer({
      size: this.#bytesPerRow * this.#size[1],
      usage: BUFFER_MAP_READ | BUFFER_COPY_DST,
    });
    return this.#readback[slot];
  }

  /** Queues the copy of the target's last draw, `tile`, into readback buffer `slot`. */
  copyOut(tile: TileRect, slot: number): void {
    if (this.context.lost) throw new ContextLostError();
    const encoder = this.context.device.createCommandEncoder();
    encoder.copyTextureToBuffer(
      { texture: this.#texture },
      { buffer: this.#readbackBuffer(slot), bytesPerRow: this.#bytesPerRow, rowsPerImage: tile.height },
      [tile.width, tile.height],
    );
    this.context.device.queue.submit([encoder.finish()]);
  }

  /** Waits for a submitted tile and reads it back: RGBA rows from the top, unpadded. */
  async read(tile: TileRect, slot: number): Promise<ArrayBuffer> {
    const buffer = this.#readback[slot]!;
    await buffer.mapAsync(MAP_READ);
    const mapped = new Uint8Array(buffer.getMappedRange());
    const rowBytes = tile.width * this.bytes;
    const out = new Uint8Array(rowBytes * tile.height);
    for (let row = 0; row < tile.height; row++)
      out.set(mapped.subarray(row * this.#bytesPerRow, row * this.#bytesPerRow + rowBytes), row * rowBytes);
    buffer.unmap();
    const uncaptured = this.context.uncaptured;
    if (uncaptured !== undefined) {
      this.context.uncaptured = undefined;
      if (!this.context.lost) throw new WebGPUValidationError(`WebGPU: ${uncaptured}`);
    }
    return out.buffer;
  }

  destroy(): void {
    if (this.context.lost) return;
    this.#texture.destroy();
    for (const buffer of this.#readback) buffer?.destroy();
    this.#uniforms.destroy();
  }
}
