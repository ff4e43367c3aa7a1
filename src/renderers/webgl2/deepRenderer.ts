import * as THREE from 'three';
import { SLICE_MS, throwIfAborted, yieldToBrowser } from '../../core/work.ts';
import type { BlaTable, ViewBla } from '../../precision/bla/linearBla.ts';
import { BLA_MAX_LEVELS } from '../../precision/pipeline/limits.ts';
import type {
  DeepFrame,
  DeltaPasses,
  DeltaPassResult,
  DeepOptions,
  DeltaKeep,
  KeptDeltas,
} from '../../precision/pipeline/deepFrame.ts';
import { deepProbeParts, ORBIT_TEXTURE_WIDTH } from '../../precision/pipeline/plan.ts';
import { pixelGeometry } from '../../precision/pipeline/view.ts';
import type { OrbitArrays, ReferenceOrbit } from '../../precision/orbit/referenceOrbit.ts';
import { assemble, type AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import { TilePace } from '../tilePace.ts';
import { MAX_TILE_SIDE, planTiles, type TileRect } from '../tiles.ts';
import { passTarget, type PassHost } from './passes.ts';
import { DEEP_COST, DEEP_PASS_TARGET_MS, MIN_PASS_STEPS, passLength } from '../deepPace.ts';
import {
  KeptDeltasBuilder,
  noCheckpoints,
  resumedTile,
  type KeptTile,
  type TileStates,
} from '../keptDeltas.ts';

/**
 * The WebGL2 part of a perturbation frame, loaded only for deep views: the reference orbit and BLA tables
 * packed into float textures, then float32 delta passes in tiles sized by their measured pace (never past
 * the watchdog budget), each followed by a probe that says how many pixels still run; and the coloring pass
 * over the corrected channels. The frame's orchestration (orbit, tables, correction, stats) is
 * `precision/pipeline/deepFrame.ts`.
 */

interface Resources {
  orbit?: {
    readonly orbit: ReferenceOrbit;
    readonly texture: THREE.DataTexture;
    readonly rebaseStart: number;
  };
  bla?: BlaEntry;
  /** the channels colored last, as a texture: a recoloring of the same frame uploads nothing */
  channels?: { readonly raw: Float32Array; readonly texture: THREE.DataTexture };
  /**
   * The delta passes' own pace: a loop step's cost against a plain iteration differs by device, so sharing
   * the plain plot's would mis-size both.
   */
  pace?: TilePace;
  /** pass materials whose first draw (where a software rasterizer links the program) has run */
  warmed?: WeakSet<THREE.Material>;
}

interface BlaEntry {
  readonly view: ViewBla;
  readonly texture: THREE.DataTexture;
  /** first entry of the rebase table in the texture */
  readonly rebaseEntry: number;
}

const resources = new WeakMap<PassHost, Resources>();

function resourcesOf(host: PassHost): Resources {
  let res = resources.get(host);
  if (!res) resources.set(host, (res = {}));
  return res;
}

function floatTexture(data: Float32Array, rows: number, width = ORBIT_TEXTURE_WIDTH): THREE.DataTexture {
  const texture = new THREE.DataTexture(data, width, rows, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return texture;
}

/** Orbit A then (on the dynamical plane) orbit B in one RGBA32F texture: (mx, my, e, 0) per point. */
function orbitTexture(
  res: Resources,
  orbit: ReferenceOrbit,
): { texture: THREE.DataTexture; rebaseStart: number } {
  if (res.orbit?.orbit === orbit) return res.orbit;
  res.orbit?.texture.dispose();
  const parts: OrbitArrays[] = orbit.rebase === orbit.main ? [orbit.main] : [orbit.main, orbit.rebase];
  const total = parts.reduce((n, o) => n + o.length, 0);
  const rows = Math.max(1, Math.ceil(total / ORBIT_TEXTURE_WIDTH));
  const data = new Float32Array(ORBIT_TEXTURE_WIDTH * rows * 4);
  let k = 0;
  for (const o of parts) {
    for (let n = 0; n < o.length; n++, k++) {
      data[4 * k] = o.mx[n]!;
      data[4 * k + 1] = o.my[n]!;
      data[4 * k + 2] = o.e[n]!;
    }
  }
  const entry = {
    orbit,
    texture: floatTexture(data, rows),
    rebaseStart: parts.length === 1 ? 0 : orbit.main.length,
  };
  res.orbit = entry;
  return entry;
}

/**
 * The BLA tables of the view (`viewBla`) and their texture, rebuilt when the tables change: two texels an
 * entry, (A.m, B.m) and (A.e, B.e, log2 R for float32 deltas, min |Z|).
 */
function blaTables(res: Resources, view: ViewBla): BlaEntry {
  if (res.bla?.view === view) return res.bla;
  res.bla?.texture.dispose();
  const { main, rebase } = view.tables;
  const tables = rebase === main ? [main] : [main, rebase];
  const entries = tables.reduce((n, t) => n + t.ax.length, 0);
  const rows = Math.max(1, Math.ceil((2 * entries) / ORBIT_TEXTURE_WIDTH));
  const data = new Float32Array(ORBIT_TEXTURE_WIDTH * rows * 4);
  let q = 0;
  for (const t of tables) {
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
  }
  res.bla = { view, texture: floatTexture(data, rows), rebaseEntry: rebase === main ? 0 : main.ax.length };
  return res.bla;
}

/** Per-level entry counts and first entries as the shader's fixed-size uniform arrays. */
function levelUniforms(table: BlaTable, first: number): { count: Int32Array; offset: Int32Array } {
  const count = new Int32Array(BLA_MAX_LEVELS);
  const offset = new Int32Array(BLA_MAX_LEVELS);
  for (let k = 0; k < table.levels; k++) {
    count[k] = table.count[k]!;
    offset[k] = first + table.offset[k]!;
  }
  return { count, offset };
}

/** The probe's cell: one texel counts an 8×8 block. */
const PROBE_BLOCK = 8;

/** Resolves once the GPU has finished the commands issued so far (a fence, polled between tasks). */
async function gpuDone(host: PassHost): Promise<void> {
  await host.finish();
  // the shared wait returns on a lost context; a deep render must fail then rather than read garbage
  if (host.contextLost || host.three.getContext().isContextLost())
    throw new Error('the GPU context was lost during a deep render');
}

/** The probe program (compiled once, cached with the renderer's programs). */
function probeMaterial(host: PassHost): THREE.RawShaderMaterial {
  const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: deepProbeParts() });
  return host.passMaterial(program, ['d_state1', 'd_tileSize']);
}

/** Queues the probe of the last pass: per 8×8 block of the tile, the pixels still iterating. */
function drawProbe(
  host: PassHost,
  probe: THREE.RawShaderMaterial,
  state: THREE.WebGLRenderTarget,
  target: THREE.WebGLRenderTarget,
  tile: TileRect,
): void {
  probe.uniforms.d_state1!.value = state.textures[1];
  probe.uniforms.d_tileSize!.value = new THREE.Vector2(tile.width, tile.height);
  host.drawPass(probe, target, {
    x: 0,
    y: 0,
    width: Math.ceil(tile.width / PROBE_BLOCK),
    height: Math.ceil(tile.height / PROBE_BLOCK),
  });
}

/**
 * Pixels still iterating, read back from the probe. Called once the GPU's fence has passed: reading earlier
 * would block the page for the whole pass.
 */
function readProbe(host: PassHost, target: THREE.WebGLRenderTarget, tile: TileRect): number {
  const w = Math.ceil(tile.width / PROBE_BLOCK);
  const h = Math.ceil(tile.height / PROBE_BLOCK);
  const data = new Float32Array(w * h * 4);
  host.three.readRenderTargetPixels(target, 0, 0, w, h, data);
  let running = 0;
  for (let k = 0; k < w * h; k++) running += data[4 * k]!;
  return running;
}

/** States a pass reads and writes: its own three, and with checkpoints (`KeptDeltas`) three more. */
const STATES = 3;
const KEPT_STATES = 6;

/**
 * The float32 delta passes of one scene (`program`: its perturbation pass, assembled on first use, keeping
 * checkpoints where `keep`; a double-delta frame never asks). The orbit and table textures stay with the
 * host between frames.
 */
export function glDeltaPasses(
  host: PassHost,
  program: (keep: boolean) => AssembledProgram,
  tileBudget?: number,
): DeltaPasses {
  // a fixed budget (tests, exports) sizes every pass alike; else the measured pace does
  return {
    backend: 'webgl2',
    iterate: (frame, orbit, tables, opts, keep) => {
      // a device with too few draw buffers for the checkpoints keeps nothing: a raise computes the view again
      const kept = keep && host.maxDrawBuffers >= KEPT_STATES ? keep : undefined;
      return iterate(host, program(kept !== undefined), frame, orbit, tables, opts, tileBudget, kept);
    },
  };
}

/** Tile-sized float textures of a raise's first pass: the states it starts from, and no checkpoints. */
function resumeTextures(from: KeptDeltas, tile: TileRect, top: number, width: number): THREE.DataTexture[] {
  const place: KeptTile = { x: tile.x, top, width: tile.width, height: tile.height, bottomUp: true };
  const n = tile.width * tile.height;
  const [s0, s1, s2] = resumedTile(from, place, width);
  const arrays = [s0, s1, s2, new Float32Array(n * 4), noCheckpoints(n), new Float32Array(n * 4)];
  return arrays.map((data) => floatTexture(data, tile.height, tile.width));
}

async function iterate(
  host: PassHost,
  program: AssembledProgram,
  frame: DeepFrame,
  orbit: ReferenceOrbit,
  view: ViewBla,
  opts: DeepOptions,
  tileBudget: number | undefined,
  keep: DeltaKeep | undefined,
): Promise<DeltaPassResult> {
  const { plan, width, height } = frame;
  const geometry = pixelGeometry({
    center: plan.center,
    scale: plan.scale,
    rotation: plan.rotation,
    width,
    height,
  });
  const res = resourcesOf(host);
  const pace = (res.pace ??= new TilePace(host.pace.softwareGl, DEEP_PASS_TARGET_MS));
  const budget = (): number => tileBudget ?? pace.budget();
  const compileStart = performance.now();
  const mat = host.passMaterial(program, [
    'd_orbit',
    'd_bla',
    'd_state0',
    'd_state1',
    'd_state2',
    ...(keep ? ['d_state3', 'd_state4', 'd_state5'] : []),
    'd_mainLength',
    'd_rebaseStart',
    'd_rebaseLength',
    'd_blaLevels',
    'd_blaCount',
    'd_blaOffset',
    'd_blaLevelsB',
    'd_blaCountB',
    'd_blaOffsetB',
    'd_firstPass',
    'd_passSteps',
    'r_pixelMant',
    'r_pixelExp',
  ]);
  const probe = probeMaterial(host);
  const compileMs = performance.now() - compileStart;
  const tex = orbitTexture(res, orbit);
  const bla = blaTables(res, view);
  const mainLevels = levelUniforms(bla.view.tables.main, 0);
  const rebaseLevels = levelUniforms(bla.view.tables.rebase, bla.rebaseEntry);
  const u = mat.uniforms;
  u.d_orbit!.value = tex.texture;
  u.d_bla!.value = bla.texture;
  u.d_mainLength!.value = orbit.main.length;
  u.d_rebaseStart!.value = tex.rebaseStart;
  u.d_rebaseLength!.value = orbit.rebase.length;
  u.d_blaLevels!.value = bla.view.tables.main.levels;
  u.d_blaCount!.value = mainLevels.count;
  u.d_blaOffset!.value = mainLevels.offset;
  u.d_blaLevelsB!.value = bla.view.tables.rebase.levels;
  u.d_blaCountB!.value = rebaseLevels.count;
  u.d_blaOffsetB!.value = rebaseLevels.offset;
  u.r_pixelMant!.value = geometry.mant;
  u.r_pixelExp!.value = geometry.exp;
  u.u_imageSize!.value = new THREE.Vector2(width, height);

  // a program's first draw links it on a software rasterizer: timed as a pass, the link would crush the
  // pace and cut the frame into tiny tiles and passes
  const warmed = (res.warmed ??= new WeakSet());
  const states = keep ? KEPT_STATES : STATES;
  if (!warmed.has(mat)) {
    const target = passTarget(1, 1, THREE.FloatType, states);
    try {
      u.d_passSteps!.value = 1;
      u.d_firstPass!.value = 1;
      u.u_tileOrigin!.value = new THREE.Vector2(0, 0);
      host.drawPass(mat, target, { x: 0, y: 0, width: 1, height: 1 });
      await gpuDone(host);
    } finally {
      host.three.setRenderTarget(null);
      target.dispose();
    }
    warmed.add(mat);
  }
  const maxSide = Math.min(host.maxTextureSize, MAX_TILE_SIDE);
  const tiles = planTiles(width, height, DEEP_COST * Math.min(plan.maxiter, MIN_PASS_STEPS), {
    budget: budget(),
    maxSide,
  });
  const tileW = Math.max(...tiles.map((t) => t.width));
  const tileH = Math.max(...tiles.map((t) => t.height));
  // two states, ping-ponged: a pass reads one and writes the other
  const targets = [
    passTarget(tileW, tileH, THREE.FloatType, states),
    passTarget(tileW, tileH, THREE.FloatType, states),
  ] as const;
  const kept = keep ? new KeptDeltasBuilder(width, height, plan.maxiter) : undefined;
  const from = keep?.from;
  const probeTarget = passTarget(
    Math.ceil(tileW / PROBE_BLOCK),
    Math.ceil(tileH / PROBE_BLOCK),
    THREE.FloatType,
  );
  const all = new Float32Array(width * height * 4);
  const totalPixels = width * height;
  let donePixels = 0;
  let draws = 0;
  let gpuBackward = 0;
  let flagged = 0;
  let readbackMs = 0;
  try {
    for (const tile of tiles) {
      u.u_tileOrigin!.value = new THREE.Vector2(tile.x, tile.y);
      let read = 0;
      const tilePixels = tile.width * tile.height;
      // GL rows run from the bottom; the output runs from the top
      const top = height - tile.y - tile.height;
      // a raise's first pass starts from the kept states, not from each pixel's start
      const resumed = from && resumeTextures(from, tile, top, width);
      // every step advances a pixel by at least one iteration, so passes totalling maxiter steps finish
      // every pixel; the probe usually stops far earlier
      for (let pass = 0, stepped = 0; stepped < plan.maxiter; pass++) {
        throwIfAborted(opts.signal);
        // sized again each pass: the pace learns from the passes before
        const steps = passLength(budget(), tile);
        stepped += steps;
        u.d_passSteps!.value = steps;
        const write = 1 - read;
        const sources = pass === 0 && resumed ? resumed : targets[read].textures;
        for (let k = 0; k < states; k++) u[`d_state${k}`]!.value = sources[k];
        u.d_firstPass!.value = pass === 0 && !resumed ? 1 : 0;
        // drawn with the material set again each pass: other work may have run on this context meanwhile
        host.drawPass(mat, targets[write], { x: 0, y: 0, width: tile.width, height: tile.height });
        draws++;
        read = write;
        drawProbe(host, probe, targets[read], probeTarget, tile);
        // wait for each draw: keeps the page responsive, the queue shallow and cancelling prompt
        const drawn = performance.now();
        await gpuDone(host);
        // planned cost, as the pace counts it: a pass shades the whole tile, finished pixels included
        pace.record(DEEP_COST * steps * tilePixels, performance.now() - drawn);
        const running = readProbe(host, probeTarget, tile);
        opts.onProgress?.(donePixels + tilePixels - running, totalPixels + 1);
        if (running === 0) break;
      }
      for (const texture of resumed ?? []) texture.dispose();
      donePixels += tilePixels;
      const readStart = performance.now();
      const data = new Float32Array(tile.width * tile.height * 4);
      // attachment 1 holds the raw channels, attachment 2 the backward error (β² in .w)
      host.three.readRenderTargetPixels(targets[read], 0, 0, tile.width, tile.height, data, undefined, 1);
      const errors = new Float32Array(tile.width * tile.height * 4);
      host.three.readRenderTargetPixels(targets[read], 0, 0, tile.width, tile.height, errors, undefined, 2);
      // the counts the CPU will not recompute keep the GPU's backward error
      for (let k = 0; k < tile.width * tile.height; k++)
        if (data[4 * k + 1]! < 2) gpuBackward = Math.max(gpuBackward, errors[4 * k + 3]!);
        else flagged++;
      if (kept) {
        const last = targets[read];
        const attachment = (index: number): Float32Array => {
          const out = new Float32Array(tilePixels * 4);
          host.three.readRenderTargetPixels(last, 0, 0, tile.width, tile.height, out, undefined, index);
          return out;
        };
        const place = { x: tile.x, top, width: tile.width, height: tile.height, bottomUp: true };
        const states: TileStates = [attachment(0), data, errors, attachment(3), attachment(4), attachment(5)];
        kept.add(place, states);
      }
      readbackMs += performance.now() - readStart;
      for (let row = 0; row < tile.height; row++) {
        const src = (tile.height - 1 - row) * tile.width * 4;
        all.set(data.subarray(src, src + tile.width * 4), ((top + row) * width + tile.x) * 4);
      }
    }
  } finally {
    host.three.setRenderTarget(null);
    for (const target of [...targets, probeTarget]) target.dispose();
  }
  const result = { pixels: all, flagged, backwardMax: Math.sqrt(gpuBackward), draws, compileMs, readbackMs };
  return kept ? { ...result, kept: kept.finish() } : result;
}

/** The colorize pass's own uniforms (`deep/colorize.glsl`), beside its program's. */
export const COLORIZE_UNIFORMS = ['d_channels', 'd_step'] as const;

/** `width`×`height` channels of `raw` as the host's channels texture, the last one disposed; not uploaded. */
function channelsTexture(
  host: PassHost,
  raw: Float32Array,
  width: number,
  height: number,
): THREE.DataTexture {
  const res = resourcesOf(host);
  res.channels?.texture.dispose();
  const texture = new THREE.DataTexture(raw, width, height, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  res.channels = { raw, texture };
  return texture;
}

/** Rows of channels uploaded between two looks at the clock. */
const STAGE_ROWS = 16;

/**
 * Uploads a frame's channels (`raw`, the whole `size`) for `colorizeChannels`, in bands of rows with the page
 * given its turns between them: one upload of a screen-size frame's float channels would be a long task.
 * Rejects with an AbortError once `signal` fires.
 */
export async function stageChannels(
  host: PassHost,
  size: { readonly width: number; readonly height: number },
  raw: Float32Array,
  signal?: AbortSignal,
): Promise<void> {
  const res = resourcesOf(host);
  if (res.channels?.raw === raw) return;
  const { width, height } = size;
  const texture = channelsTexture(host, raw, width, height);
  // the storage first, then the rows: three.js uploads a texture's update ranges row by row
  texture.source.dataReady = false;
  texture.needsUpdate = true;
  host.three.initTexture(texture);
  texture.source.dataReady = true;
  let since = performance.now();
  for (let y = 0; y < height; y += STAGE_ROWS) {
    if (performance.now() - since > SLICE_MS) {
      await yieldToBrowser();
      throwIfAborted(signal);
      since = performance.now();
    }
    for (let row = y; row < Math.min(height, y + STAGE_ROWS); row++)
      texture.addUpdateRange(row * width * 4, width * 4);
    texture.needsUpdate = true;
    host.three.initTexture(texture);
  }
}

/**
 * Colors `raw` ([count, class, nu, trap] per pixel, rows from the top) into `target` (the canvas: null): the
 * frame's channels, or with `step` > 1 a coarse image's, one pixel per step×step block (its grid, about
 * 1/step² of the frame), which each block shows: the upload of a coarse image is that much smaller.
 */
export function colorizeChannels(
  host: PassHost,
  program: AssembledProgram,
  size: { readonly width: number; readonly height: number },
  raw: Float32Array,
  target: THREE.WebGLRenderTarget | null,
  step = 1,
): void {
  const mat = host.passMaterial(program, COLORIZE_UNIFORMS);
  const res = resourcesOf(host);
  // the channels' arrays are never written once handed over, so the same array is the same texture
  let texture = res.channels?.raw === raw ? res.channels.texture : undefined;
  if (!texture) {
    texture = channelsTexture(host, raw, Math.ceil(size.width / step), Math.ceil(size.height / step));
    texture.needsUpdate = true;
  }
  mat.uniforms.d_channels!.value = texture;
  mat.uniforms.d_step!.value = step;
  mat.uniforms.u_imageSize!.value = new THREE.Vector2(size.width, size.height);
  mat.uniforms.u_tileOrigin!.value = new THREE.Vector2(0, 0);
  host.drawPass(mat, target, { x: 0, y: 0, width: size.width, height: size.height });
}
