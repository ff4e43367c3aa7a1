import { throwIfAborted } from '../../core/work.ts';
import type { BlaTable, ViewBla } from '../../precision/bla/linearBla.ts';
import type {
  DeepFrame,
  DeepOptions,
  DeltaPasses,
  DeltaPassResult,
  DeltaKeep,
} from '../../precision/pipeline/deepFrame.ts';
import { BLA_MAX_LEVELS } from '../../precision/pipeline/limits.ts';
import { pixelGeometry } from '../../precision/pipeline/view.ts';
import type { OrbitArrays, ReferenceOrbit } from '../../precision/orbit/referenceOrbit.ts';
import type { AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import { ContextLostError } from '../renderer.ts';
import { TilePace } from '../tilePace.ts';
import { MAX_TILE_SIDE, planTiles } from '../tiles.ts';
import {
  BUFFER_COPY_DST,
  BUFFER_COPY_SRC,
  BUFFER_MAP_READ,
  BUFFER_STORAGE,
  BUFFER_UNIFORM,
  MAP_READ,
  TEXTURE_COPY_SRC,
  TEXTURE_RENDER_ATTACHMENT,
  type GpuBuffer,
  type GpuComputePipeline,
  type GpuDevice,
  type GpuRenderPipeline,
  type GpuShaderModule,
} from './gpuTypes.ts';
import { packUniforms, uniformLayout } from './uniformLayout.ts';
import { DEEP_COST, DEEP_PASS_TARGET_MS, MIN_PASS_STEPS, passLength } from '../deepPace.ts';
import { KeptDeltasBuilder, noCheckpoints, resumedTile, type TileStates } from '../keptDeltas.ts';

/**
 * The WebGPU part of a perturbation frame, loaded only for deep views: the reference orbit, the BLA tables
 * and their level directory in storage buffers, then float32 delta passes as compute dispatches over a
 * tile's state buffers (read and written in place), each sized by the passes' measured pace so none runs
 * past the watchdog budget, each counting the pixels still running with an atomic; and the coloring pass
 * over the corrected channels. The frame's orchestration (orbit, tables, correction, stats) is
 * `precision/pipeline/deepFrame.ts`; the WebGL2 twin is `webgl2/deepRenderer.ts`, whose pass sizing this
 * follows (the same cost model, so both backends split a frame alike).
 */

/** What the passes need of the renderer: its live device, whether that device is gone, its pace's kind. */
export interface DeepGpuHost {
  readonly device: GpuDevice;
  lost(): boolean;
  readonly softwareGpu: boolean;
}

/** The compute chunk's workgroup side (`@workgroup_size(8, 8)`). */
const WORKGROUP = 8;
const VEC4_BYTES = 16;

/** The passes' own pace per device: a loop step's cost against a plain iteration differs by device. */
const paces = new WeakMap<GpuDevice, TilePace>();
/** Pipelines by assembled source, per device (a new device after a loss builds its own). */
const computePipelines = new WeakMap<GpuDevice, Map<string, Promise<GpuComputePipeline>>>();
const colorPipelines = new WeakMap<GpuDevice, Map<string, Promise<GpuRenderPipeline>>>();

function cached<T>(
  store: WeakMap<GpuDevice, Map<string, Promise<T>>>,
  device: GpuDevice,
  key: string,
  build: () => Promise<T>,
): Promise<T> {
  let map = store.get(device);
  if (!map) store.set(device, (map = new Map()));
  let entry = map.get(key);
  if (!entry) {
    entry = build();
    map.set(key, entry);
    // a failure is not cached: the next frame reports it again
    entry.catch(() => map.delete(key));
  }
  return entry;
}

async function checkedModule(device: GpuDevice, program: AssembledProgram): Promise<GpuShaderModule> {
  const module = device.createShaderModule({ code: program.source });
  const info = await module.getCompilationInfo();
  const errors = info.messages.filter((m) => m.type === 'error');
  if (errors.length)
    throw new Error(
      `WGSL ${program.chunks.at(-1)}: ${errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join('; ')}`,
    );
  return module;
}

function computePipeline(device: GpuDevice, program: AssembledProgram): Promise<GpuComputePipeline> {
  return cached(computePipelines, device, program.source, async () => {
    const module = await checkedModule(device, program);
    return device.createComputePipelineAsync({ layout: 'auto', compute: { module, entryPoint: 'deepMain' } });
  });
}

function colorPipeline(device: GpuDevice, program: AssembledProgram): Promise<GpuRenderPipeline> {
  return cached(colorPipelines, device, program.source, async () => {
    const fragment = await checkedModule(device, program);
    const vertex = device.createShaderModule({ code: chunkLibraries.wgsl['common/fullScreen']! });
    return device.createRenderPipelineAsync({
      layout: 'auto',
      vertex: { module: vertex, entryPoint: 'vertexMain' },
      fragment: { module: fragment, entryPoint: 'fragmentMain', targets: [{ format: 'rgba8unorm' }] },
      primitive: { topology: 'triangle-list' },
    });
  });
}

/** A storage buffer holding `data` (at least one vec4f: a binding may not be empty). */
function storageBuffer(
  device: GpuDevice,
  data: Float32Array | Int32Array | Uint32Array,
  extraUsage = 0,
): GpuBuffer {
  const buffer = device.createBuffer({
    size: Math.max(VEC4_BYTES, data.byteLength),
    usage: BUFFER_STORAGE | BUFFER_COPY_DST | extraUsage,
  });
  device.queue.writeBuffer(buffer, 0, data.buffer as ArrayBuffer);
  return buffer;
}

/** Orbit A then (on the dynamical plane) orbit B: (mx, my, e, 0) per point. */
function orbitData(orbit: ReferenceOrbit): { data: Float32Array; rebaseStart: number } {
  const parts: OrbitArrays[] = orbit.rebase === orbit.main ? [orbit.main] : [orbit.main, orbit.rebase];
  const data = new Float32Array(4 * parts.reduce((n, o) => n + o.length, 0));
  let k = 0;
  for (const o of parts)
    for (let n = 0; n < o.length; n++, k++) {
      data[4 * k] = o.mx[n]!;
      data[4 * k + 1] = o.my[n]!;
      data[4 * k + 2] = o.e[n]!;
    }
  return { data, rebaseStart: parts.length === 1 ? 0 : orbit.main.length };
}

/**
 * The view's BLA tables, two vec4f an entry: (A.m, B.m) and (A.e, B.e, log2 R for float32 deltas, min |Z|);
 * and the level directory: per level of each table its entry count, then its first entry.
 */
function blaData(view: ViewBla): { data: Float32Array; levels: Int32Array } {
  const { main, rebase } = view.tables;
  const tables = rebase === main ? [main] : [main, rebase];
  const data = new Float32Array(8 * tables.reduce((n, t) => n + t.ax.length, 0));
  let q = 0;
  for (const t of tables)
    for (let k = 0; k < t.ax.length; k++, q++) {
      const o = 8 * q;
      data[o] = t.ax[k]!;
      data[o + 1] = t.ay[k]!;
      data[o + 2] = t.bx[k]!;
      data[o + 3] = t.by[k]!;
      data[o + 4] = t.ae[k]!;
      data[o + 5] = t.be[k]!;
      data[o + 6] = t.logR32[k]!;
      data[o + 7] = t.minZ[k]!;
    }
  const levels = new Int32Array(4 * BLA_MAX_LEVELS);
  const directory = (table: BlaTable, first: number, at: number) => {
    for (let k = 0; k < table.levels; k++) {
      levels[at + k] = table.count[k]!;
      levels[at + BLA_MAX_LEVELS + k] = first + table.offset[k]!;
    }
  };
  directory(main, 0, 0);
  directory(rebase, rebase === main ? 0 : main.ax.length, 2 * BLA_MAX_LEVELS);
  return { data, levels };
}

/** Maps a readback buffer once the queue reaches it; a lost device fails the render. */
async function mapped(host: DeepGpuHost, buffer: GpuBuffer): Promise<ArrayBuffer> {
  try {
    await buffer.mapAsync(MAP_READ);
  } catch (error) {
    if (host.lost()) throw new ContextLostError();
    throw error;
  }
  const copy = buffer.getMappedRange().slice(0);
  buffer.unmap();
  return copy;
}

/** Storage buffers of the pass that keeps checkpoints (`deep/perturbation`'s bindings 1–8). */
const KEPT_STORAGE_BUFFERS = 8;

/**
 * The float32 delta passes of one scene (`program`: its raw compute module, assembled on first use, keeping
 * checkpoints where `keep`; a double-delta frame never asks).
 */
export function gpuDeltaPasses(
  host: DeepGpuHost,
  program: (keep: boolean) => AssembledProgram,
  tileBudget?: number,
): DeltaPasses {
  // a fixed budget (tests, exports) sizes every pass alike; else the measured pace does
  return {
    backend: 'webgpu',
    iterate: (frame, orbit, tables, opts, keep) => {
      // a device that binds too few storage buffers keeps nothing: a raise computes the view again
      const room = host.device.limits.maxStorageBuffersPerShaderStage >= KEPT_STORAGE_BUFFERS;
      const kept = keep && room ? keep : undefined;
      return iterate(host, program(kept !== undefined), frame, orbit, tables, opts, tileBudget, kept);
    },
  };
}

async function iterate(
  host: DeepGpuHost,
  program: AssembledProgram,
  frame: DeepFrame,
  orbit: ReferenceOrbit,
  view: ViewBla,
  opts: DeepOptions,
  tileBudget: number | undefined,
  keep: DeltaKeep | undefined,
): Promise<DeltaPassResult> {
  const { device } = host;
  const { plan, width, height } = frame;
  const geometry = pixelGeometry({
    center: plan.center,
    scale: plan.scale,
    rotation: plan.rotation,
    width,
    height,
  });
  let pace = paces.get(device);
  if (!pace) paces.set(device, (pace = new TilePace(host.softwareGpu, DEEP_PASS_TARGET_MS)));
  const budget = (): number => tileBudget ?? pace.budget();
  const compileStart = performance.now();
  const pipeline = await computePipeline(device, program);
  const compileMs = performance.now() - compileStart;
  const layout = uniformLayout(program.uniformDecls ?? []);

  const tiles = planTiles(width, height, DEEP_COST * Math.min(plan.maxiter, MIN_PASS_STEPS), {
    budget: budget(),
    maxSide: MAX_TILE_SIDE,
  });
  const tileW = Math.max(...tiles.map((t) => t.width));
  const tileH = Math.max(...tiles.map((t) => t.height));
  const stateBytes = tileW * tileH * VEC4_BYTES;
  const points = orbitData(orbit);
  const bla = blaData(view);
  const buffers: GpuBuffer[] = [];
  const own = (buffer: GpuBuffer): GpuBuffer => (buffers.push(buffer), buffer);
  const uniforms = own(device.createBuffer({ size: layout.size, usage: BUFFER_UNIFORM | BUFFER_COPY_DST }));
  const orbitBuffer = own(storageBuffer(device, points.data));
  const blaBuffer = own(storageBuffer(device, bla.data));
  const levelBuffer = own(storageBuffer(device, bla.levels));
  const states = [0, 1, 2].map(() =>
    own(device.createBuffer({ size: stateBytes, usage: BUFFER_STORAGE | BUFFER_COPY_SRC | BUFFER_COPY_DST })),
  );
  const running = own(storageBuffer(device, new Uint32Array(4), BUFFER_COPY_SRC));
  const runningRead = own(device.createBuffer({ size: 4, usage: BUFFER_MAP_READ | BUFFER_COPY_DST }));
  const channelsRead = own(
    device.createBuffer({ size: stateBytes, usage: BUFFER_MAP_READ | BUFFER_COPY_DST }),
  );
  const errorsRead = own(device.createBuffer({ size: stateBytes, usage: BUFFER_MAP_READ | BUFFER_COPY_DST }));
  // with `keep`: the checkpoints (three vec4f a pixel), and read-backs of them and of state 0
  const keptBuffers = keep && {
    checkpoints: own(
      device.createBuffer({
        size: 3 * stateBytes,
        usage: BUFFER_STORAGE | BUFFER_COPY_SRC | BUFFER_COPY_DST,
      }),
    ),
    checkpointsRead: own(
      device.createBuffer({ size: 3 * stateBytes, usage: BUFFER_MAP_READ | BUFFER_COPY_DST }),
    ),
    deltasRead: own(device.createBuffer({ size: stateBytes, usage: BUFFER_MAP_READ | BUFFER_COPY_DST })),
  };
  const bound = [uniforms, orbitBuffer, blaBuffer, levelBuffer, ...states, running];
  if (keptBuffers) bound.push(keptBuffers.checkpoints);
  const bindGroup = device.createBindGroup({
    layout: pipeline.getBindGroupLayout(0),
    entries: bound.map((buffer, binding) => ({ binding, resource: { buffer } })),
  });
  const kept = keep && new KeptDeltasBuilder(width, height, plan.maxiter);
  const from = keep?.from;
  const fixed = {
    ...program.uniforms,
    u_imageSize: [width, height],
    d_mainLength: orbit.main.length,
    d_rebaseStart: points.rebaseStart,
    d_rebaseLength: orbit.rebase.length,
    d_blaLevels: view.tables.main.levels,
    d_blaLevelsB: view.tables.rebase.levels,
    r_pixelMant: geometry.mant,
    r_pixelExp: geometry.exp,
  };
  const zero = new Uint32Array(1);

  const all = new Float32Array(width * height * 4);
  const totalPixels = width * height;
  let donePixels = 0;
  let draws = 0;
  let gpuBackward = 0;
  let flagged = 0;
  let readbackMs = 0;
  try {
    for (const tile of tiles) {
      // tiles are planned with rows from the bottom; the state buffers and the output run from the top
      const top = height - tile.y - tile.height;
      const tilePixels = tile.width * tile.height;
      const place = { x: tile.x, top, width: tile.width, height: tile.height, bottomUp: false };
      if (from) {
        // a raise's first pass starts from the kept states, not from each pixel's start
        resumedTile(from, place, width).forEach((data, k) =>
          device.queue.writeBuffer(states[k]!, 0, data.buffer as ArrayBuffer),
        );
        device.queue.writeBuffer(
          keptBuffers!.checkpoints,
          0,
          noCheckpoints(3 * tilePixels).buffer as ArrayBuffer,
        );
      }
      // every step advances a pixel by at least one iteration, so passes totalling maxiter steps finish
      // every pixel; the running count usually stops far earlier
      for (let pass = 0, stepped = 0; stepped < plan.maxiter; pass++) {
        throwIfAborted(opts.signal);
        if (host.lost()) throw new ContextLostError();
        // sized again each pass: the pace learns from the passes before
        const steps = passLength(budget(), tile);
        stepped += steps;
        const values = {
          ...fixed,
          u_tileOrigin: [tile.x, top],
          d_tileSize: [tile.width, tile.height],
          d_firstPass: pass === 0 && !from ? 1 : 0,
          d_passSteps: steps,
        };
        device.queue.writeBuffer(uniforms, 0, packUniforms(layout, values));
        device.queue.writeBuffer(running, 0, zero.buffer);
        const encoder = device.createCommandEncoder();
        const compute = encoder.beginComputePass();
        compute.setPipeline(pipeline);
        compute.setBindGroup(0, bindGroup);
        compute.dispatchWorkgroups(Math.ceil(tile.width / WORKGROUP), Math.ceil(tile.height / WORKGROUP));
        compute.end();
        encoder.copyBufferToBuffer(running, 0, runningRead, 0, 4);
        // one pass at a time: keeps the page responsive, the queue shallow and cancelling prompt
        const submitted = performance.now();
        device.queue.submit([encoder.finish()]);
        const left = new Uint32Array(await mapped(host, runningRead))[0]!;
        draws++;
        // planned cost, as the pace counts it: a pass runs the whole tile, finished pixels included
        pace.record(DEEP_COST * steps * tilePixels, performance.now() - submitted);
        opts.onProgress?.(donePixels + tilePixels - left, totalPixels + 1);
        if (left === 0) break;
      }
      donePixels += tilePixels;
      if (host.lost()) throw new ContextLostError();
      const readStart = performance.now();
      const bytes = tilePixels * VEC4_BYTES;
      const encoder = device.createCommandEncoder();
      encoder.copyBufferToBuffer(states[1]!, 0, channelsRead, 0, bytes);
      encoder.copyBufferToBuffer(states[2]!, 0, errorsRead, 0, bytes);
      if (keptBuffers) {
        encoder.copyBufferToBuffer(states[0]!, 0, keptBuffers.deltasRead, 0, bytes);
        encoder.copyBufferToBuffer(keptBuffers.checkpoints, 0, keptBuffers.checkpointsRead, 0, 3 * bytes);
      }
      device.queue.submit([encoder.finish()]);
      const data = new Float32Array(await mapped(host, channelsRead), 0, tilePixels * 4);
      const errors = new Float32Array(await mapped(host, errorsRead), 0, tilePixels * 4);
      if (kept && keptBuffers) {
        const deltas = new Float32Array(await mapped(host, keptBuffers.deltasRead), 0, tilePixels * 4);
        const both = new Float32Array(await mapped(host, keptBuffers.checkpointsRead), 0, 12 * tilePixels);
        // the checkpoints interleaved, three vec4f a pixel: one array per state
        const checkpoints = [0, 1, 2].map((c) => {
          const out = new Float32Array(tilePixels * 4);
          for (let k = 0; k < tilePixels; k++)
            out.set(both.subarray(12 * k + 4 * c, 12 * k + 4 * c + 4), 4 * k);
          return out;
        });
        const tileStates: TileStates = [
          deltas,
          data,
          errors,
          checkpoints[0]!,
          checkpoints[1]!,
          checkpoints[2]!,
        ];
        kept.add(place, tileStates);
      }
      // the counts the CPU will not recompute keep the GPU's backward error (β² in state 2's .w)
      for (let k = 0; k < tilePixels; k++)
        if (data[4 * k + 1]! < 2) gpuBackward = Math.max(gpuBackward, errors[4 * k + 3]!);
        else flagged++;
      for (let row = 0; row < tile.height; row++)
        all.set(
          data.subarray(row * tile.width * 4, (row + 1) * tile.width * 4),
          ((top + row) * width + tile.x) * 4,
        );
      readbackMs += performance.now() - readStart;
    }
  } finally {
    if (!host.lost()) for (const buffer of buffers) buffer.destroy();
  }
  const result = { pixels: all, flagged, backwardMax: Math.sqrt(gpuBackward), draws, compileMs, readbackMs };
  return kept ? { ...result, kept: kept.finish() } : result;
}

/**
 * Colors corrected channels with the scene's color module: RGBA8 rows from the top, drawn in tiles no
 * larger than a texture may be, the channels one storage buffer.
 */
export async function colorChannels(
  host: DeepGpuHost,
  program: AssembledProgram,
  size: { readonly width: number; readonly height: number },
  raw: Float32Array,
): Promise<{ rgba: Uint8Array; colorMs: number; readbackMs: number }> {
  const { device } = host;
  const { width, height } = size;
  if (raw.byteLength > device.limits.maxStorageBufferBindingSize)
    throw new Error(
      `backend webgpu: a ${width}×${height} deep frame's channels exceed the device's storage buffer limit (use webgl2)`,
    );
  const start = performance.now();
  const pipeline = await colorPipeline(device, program);
  const layout = uniformLayout(program.uniformDecls ?? []);
  const maxSide = Math.min(device.limits.maxTextureDimension2D, MAX_TILE_SIDE);
  // coloring costs about one plain iteration a pixel: tiles only as large as a texture may be
  const tiles = planTiles(width, height, 1, { budget: Number.MAX_SAFE_INTEGER, maxSide });
  const tileW = Math.max(...tiles.map((t) => t.width));
  const tileH = Math.max(...tiles.map((t) => t.height));
  const bytesPerRow = Math.ceil((tileW * 4) / 256) * 256;
  const channels = storageBuffer(device, raw);
  const uniforms = device.createBuffer({ size: layout.size, usage: BUFFER_UNIFORM | BUFFER_COPY_DST });
  const texture = device.createTexture({
    size: [tileW, tileH],
    format: 'rgba8unorm',
    usage: TEXTURE_RENDER_ATTACHMENT | TEXTURE_COPY_SRC,
  });
  const readback = device.createBuffer({
    size: bytesPerRow * tileH,
    usage: BUFFER_MAP_READ | BUFFER_COPY_DST,
  });
  const bindGroup = device.createBindGroup({
    layout: pipeline.getBindGroupLayout(0),
    entries: [
      { binding: 0, resource: { buffer: uniforms } },
      { binding: 1, resource: { buffer: channels } },
    ],
  });
  const rgba = new Uint8Array(width * height * 4);
  let readbackMs = 0;
  try {
    for (const tile of tiles) {
      if (host.lost()) throw new ContextLostError();
      const top = height - tile.y - tile.height;
      const values = { ...program.uniforms, u_imageSize: [width, height], u_tileOrigin: [tile.x, top] };
      device.queue.writeBuffer(uniforms, 0, packUniforms(layout, values));
      const encoder = device.createCommandEncoder();
      const pass = encoder.beginRenderPass({
        colorAttachments: [
          {
            view: texture.createView(),
            loadOp: 'clear',
            storeOp: 'store',
            clearValue: { r: 0, g: 0, b: 0, a: 0 },
          },
        ],
      });
      pass.setPipeline(pipeline);
      pass.setBindGroup(0, bindGroup);
      pass.setViewport(0, 0, tile.width, tile.height, 0, 1);
      pass.setScissorRect(0, 0, tile.width, tile.height);
      pass.draw(3);
      pass.end();
      encoder.copyTextureToBuffer({ texture }, { buffer: readback, bytesPerRow, rowsPerImage: tile.height }, [
        tile.width,
        tile.height,
      ]);
      device.queue.submit([encoder.finish()]);
      const data = new Uint8Array(await mapped(host, readback));
      // the wait for the draw counts as coloring; the copy out of the mapped rows as read-back
      const readStart = performance.now();
      for (let row = 0; row < tile.height; row++)
        rgba.set(
          data.subarray(row * bytesPerRow, row * bytesPerRow + tile.width * 4),
          ((top + row) * width + tile.x) * 4,
        );
      readbackMs += performance.now() - readStart;
    }
  } finally {
    if (!host.lost()) {
      channels.destroy();
      uniforms.destroy();
      texture.destroy();
      readback.destroy();
    }
  }
  return { rgba, colorMs: performance.now() - start - readbackMs, readbackMs };
}
