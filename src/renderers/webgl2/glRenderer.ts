import * as THREE from 'three';
import { throwIfAborted, yieldToBrowser } from '../../core/work.ts';
import type { DeviceProfile } from '../../precision/choose.ts';
import type { CoarseImage } from '../../precision/pipeline/coarseImage.ts';
import type { DeepChannels } from '../../precision/pipeline/deepFrame.ts';
import type { UniformValue } from '../../plugins/types.ts';
import type { AssembledProgram } from '../../shaders/assemble.ts';
import type { OutputMode, SceneSpec } from '../../scene/sceneSpec.ts';
import type { LimitRaise } from '../../scene/limitRaise.ts';
import {
  ContextLostError,
  type AccumulateOptions,
  type PixelOptions,
  type Renderer,
  type RenderOptions,
  type RenderStats,
} from '../renderer.ts';
import { deepRenderStats } from '../deepStats.ts';
import { deepLimitRaise } from '../deepRaise.ts';
import { censusOptions, limitStats, rawCensus, raiseByRendering, type RaisedFrame } from '../limitCensus.ts';
import { TilePace } from '../tilePace.ts';
import { MAX_TILE_SIDE, placeTile, planTiles, type TileRect } from '../tiles.ts';
import type { Accumulator } from './accumulate.ts';
import { glDeviceProfile } from './device.ts';
import { fencePassed, FULL_SCREEN_TRIANGLE, FULL_SCREEN_VERTEX } from './fullScreen.ts';
import { fitCanvas, passTarget, type PassHost, type Viewport } from './passes.ts';
import { keptDeltaProgram, sceneProgram } from './sceneProgram.ts';
import {
  keptSliceLength,
  SLICE_UNIFORMS,
  sliceLength,
  slicedProgram,
  Slicer,
  type SlicedFrame,
} from './slices.ts';

/** A frame's sliced program and its iterations per draw. */
interface SlicePlan {
  readonly program: AssembledProgram;
  readonly length: number;
}

interface CachedProgram {
  readonly material: THREE.RawShaderMaterial;
  compiled: boolean;
  lastUsed: number;
}

/**
 * The WebGL2 backend: one context, a full-screen triangle, a program cache and readback targets. Deep views
 * load their passes (`deepRenderer.ts`) and the ray march its accumulation (`accumulate.ts`) on first use.
 */
export class GLRenderer implements Renderer, PassHost {
  readonly backend = 'webgl2';
  readonly device: DeviceProfile;
  /** this GPU's measured speed, which sizes on-screen tiles */
  readonly pace: TilePace;
  readonly three: THREE.WebGLRenderer;
  readonly canvas: HTMLCanvasElement | OffscreenCanvas;
  readonly #scene = new THREE.Scene();
  readonly #camera = new THREE.Camera();
  readonly #mesh: THREE.Mesh;
  readonly #programs = new Map<string, CachedProgram>();
  #shaderError: string | undefined;
  #useCounter = 0;
  #lost = false;
  #accumulator: Promise<Accumulator> | undefined;
  readonly #slicer = new Slicer(this);
  /** float color targets (EXT_color_buffer_float), which a frame drawn in slices keeps its state in */
  readonly #floatTargets: boolean;
  readonly #restoreListeners = new Set<() => void>();

  /** `context`: the canvas's existing WebGL2 context (the app's first frame drew with it) to adopt. */
  constructor(canvas: HTMLCanvasElement | OffscreenCanvas, context?: WebGL2RenderingContext) {
    this.canvas = canvas;
    this.three = new THREE.WebGLRenderer({
      canvas,
      ...(context ? { context } : {}),
      antialias: false,
      alpha: false,
      depth: false,
      stencil: false,
      preserveDrawingBuffer: true,
      powerPreference: 'high-performance',
    });
    if (context) this.three.resetState(); // whoever drew before left state three.js does not track
    this.device = glDeviceProfile(this.three.getContext() as WebGL2RenderingContext);
    this.pace = new TilePace(this.device.softwareGl);
    this.#floatTargets = this.three.extensions.has('EXT_color_buffer_float');
    this.three.autoClear = false;
    this.three.setPixelRatio(1);
    this.three.debug.checkShaderErrors = true;
    this.three.debug.onShaderError = (gl, program, vs, fs) => {
      this.#shaderError =
        (gl.getShaderInfoLog(fs) || '') +
        (gl.getShaderInfoLog(vs) || '') +
        (gl.getProgramInfoLog(program) || '');
    };
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(FULL_SCREEN_TRIANGLE), 2));
    // 2D positions: three cannot derive bounds from them, and a full-screen pass needs none.
    geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(), Infinity);
    this.#mesh = new THREE.Mesh(geometry);
    this.#mesh.frustumCulled = false;
    this.#scene.add(this.#mesh);
    canvas.addEventListener('webglcontextlost', () => {
      this.#lost = true;
      this.#slicer.forget();
    });
    canvas.addEventListener('webglcontextrestored', () => {
      this.#lost = false;
      for (const program of this.#programs.values()) program.compiled = false;
      for (const listener of this.#restoreListeners) listener();
    });
  }

  get contextLost(): boolean {
    return this.#lost || (this.three.getContext() as WebGL2RenderingContext).isContextLost();
  }

  /** Called after the GPU context comes back; the app re-renders then. */
  onContextRestored(listener: () => void): () => void {
    this.#restoreListeners.add(listener);
    return () => this.#restoreListeners.delete(listener);
  }

  get maxTextureSize(): number {
    return this.three.capabilities.maxTextureSize;
  }

  get maxDrawBuffers(): number {
    const gl = this.three.getContext() as WebGL2RenderingContext;
    const buffers = gl.getParameter(gl.MAX_DRAW_BUFFERS) as number;
    return Math.min(buffers, gl.getParameter(gl.MAX_COLOR_ATTACHMENTS) as number);
  }

  /** The assembled program of a scene (pure; exposed for tests and diagnostics). */
  static program(spec: SceneSpec, output: OutputMode): AssembledProgram {
    return sceneProgram(spec, output);
  }

  /** Renders into the canvas, resized to the spec's size, in watchdog-sized tiles. */
  async renderToCanvas(spec: SceneSpec, opts: RenderOptions = {}): Promise<RenderStats> {
    if (spec.deep) {
      const { channels, colorize } = await this.#deep(spec, opts, true);
      fitCanvas(this.three, spec.width, spec.height);
      const start = performance.now();
      await colorize(null);
      await this.finish();
      return deepRenderStats(channels, performance.now() - start, 0);
    }
    if (opts.raise) {
      const kept = this.#keptPlan(spec, 'color', opts);
      if (kept) return this.#keptToCanvas(spec, kept, opts);
      const { raise, ...rest } = opts;
      const raised = await this.#raiseByCensus(spec, raise, rest);
      return { ...(await this.renderToCanvas(raised.spec, rest)), ...limitStats(raised) };
    }
    const program = GLRenderer.program(spec, 'color');
    fitCanvas(this.three, spec.width, spec.height);
    this.three.setRenderTarget(null);
    this.three.setViewport(0, 0, spec.width, spec.height);
    const budget = opts.tileBudget ?? this.pace.budget();
    const tiles = planTiles(spec.width, spec.height, spec.pixelCost, { budget, maxSide: MAX_TILE_SIDE });
    const start = performance.now();
    const compileMs = (await this.precompile(spec)) + this.#prepare(program, spec);
    this.three.setScissorTest(true);
    // Each tile is its own draw (what a watchdog times); up to two are in flight so the GPU never waits
    // for the page, and fences tell when they finish without a stalling readPixels.
    const fences: (WebGLSync | null)[] = [];
    let lastDone = performance.now();
    try {
      for (let k = 0; k < tiles.length; k++) {
        throwIfAborted(opts.signal);
        const tile = tiles[k]!;
        // Set again each tile: another render may have run while this one waited on its fence.
        this.three.setRenderTarget(null);
        this.three.setViewport(0, 0, spec.width, spec.height);
        this.three.setScissorTest(true);
        this.three.setScissor(tile.x, tile.y, tile.width, tile.height);
        this.#draw(program, spec, { x: 0, y: 0 });
        fences.push(this.#fence());
        if (k >= 1) {
          await this.#waitFence(fences[k - 1]!);
          lastDone = this.#timeTile(tiles[k - 1]!, spec, lastDone);
          opts.onProgress?.(k, tiles.length);
        }
      }
      await this.#waitFence(fences[fences.length - 1]!);
      this.#timeTile(tiles[tiles.length - 1]!, spec, lastDone);
      opts.onProgress?.(tiles.length, tiles.length);
    } finally {
      this.three.setScissorTest(false);
      const gl = this.three.getContext() as WebGL2RenderingContext;
      for (const fence of fences) if (fence) gl.deleteSync(fence);
    }
    return { ms: performance.now() - start, compileMs, tiles: tiles.length };
  }

  /**
   * A frame whose limit may be raised, on screen: every tile iterated in slices into the kept state and its
   * output drawn on the canvas as it lands; each raise continues every tile and draws it again, so the canvas
   * ends with the final limit's picture.
   */
  async #keptToCanvas(spec: SceneSpec, plan: SlicePlan, opts: RenderOptions): Promise<RenderStats> {
    fitCanvas(this.three, spec.width, spec.height);
    const budget = opts.tileBudget ?? this.pace.budget();
    const tiles = planTiles(spec.width, spec.height, plan.length, { budget, maxSide: MAX_TILE_SIDE });
    const start = performance.now();
    const show = (current: SceneSpec, frame: SlicedFrame, tile: TileRect) => {
      this.#slicer.outputUniforms(current, frame, undefined);
      this.drawPass(frame.material, null, wholeFrame(current), tile);
    };
    const run = await this.#iterateKept(
      spec,
      'color',
      plan,
      tiles,
      opts,
      opts.pictureShown ? undefined : show,
    );
    const batched = opts.pictureShown === true && !run.unfinished;
    // one batch, with no task between its draws for the page to present a half-drawn canvas in
    if (batched) for (const tile of tiles) show(run.spec, run.frame, tile);
    if (run.unfinished) {
      // a raised spec whose program cannot continue the state: drawn again from the start
      const { raise, ...rest } = opts;
      const raised = await this.#raiseByCensus(run.unfinished, raise!, rest, spec.iterations);
      return { ...(await this.renderToCanvas(raised.spec, rest)), ...limitStats(raised) };
    }
    await this.finish();
    const draws = run.draws + (batched ? tiles.length : 0);
    const stats = { ms: performance.now() - start, compileMs: run.compileMs, tiles: draws };
    return { ...stats, ...run.continued, ...limitStats(run) };
  }

  /**
   * Iterates every tile of a frame drawn in slices to its limit and takes the census of its state; while
   * `opts.raise` returns a spec, every tile continues to that spec's limit. `drawn` runs after each tile's
   * iterations. `unfinished`: a raised spec the state cannot continue (its program is not the same escape
   * loop), for the caller to draw from the start.
   */
  async #iterateKept(
    spec: SceneSpec,
    output: OutputMode,
    plan: SlicePlan,
    tiles: readonly TileRect[],
    opts: RenderOptions,
    drawn?: (spec: SceneSpec, frame: SlicedFrame, tile: TileRect) => void,
  ): Promise<
    RaisedFrame & {
      frame: SlicedFrame;
      draws: number;
      compileMs: number;
      continued: { continuedFrom?: number };
      unfinished?: SceneSpec;
    }
  > {
    let current = spec;
    let program = plan.program;
    let compileMs = await this.#compilePass(program, SLICE_UNIFORMS);
    let frame = this.#slicer.begin(current, program, plan.length);
    const continuedFrom = continued(frame);
    let draws = 0;
    let raisedFrom: number | undefined;
    for (;;) {
      for (let k = 0; k < tiles.length; k++) {
        throwIfAborted(opts.signal);
        const tile = tiles[k]!;
        draws += await this.#slicer.iterate(current, frame, tile, opts.signal);
        if (drawn) {
          drawn(current, frame, tile);
          draws++;
        }
        opts.onProgress?.(k + 1, tiles.length);
        if (k + 1 < tiles.length) await yieldToBrowser();
      }
      this.#slicer.finish(current, frame);
      const census = await this.#slicer.census(current);
      const next = opts.raise?.(census, current);
      const done = { frame, draws, compileMs, continued: continuedFrom, census };
      const from = raisedFrom !== undefined ? { raisedFrom } : {};
      if (!next) return { ...done, spec: current, ...from };
      raisedFrom ??= current.iterations;
      const nextProgram = slicedProgram(next, output);
      if (!nextProgram || next.width !== spec.width || next.height !== spec.height)
        return { ...done, spec: current, raisedFrom, unfinished: next };
      compileMs += await this.#compilePass(nextProgram, SLICE_UNIFORMS);
      current = next;
      program = nextProgram;
      frame = this.#slicer.begin(current, program, plan.length);
    }
  }

  /**
   * The final spec and census of a frame whose own draws keep no state to continue (a coloring that follows
   * the orbit, df64, a frame past `MAX_SLICED_PIXELS`): its raw channels, which follow no orbit, are
   * iterated in slices where their program allows and raised there; else they are rendered whole at each
   * raised limit and counted. The caller then draws the final spec from the start.
   */
  async #raiseByCensus(
    spec: SceneSpec,
    raise: LimitRaise,
    opts: RenderOptions,
    from?: number,
  ): Promise<RaisedFrame> {
    const plan = this.#keptPlan(spec, 'raw', opts);
    if (plan) {
      const tiles = planTiles(spec.width, spec.height, plan.length, {
        budget: opts.tileBudget ?? this.pace.budget(),
        maxSide: Math.min(this.maxTextureSize, MAX_TILE_SIDE),
      });
      const run = await this.#iterateKept(spec, 'raw', plan, tiles, { ...opts, raise });
      const raisedFrom = from ?? run.raisedFrom;
      if (!run.unfinished)
        return { spec: run.spec, census: run.census, ...(raisedFrom !== undefined ? { raisedFrom } : {}) };
      spec = run.unfinished;
      from = raisedFrom;
    }
    return raiseByRendering(
      spec,
      raise,
      async (current) => rawCensus((await this.renderRaw(current, censusOptions(opts))).pixels),
      from,
    );
  }

  async accumulate(spec: SceneSpec, opts: AccumulateOptions): Promise<number> {
    this.#accumulator ??= import('./accumulate.ts').then(({ Accumulator }) => new Accumulator(this));
    return (await this.#accumulator).render(spec, opts);
  }

  /** Renders off screen and returns RGBA8 rows from the top, tile by tile (`onTile` may consume them). */
  async renderPixels(
    spec: SceneSpec,
    opts: PixelOptions = {},
  ): Promise<{ pixels: Uint8Array | undefined; stats: RenderStats }> {
    return this.#renderOffscreen(spec, 'color', THREE.UnsignedByteType, opts) as Promise<{
      pixels: Uint8Array | undefined;
      stats: RenderStats;
    }>;
  }

  /** Raw channels `[count, class, nu, trap]` as float32 RGBA rows from the top. */
  async renderRaw(
    spec: SceneSpec,
    opts: RenderOptions = {},
  ): Promise<{ pixels: Float32Array; stats: RenderStats }> {
    const out = await this.#renderOffscreen(spec, 'raw', THREE.FloatType, opts);
    return out as { pixels: Float32Array; stats: RenderStats };
  }

  async #renderOffscreen(
    spec: SceneSpec,
    output: OutputMode,
    type: THREE.TextureDataType,
    opts: PixelOptions,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats }> {
    if (spec.deep) {
      const { channels, colorize } = await this.#deep(spec, opts);
      if (output === 'raw') return { pixels: channels.pixels, stats: deepRenderStats(channels, 0, 0) };
      const start = performance.now();
      const target = passTarget(spec.width, spec.height, THREE.UnsignedByteType);
      const data = new Uint8Array(spec.width * spec.height * 4);
      let colored = start;
      try {
        await colorize(target);
        await this.finish();
        colored = performance.now();
        this.three.readRenderTargetPixels(target, 0, 0, spec.width, spec.height, data);
      } finally {
        this.three.setRenderTarget(null);
        target.dispose();
      }
      const pixels = flipRows(data, spec.width, spec.height);
      const stats = deepRenderStats(channels, colored - start, performance.now() - colored);
      if (!opts.onTile) return { pixels, stats };
      // the correction pass needs the whole image, so a deep render arrives as one tile
      await opts.onTile({ x: 0, y: 0, width: spec.width, height: spec.height }, pixels);
      return { pixels: undefined, stats };
    }
    if (opts.raise) {
      const kept = this.#keptPlan(spec, output, opts);
      if (kept) return this.#keptOffscreen(spec, output, type, kept, opts);
      const { raise, ...rest } = opts;
      const raised = await this.#raiseByCensus(spec, raise, rest);
      const out = await this.#renderOffscreen(raised.spec, output, type, rest);
      return { pixels: out.pixels, stats: { ...out.stats, ...limitStats(raised) } };
    }
    const program = GLRenderer.program(spec, output);
    const float = type === THREE.FloatType;
    const maxSide = Math.min(this.maxTextureSize, MAX_TILE_SIDE);
    const sliced = this.#slicePlan(spec, output, opts);
    const tiles = planTiles(spec.width, spec.height, sliced?.length ?? spec.pixelCost, {
      budget: opts.tileBudget ?? this.pace.budget(),
      maxSide,
      ...(opts.maxTileHeight !== undefined ? { maxHeight: opts.maxTileHeight } : {}),
    });
    const tileW = Math.max(...tiles.map((t) => t.width));
    const tileH = Math.max(...tiles.map((t) => t.height));
    const target = passTarget(tileW, tileH, type);
    const keep = !opts.onTile;
    const all = keep
      ? float
        ? new Float32Array(spec.width * spec.height * 4)
        : new Uint8Array(spec.width * spec.height * 4)
      : undefined;
    const start = performance.now();
    this.three.setRenderTarget(target);
    try {
      const compileStart = performance.now();
      const frame = sliced && this.#slicer.begin(spec, sliced.program, sliced.length);
      const compileMs = frame ? performance.now() - compileStart : this.#prepare(program, spec);
      let draws = tiles.length;
      for (let k = 0; k < tiles.length; k++) {
        throwIfAborted(opts.signal);
        const tile = tiles[k]!;
        if (frame) {
          draws += await this.#slicer.iterate(spec, frame, tile, opts.signal);
          this.#slicer.outputUniforms(spec, frame, tile);
          this.drawPass(frame.material, target, { x: 0, y: 0, width: tile.width, height: tile.height });
          await this.finish();
        } else {
          this.three.setRenderTarget(target);
          this.three.setViewport(0, 0, tile.width, tile.height);
          this.#draw(program, spec, tile);
          // wait for the GPU between tasks: a read-back right away would block the page for the whole draw
          const drawn = performance.now();
          await this.finish();
          this.pace.record(tile.width * tile.height * spec.pixelCost, performance.now() - drawn);
        }
        const flipped = this.#readTile(target, tile, float);
        if (all) placeTile(all, flipped, tile, spec);
        else await opts.onTile!(tile, flipped as Uint8Array);
        opts.onProgress?.(k + 1, tiles.length);
        if (k + 1 < tiles.length) await yieldToBrowser();
      }
      if (!frame) return { pixels: all, stats: { ms: performance.now() - start, compileMs, tiles: draws } };
      this.#slicer.finish(spec, frame);
      const census = await this.#slicer.census(spec);
      const stats = { ms: performance.now() - start, compileMs, tiles: draws };
      return { pixels: all, stats: { ...stats, ...continued(frame), ...limitStats({ spec, census }) } };
    } finally {
      this.three.setRenderTarget(null);
      target.dispose();
    }
  }

  /**
   * A frame whose limit may be raised, off screen: every tile iterated into the kept state and raised (see
   * `#iterateKept`), then each tile's output at the final limit drawn from the state and read back.
   */
  async #keptOffscreen(
    spec: SceneSpec,
    output: OutputMode,
    type: THREE.TextureDataType,
    plan: SlicePlan,
    opts: PixelOptions,
  ): Promise<{ pixels: Uint8Array | Float32Array | undefined; stats: RenderStats }> {
    const tiles = planTiles(spec.width, spec.height, plan.length, {
      budget: opts.tileBudget ?? this.pace.budget(),
      maxSide: Math.min(this.maxTextureSize, MAX_TILE_SIDE),
      ...(opts.maxTileHeight !== undefined ? { maxHeight: opts.maxTileHeight } : {}),
    });
    const start = performance.now();
    const run = await this.#iterateKept(spec, output, plan, tiles, opts);
    if (run.unfinished) {
      const { raise, ...rest } = opts;
      const raised = await this.#raiseByCensus(run.unfinished, raise!, rest, spec.iterations);
      const out = await this.#renderOffscreen(raised.spec, output, type, rest);
      return { pixels: out.pixels, stats: { ...out.stats, ...limitStats(raised) } };
    }
    const float = type === THREE.FloatType;
    const target = passTarget(
      Math.max(...tiles.map((t) => t.width)),
      Math.max(...tiles.map((t) => t.height)),
      type,
    );
    const all = opts.onTile
      ? undefined
      : float
        ? new Float32Array(spec.width * spec.height * 4)
        : new Uint8Array(spec.width * spec.height * 4);
    try {
      for (const tile of tiles) {
        throwIfAborted(opts.signal);
        this.#slicer.outputUniforms(run.spec, run.frame, tile);
        this.drawPass(run.frame.material, target, { x: 0, y: 0, width: tile.width, height: tile.height });
        // no fence wait: the output pass iterates nothing, so the read-back's wait for it is short
        const rows = this.#readTile(target, tile, float);
        if (all) placeTile(all, rows, tile, spec);
        else await opts.onTile!(tile, rows as Uint8Array);
      }
    } finally {
      this.three.setRenderTarget(null);
      target.dispose();
    }
    const stats = {
      ms: performance.now() - start,
      compileMs: run.compileMs,
      tiles: run.draws + tiles.length,
    };
    return { pixels: all, stats: { ...stats, ...run.continued, ...limitStats(run) } };
  }

  /** A drawn tile of `target`, rows from the top; throws on a lost context (it reads back zeros). */
  #readTile(target: THREE.WebGLRenderTarget, tile: TileRect, float: boolean): Uint8Array | Float32Array {
    const data = float
      ? new Float32Array(tile.width * tile.height * 4)
      : new Uint8Array(tile.width * tile.height * 4);
    this.three.readRenderTargetPixels(target, 0, 0, tile.width, tile.height, data);
    // a picture with holes must not pass for the render
    if (this.#lost || this.three.getContext().isContextLost()) throw new ContextLostError();
    return flipRows(data, tile.width, tile.height);
  }

  /**
   * A deep frame's corrected channels (`precision/pipeline/deepFrame.ts`, the GPU deltas drawn by
   * `deepRenderer.ts`, both loaded with the first deep view) and how to color them. `onScreen`: the frame
   * fills in on the canvas, each coarse pass's image colored there as it lands.
   */
  async #deep(
    spec: SceneSpec,
    opts: RenderOptions,
    onScreen = false,
  ): Promise<{
    channels: DeepChannels;
    colorize: (target: THREE.WebGLRenderTarget | null) => Promise<void>;
  }> {
    const plan = spec.deep!;
    const [{ deepChannels }, { glDeltaPasses, colorizeChannels, stageChannels, COLORIZE_UNIFORMS }] =
      await Promise.all([import('../../precision/pipeline/deepFrame.ts'), import('./deepRenderer.ts')]);
    const frame = {
      plan,
      width: spec.width,
      height: spec.height,
      keepTrap: spec.coloring.needs.includes('trap'),
    };
    const passesOf = (s: SceneSpec) =>
      glDeltaPasses(
        this,
        (keep) => (keep ? keptDeltaProgram(s) : GLRenderer.program(s, 'raw')),
        opts.tileBudget,
      );
    const raise = deepLimitRaise(spec, opts.raise, passesOf);
    const first = GLRenderer.program(spec, 'color');
    // The coloring program links while the orbit, the tables and the first pass run; a coarse image that
    // lands before it is linked waits for it (the newest one only): linked on first use, it would hold the
    // page for the whole link on a software GPU.
    let linked = !onScreen;
    let waiting: CoarseImage | undefined;
    let over = false;
    const show = (image: CoarseImage): void => {
      fitCanvas(this.three, spec.width, spec.height);
      // the grid alone: each block shows its computed pixel, at 1/step² of the frame's upload
      colorizeChannels(this, first, spec, image.grid, null, image.step);
      // a User Timing entry per coarse image on the canvas (the time to a deep view's first look)
      performance.mark('chaos:deep-coarse', { detail: { pass: image.pass } });
    };
    if (onScreen) {
      const done = (): void => {
        linked = true;
        const image = waiting;
        waiting = undefined;
        if (!image || over || this.#lost) return;
        try {
          show(image);
        } catch {
          // a program that does not link fails the frame's own coloring, which reports it
        }
      };
      this.#compileAhead(first, COLORIZE_UNIFORMS).then(done, done);
    }
    const channels = await deepChannels(frame, passesOf(spec), {
      ...opts,
      ...raise.options,
      ...(onScreen
        ? {
            onCoarse: (image: CoarseImage) => {
              if (linked) show(image);
              else waiting = image;
            },
          }
        : {}),
    }).finally(() => (over = true));
    // colored once, at the limit the frame ended at
    const color = GLRenderer.program(raise.spec, 'color');
    return {
      channels: raise.limited(channels),
      colorize: async (target) => {
        // the whole frame's channels go up in slices, the coloring pass then draws them at once
        await stageChannels(this, spec, channels.pixels, opts.signal);
        colorizeChannels(this, color, spec, channels.pixels, target);
      },
    };
  }

  /** How a frame is cut into slices of iterations (`slices.ts`), or undefined where its tiles run whole. */
  #slicePlan(spec: SceneSpec, output: OutputMode, opts: RenderOptions): SlicePlan | undefined {
    if (!this.#floatTargets) return undefined;
    const length = sliceLength(spec, opts.tileBudget ?? this.pace.budget(), opts.sliceIterations);
    if (length === undefined) return undefined;
    const program = slicedProgram(spec, output);
    return program && { program, length };
  }

  /**
   * How a frame whose limit may be raised is cut into slices: always, keeping its state (`keptSliceLength`);
   * undefined where it cannot be (see `slicedProgram`, `MAX_SLICED_PIXELS`, no float targets).
   */
  #keptPlan(spec: SceneSpec, output: OutputMode, opts: RenderOptions): SlicePlan | undefined {
    if (!this.#floatTargets || spec.deep) return undefined;
    const length = keptSliceLength(spec, opts.tileBudget ?? this.pace.budget(), opts.sliceIterations);
    if (length === undefined) return undefined;
    const program = slicedProgram(spec, output);
    return program && { program, length };
  }

  drawPass(
    material: THREE.Material,
    target: THREE.WebGLRenderTarget | null,
    viewport: Viewport,
    scissor?: Viewport,
  ): void {
    this.#mesh.material = material;
    this.three.setRenderTarget(target);
    this.three.setViewport(viewport.x, viewport.y, viewport.width, viewport.height);
    this.three.setScissorTest(scissor !== undefined);
    if (scissor) this.three.setScissor(scissor.x, scissor.y, scissor.width, scissor.height);
    this.three.render(this.#scene, this.#camera);
    this.three.setScissorTest(false);
  }

  /** Records how long a finished tile took (since the one before it finished) for the tile pace. */
  #timeTile(tile: TileRect, spec: SceneSpec, since: number): number {
    const now = performance.now();
    this.pace.record(tile.width * tile.height * spec.pixelCost, now - since);
    return now;
  }

  /** A deep spec's coloring program (`#deep`'s), its link sent to the GPU process ahead of the first image. */
  prepare(spec: SceneSpec): void {
    if (!spec.deep || spec.program === undefined || this.#lost) return;
    const program = GLRenderer.program(spec, 'color');
    void import('./deepRenderer.ts')
      .then(({ COLORIZE_UNIFORMS }) => {
        if (this.#lost) return;
        return this.#compileAhead(program, COLORIZE_UNIFORMS);
      })
      .catch(() => undefined); // the frame's own compile reports a failure
  }

  /**
   * Compiles a scene's color program without blocking the page (KHR_parallel_shader_compile, polled; its
   * first draw waited for on a fence): a ray-marching program takes seconds to link on a software GPU. The
   * ms waited.
   */
  async precompile(spec: SceneSpec): Promise<number> {
    const program = GLRenderer.program(spec, 'color');
    const start = performance.now();
    await this.#compilePass(program);
    const cached = this.#material(program);
    if (cached.compiled) return performance.now() - start;
    // A software GPU turns the program into machine code at its first draw: one pixel drawn and waited for
    // on a fence, where `#prepare`'s read-back would hold the page for the whole translation.
    this.#shaderError = undefined;
    this.#mesh.material = cached.material;
    this.#setUniforms(cached.material, program, spec, { x: 0, y: 0 });
    this.three.setScissorTest(true);
    this.three.setScissor(0, 0, 1, 1);
    this.three.render(this.#scene, this.#camera);
    this.three.setScissorTest(false);
    await this.finish();
    this.#checkCompiled(program, cached);
    return performance.now() - start;
  }

  /**
   * A pass program (its material with the `extra` uniforms) compiled without blocking the page
   * (KHR_parallel_shader_compile, polled); the ms waited.
   */
  async #compilePass(program: AssembledProgram, extra: readonly string[] = []): Promise<number> {
    const cached = this.#material(program, extra);
    if (cached.compiled) return 0;
    const start = performance.now();
    this.#mesh.material = cached.material;
    await this.three.compileAsync(this.#scene, this.#camera);
    return performance.now() - start;
  }

  /**
   * `#compilePass` of a program the page first uses only later, its commands sent at once: the link runs in
   * the GPU process meanwhile, and where the browser has no background compile to poll, the first use's
   * synchronous check of it finds it further along.
   */
  #compileAhead(program: AssembledProgram, extra: readonly string[]): Promise<number> {
    const compiling = this.#compilePass(program, extra);
    this.three.getContext().flush();
    return compiling;
  }

  drawScene(
    spec: { readonly width: number; readonly height: number },
    program: AssembledProgram,
    target: THREE.WebGLRenderTarget,
    tile?: TileRect,
  ): void {
    this.three.setRenderTarget(target);
    this.#prepare(program, spec);
    this.three.setRenderTarget(target);
    this.three.setViewport(0, 0, spec.width, spec.height);
    this.three.setScissorTest(tile !== undefined);
    if (tile) this.three.setScissor(tile.x, tile.y, tile.width, tile.height);
    this.#draw(program, spec, { x: 0, y: 0 });
    this.three.setScissorTest(false);
  }

  /** Resolves once the GPU has finished every draw issued so far (without a stalling readPixels). */
  async finish(): Promise<void> {
    const fence = this.#fence();
    try {
      await this.#waitFence(fence);
    } finally {
      if (fence) (this.three.getContext() as WebGL2RenderingContext).deleteSync(fence);
    }
  }

  /** Compiles (once per source) and returns the milliseconds spent. */
  #prepare(program: AssembledProgram, spec: { readonly width: number; readonly height: number }): number {
    const cached = this.#material(program);
    this.#mesh.material = cached.material;
    this.#setUniforms(cached.material, program, spec, { x: 0, y: 0 });
    if (cached.compiled) return 0;
    const start = performance.now();
    this.#shaderError = undefined;
    this.three.compile(this.#scene, this.#camera);
    // Drawing one pixel forces the link; three reports errors through onShaderError.
    this.three.setScissorTest(true);
    this.three.setScissor(0, 0, 1, 1);
    this.three.render(this.#scene, this.#camera);
    this.three.setScissorTest(false);
    this.#sync();
    this.#checkCompiled(program, cached);
    return performance.now() - start;
  }

  /** After a compile: drops a program the driver rejected (throwing its log), else marks it compiled. */
  #checkCompiled(program: AssembledProgram, cached: CachedProgram): void {
    if (this.#shaderError !== undefined) {
      this.#programs.delete(program.source);
      cached.material.dispose();
      throw new Error(`shader failed to compile: ${this.#shaderError}`);
    }
    cached.compiled = true;
  }

  /**
   * The full-screen material of `program` for passes drawn outside this class (deep zoom), from the same
   * cache as the scene programs (so a restored context recompiles it too): `extra` names the uniforms the
   * caller sets, the program's own uniforms are set here. Compiled and checked on first use; throws with the
   * driver's log when the program does not link.
   */
  passMaterial(program: AssembledProgram, extra: readonly string[] = []): THREE.RawShaderMaterial {
    const cached = this.#material(program, extra);
    for (const [name, value] of Object.entries(program.uniforms))
      cached.material.uniforms[name]!.value = uniformValue(value);
    if (cached.compiled) return cached.material;
    this.#shaderError = undefined;
    this.#mesh.material = cached.material;
    this.three.compile(this.#scene, this.#camera);
    // with parallel compilation three.js checks the link on first use: force that check now
    const props = this.three.properties.get(cached.material) as {
      currentProgram?: { getUniforms(): unknown };
    };
    props.currentProgram?.getUniforms();
    this.#checkCompiled(program, cached);
    return cached.material;
  }

  #material(program: AssembledProgram, extra: readonly string[] = []): CachedProgram {
    let cached = this.#programs.get(program.source);
    if (!cached) {
      const uniforms: Record<string, THREE.IUniform> = {};
      for (const name of [...Object.keys(program.uniforms), ...extra, 'u_imageSize', 'u_tileOrigin'])
        uniforms[name] = { value: 0 };
      const material = new THREE.RawShaderMaterial({
        glslVersion: THREE.GLSL3,
        vertexShader: FULL_SCREEN_VERTEX,
        fragmentShader: program.source,
        uniforms,
        depthTest: false,
        depthWrite: false,
      });
      cached = { material, compiled: false, lastUsed: 0 };
      this.#programs.set(program.source, cached);
      this.#evict();
    }
    cached.lastUsed = ++this.#useCounter;
    return cached;
  }

  /** Keeps the 24 most recently used programs; older ones free their GL objects. */
  #evict(): void {
    if (this.#programs.size <= 24) return;
    const oldest = [...this.#programs.entries()].sort((a, b) => a[1].lastUsed - b[1].lastUsed)[0]!;
    oldest[1].material.dispose();
    this.#programs.delete(oldest[0]);
  }

  #setUniforms(
    material: THREE.RawShaderMaterial,
    program: AssembledProgram,
    spec: { readonly width: number; readonly height: number },
    origin: { x: number; y: number },
  ): void {
    for (const [name, value] of Object.entries(program.uniforms))
      material.uniforms[name]!.value = uniformValue(value);
    material.uniforms.u_imageSize!.value = new THREE.Vector2(spec.width, spec.height);
    material.uniforms.u_tileOrigin!.value = new THREE.Vector2(origin.x, origin.y);
  }

  #draw(
    program: AssembledProgram,
    spec: { readonly width: number; readonly height: number },
    origin: { x: number; y: number },
  ): void {
    const cached = this.#material(program);
    this.#mesh.material = cached.material;
    this.#setUniforms(cached.material, program, spec, origin);
    this.three.render(this.#scene, this.#camera);
  }

  #fence(): WebGLSync | null {
    const gl = this.three.getContext() as WebGL2RenderingContext;
    const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    gl.flush();
    return fence;
  }

  /** Resolves once the GPU passed the fence (or the context is lost). */
  async #waitFence(fence: WebGLSync | null): Promise<void> {
    await fencePassed(this.three.getContext() as WebGL2RenderingContext, fence);
  }

  /** Waits for the GPU: a 1-pixel read cannot return before the draws before it finish. */
  #sync(): void {
    const gl = this.three.getContext();
    const pixel = new Uint8Array(4);
    const target = this.three.getRenderTarget();
    if (target && target.texture.type === THREE.FloatType) {
      const f = new Float32Array(4);
      this.three.readRenderTargetPixels(target, 0, 0, 1, 1, f);
    } else {
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    }
  }

  dispose(): void {
    void this.#accumulator?.then((accumulator) => accumulator.dispose());
    this.#slicer.dispose();
    for (const program of this.#programs.values()) program.material.dispose();
    this.#programs.clear();
    this.#mesh.geometry.dispose();
    this.three.dispose();
    // frees the GPU context at once rather than when it is collected
    this.three.forceContextLoss();
  }
}

/** A plugin's uniform value as three.js wants it: numbers as they are, vectors and arrays flattened. */
function uniformValue(value: UniformValue): unknown {
  if (typeof value === 'number' || typeof value === 'boolean') return value;
  if (value.length > 0 && Array.isArray(value[0]))
    return new Float32Array((value as readonly (readonly number[])[]).flat());
  return Float32Array.from(value as readonly number[]);
}

function flipRows<T extends Uint8Array | Float32Array>(data: T, width: number, height: number): T {
  const out = new (data.constructor as { new (n: number): T })(data.length);
  const row = width * 4;
  for (let y = 0; y < height; y++)
    out.set(data.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  return out;
}

function wholeFrame(spec: SceneSpec): TileRect {
  return { x: 0, y: 0, width: spec.width, height: spec.height };
}

function continued(frame: SlicedFrame): { continuedFrom?: number } {
  return frame.from > 0 ? { continuedFrom: frame.from } : {};
}
