import * as THREE from 'three';
import {
  viewBla,
  viewBlaSliced,
  type BlaPair,
  type BlaTable,
  type ViewBla,
} from '../../precision/bla/linearBla.ts';
import { correctUnreliable } from '../../precision/correction/mirror.ts';
import { BLA_MAX_LEVELS } from '../../precision/pipeline/limits.ts';
import { publishDeepFrame } from '../../ui/deepStats.ts';
import { deepProbeParts, ORBIT_TEXTURE_WIDTH, type DeepPlan } from '../../precision/pipeline/plan.ts';
import { maxOffsetLog2, pixelGeometry, type DeepView } from '../../precision/pipeline/view.ts';
import { computeReferenceOrbit } from '../../precision/orbit/orbitClient.ts';
import type { OrbitArrays, ReferenceOrbit } from '../../precision/orbit/referenceOrbit.ts';
import { assemble } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import { DEFAULT_TILE_BUDGET, planTiles, type TileRect } from '../tiles.ts';
import { GLRenderer, passTarget, RenderAborted, type RenderOptions, type RenderStats } from './glRenderer.ts';
import { FULL_SCREEN_TRIANGLE } from './fullScreen.ts';

/**
 * Perturbation rendering on WebGL2, loaded only for deep views (the GL renderer imports it dynamically).
 * Passes: reference orbit (worker) → orbit and BLA textures → float32 delta passes in watchdog-sized tiles,
 * each followed by a probe that says how many pixels still run → CPU correction of the pixels the GPU marked
 * unreliable → (for images) a coloring pass over the channels.
 */
export interface DeepRenderStats extends RenderStats {
  readonly precision: 'perturbation' | 'perturbation-f64';
  /** pixels recomputed with double deltas */
  readonly corrected: number;
  /** the largest backward error of the final counts, in pixels */
  readonly backwardMax: number;
  /** BLA levels of the main orbit (0: none valid at this view) */
  readonly blaLevels: number;
  readonly blaMs: number;
  readonly correctedRate: number;
  readonly referenceMs: number;
  readonly referenceLength: number;
  readonly correctMs: number;
}

/**
 * One loop step (a perturbation iteration or a BLA skip, with the derivative and the backward error) costs
 * about eight plain float32 iterations (extended-exponent arithmetic, a BLA table lookup).
 */
const DEEP_COST = 8;

interface Resources {
  readonly scene: THREE.Scene;
  readonly camera: THREE.Camera;
  readonly mesh: THREE.Mesh;
  orbit?: {
    readonly orbit: ReferenceOrbit;
    readonly texture: THREE.DataTexture;
    readonly rebaseStart: number;
  };
  bla?: BlaEntry;
}

interface BlaEntry {
  readonly view: ViewBla;
  readonly texture: THREE.DataTexture;
  /** first entry of the rebase table in the texture */
  readonly rebaseEntry: number;
}

const resources = new WeakMap<GLRenderer, Resources>();

function resourcesOf(gl: GLRenderer): Resources {
  let res = resources.get(gl);
  if (res) return res;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(FULL_SCREEN_TRIANGLE), 2));
  geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(), Infinity);
  const mesh = new THREE.Mesh(geometry);
  mesh.frustumCulled = false;
  const scene = new THREE.Scene();
  scene.add(mesh);
  res = { scene, camera: new THREE.Camera(), mesh };
  resources.set(gl, res);
  return res;
}

function viewOf(spec: SceneSpec, plan: DeepPlan): DeepView {
  return {
    center: plan.center,
    scale: plan.scale,
    rotation: plan.rotation,
    width: spec.width,
    height: spec.height,
  };
}

function requirePlan(spec: SceneSpec): DeepPlan {
  if (!spec.deep) throw new Error('scene has no perturbation plan');
  return spec.deep;
}

function floatTexture(data: Float32Array, rows: number): THREE.DataTexture {
  const texture = new THREE.DataTexture(data, ORBIT_TEXTURE_WIDTH, rows, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return texture;
}

/** Orbit A then (for Julia) orbit B in one RGBA32F texture: (mx, my, e, 0) per point. */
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
function blaTables(res: Resources, orbit: ReferenceOrbit, plan: DeepPlan, logMaxDc: number): BlaEntry {
  const view = viewBla(orbit, plan.plane === 'parameter', plan.power, logMaxDc);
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

/** Shortest pass worth a draw of its own: below it, draw overhead would dominate. */
const MIN_PASS_STEPS = 256;

/** Longest pass even for a tiny image: progress keeps moving and a cancel waits for one pass at most. */
const MAX_PASS_STEPS = 65536;

/** Loop steps one pass of this tile may run within the pixel-iteration budget of one draw. */
function passLength(budget: number, tile: TileRect): number {
  const fit = Math.floor(budget / (DEEP_COST * tile.width * tile.height));
  return Math.max(1, Math.min(MAX_PASS_STEPS, fit));
}

/**
 * Passes a tile may need at most: every step advances a pixel by at least one iteration, so
 * ceil(maxiter / steps) passes finish every pixel; the probe usually stops far earlier.
 */
function maxPasses(maxiter: number, steps: number): number {
  return Math.max(1, Math.ceil(maxiter / steps));
}

/** The probe's cell: one texel counts an 8×8 block. */
const PROBE_BLOCK = 8;

/** Resolves once the GPU has finished the commands issued so far (a fence, polled between tasks). */
async function gpuDone(gl: GLRenderer): Promise<void> {
  await gl.finish();
  // the shared wait returns on a lost context; a deep render must fail then rather than read garbage
  if (gl.three.getContext().isContextLost()) throw new Error('the GPU context was lost during a deep render');
}

/** The probe program (compiled once, cached with the renderer's programs). */
function probeMaterial(gl: GLRenderer): THREE.RawShaderMaterial {
  const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: deepProbeParts() });
  return gl.passMaterial(program, ['d_state1', 'd_tileSize']);
}

/** Queues the probe of the last pass: per 8×8 block of the tile, the pixels still iterating. */
function drawProbe(
  gl: GLRenderer,
  res: Resources,
  probe: THREE.RawShaderMaterial,
  state: THREE.WebGLRenderTarget,
  target: THREE.WebGLRenderTarget,
  tile: TileRect,
): void {
  probe.uniforms.d_state1!.value = state.textures[1];
  probe.uniforms.d_tileSize!.value = new THREE.Vector2(tile.width, tile.height);
  res.mesh.material = probe;
  gl.three.setRenderTarget(target);
  gl.three.setViewport(0, 0, Math.ceil(tile.width / PROBE_BLOCK), Math.ceil(tile.height / PROBE_BLOCK));
  gl.three.render(res.scene, res.camera);
}

/**
 * Pixels still iterating, read back from the probe. Called once the GPU's fence has passed: reading earlier
 * would block the page for the whole pass.
 */
function readProbe(gl: GLRenderer, target: THREE.WebGLRenderTarget, tile: TileRect): number {
  const w = Math.ceil(tile.width / PROBE_BLOCK);
  const h = Math.ceil(tile.height / PROBE_BLOCK);
  const data = new Float32Array(w * h * 4);
  gl.three.readRenderTargetPixels(target, 0, 0, w, h, data);
  let running = 0;
  for (let k = 0; k < w * h; k++) running += data[4 * k]!;
  return running;
}

/** Raw channels [count, class, nu, trap] rows from the top, corrected. */
export async function renderDeepRaw(
  gl: GLRenderer,
  spec: SceneSpec,
  opts: RenderOptions = {},
): Promise<{ pixels: Float32Array; stats: DeepRenderStats; orbit: ReferenceOrbit }> {
  const plan = requirePlan(spec);
  const view = viewOf(spec, plan);
  const geometry = pixelGeometry(view);
  const start = performance.now();
  const orbit = await computeReferenceOrbit(
    {
      plane: plan.plane,
      power: plan.power,
      center: plan.center,
      ...(plan.c ? { c: plan.c } : {}),
      maxiter: plan.maxiter,
      bailout: plan.bailout,
      bits: geometry.bits,
    },
    opts.signal,
  );
  const referenceMs = performance.now() - start;
  if (opts.signal?.aborted) throw new RenderAborted();
  // The BLA tables in slices, so a long orbit's do not freeze the page; both paths below find them built.
  await viewBlaSliced(
    orbit,
    plan.plane === 'parameter',
    plan.power,
    maxOffsetLog2(spec.width, spec.height, geometry),
    opts.signal,
  ).catch(abortedAs(opts.signal));
  if (plan.deltas === 'double')
    return { ...(await cpuChannels(spec, plan, orbit, opts, { start, referenceMs })), orbit };

  const res = resourcesOf(gl);
  const program = GLRenderer.program(spec, 'raw');
  const compileStart = performance.now();
  const mat = gl.passMaterial(program, [
    'd_orbit',
    'd_bla',
    'd_state0',
    'd_state1',
    'd_state2',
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
  const probe = probeMaterial(gl);
  const compileMs = performance.now() - compileStart;
  const tex = orbitTexture(res, orbit);
  const bla = blaTables(res, orbit, plan, maxOffsetLog2(spec.width, spec.height, geometry));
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
  u.u_imageSize!.value = new THREE.Vector2(spec.width, spec.height);

  const budget = opts.tileBudget ?? DEFAULT_TILE_BUDGET;
  const maxSide = Math.min(gl.maxTextureSize, 4096);
  const tiles = planTiles(spec.width, spec.height, DEEP_COST * Math.min(plan.maxiter, MIN_PASS_STEPS), {
    budget,
    maxSide,
  });
  const tileW = Math.max(...tiles.map((t) => t.width));
  const tileH = Math.max(...tiles.map((t) => t.height));
  // two states, ping-ponged: a pass reads one and writes the other
  const targets = [
    passTarget(tileW, tileH, THREE.FloatType, 3),
    passTarget(tileW, tileH, THREE.FloatType, 3),
  ] as const;
  const probeTarget = passTarget(
    Math.ceil(tileW / PROBE_BLOCK),
    Math.ceil(tileH / PROBE_BLOCK),
    THREE.FloatType,
  );
  const all = new Float32Array(spec.width * spec.height * 4);
  const totalPixels = spec.width * spec.height;
  let donePixels = 0;
  let draws = 0;
  let gpuBackward = 0;
  let flagged = 0;
  try {
    for (const tile of tiles) {
      u.u_tileOrigin!.value = new THREE.Vector2(tile.x, tile.y);
      const steps = passLength(budget, tile);
      const limit = maxPasses(plan.maxiter, steps);
      u.d_passSteps!.value = steps;
      let read = 0;
      const tilePixels = tile.width * tile.height;
      for (let pass = 0; pass < limit; pass++) {
        if (opts.signal?.aborted) throw new RenderAborted();
        const write = 1 - read;
        u.d_state0!.value = targets[read].textures[0];
        u.d_state1!.value = targets[read].textures[1];
        u.d_state2!.value = targets[read].textures[2];
        u.d_firstPass!.value = pass === 0 ? 1 : 0;
        // set again each pass: other work may have run on this context while the last one finished
        res.mesh.material = mat;
        gl.three.setRenderTarget(targets[write]);
        gl.three.setViewport(0, 0, tile.width, tile.height);
        gl.three.render(res.scene, res.camera);
        draws++;
        read = write;
        drawProbe(gl, res, probe, targets[read], probeTarget, tile);
        // wait for each draw: keeps the page responsive, the queue shallow and cancelling prompt
        await gpuDone(gl);
        const running = readProbe(gl, probeTarget, tile);
        opts.onProgress?.(donePixels + tilePixels - running, totalPixels + 1);
        if (running === 0) break;
      }
      donePixels += tilePixels;
      const data = new Float32Array(tile.width * tile.height * 4);
      // attachment 1 holds the raw channels, attachment 2 the backward error (β² in .w)
      gl.three.readRenderTargetPixels(targets[read], 0, 0, tile.width, tile.height, data, undefined, 1);
      const errors = new Float32Array(tile.width * tile.height * 4);
      gl.three.readRenderTargetPixels(targets[read], 0, 0, tile.width, tile.height, errors, undefined, 2);
      // the counts the CPU will not recompute keep the GPU's backward error
      for (let k = 0; k < tile.width * tile.height; k++)
        if (data[4 * k + 1]! < 2) gpuBackward = Math.max(gpuBackward, errors[4 * k + 3]!);
        else flagged++;
      // GL rows run from the bottom; the output runs from the top
      const top = spec.height - tile.y - tile.height;
      for (let row = 0; row < tile.height; row++) {
        const src = (tile.height - 1 - row) * tile.width * 4;
        all.set(data.subarray(src, src + tile.width * 4), ((top + row) * spec.width + tile.x) * 4);
      }
    }
  } finally {
    gl.three.setRenderTarget(null);
    for (const target of [...targets, probeTarget]) target.dispose();
  }
  const correctStart = performance.now();
  const correction =
    flagged > 0
      ? await correct(all, spec, plan, orbit, bla.view.tables, opts.signal)
      : { corrected: 0, backwardMax: 0 };
  const corrected = correction.corrected;
  const backwardMax = Math.max(Math.sqrt(gpuBackward), correction.backwardMax);
  const correctMs = performance.now() - correctStart;
  opts.onProgress?.(totalPixels + 1, totalPixels + 1);
  const end = performance.now();
  return {
    pixels: all,
    orbit,
    stats: {
      ms: end - start,
      compileMs,
      tiles: draws,
      precision: 'perturbation',
      corrected,
      correctedRate: corrected / totalPixels,
      backwardMax,
      blaLevels: bla.view.tables.main.levels,
      blaMs: bla.view.ms,
      referenceMs,
      referenceLength: orbit.main.length,
      correctMs,
    },
  };
}

/**
 * Recomputes the pixels the GPU flagged (class + 2): in the worker pool with double deltas where the pixels
 * are inside the double range, else on the main thread with the extended-exponent mirror.
 */
async function correct(
  raw: Float32Array,
  spec: SceneSpec,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  tables: BlaPair,
  signal?: AbortSignal,
): Promise<{ corrected: number; backwardMax: number }> {
  const view = viewOf(spec, plan);
  const keepTrap = spec.coloring.needs.includes('trap');
  const aborted = () => {
    if (signal?.aborted) throw new RenderAborted();
  };
  if (plan.correction === 'pool') {
    const { correctWithDoubles } = await import('../../precision/pipeline/doubleDeltas.ts');
    return correctWithDoubles(raw, view, plan, orbit, keepTrap, tables, signal).catch(abortedAs(signal));
  }
  return correctUnreliable(raw, view, plan, orbit, keepTrap, tables, aborted);
}

/** A rejection handler: the precision modules' own AbortError of a cancelled render becomes the renderer's. */
function abortedAs(signal: AbortSignal | undefined): (error: unknown) => never {
  return (error) => {
    if (signal?.aborted) throw new RenderAborted();
    throw error;
  };
}

/** The channels of a double-delta plan, iterated by the CPU's worker pool (`precision/pipeline/doubleDeltas.ts`). */
async function cpuChannels(
  spec: SceneSpec,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  opts: RenderOptions,
  times: { readonly start: number; readonly referenceMs: number },
): Promise<{ pixels: Float32Array; stats: DeepRenderStats }> {
  const { doubleDeltaChannels } = await import('../../precision/pipeline/doubleDeltas.ts');
  const total = spec.width * spec.height;
  const keepTrap = spec.coloring.needs.includes('trap');
  const result = await doubleDeltaChannels(viewOf(spec, plan), plan, orbit, keepTrap, {
    ...(opts.signal ? { signal: opts.signal } : {}),
    // the last step (correction, coloring) shows as the final sliver of progress
    onProgress: (done) => opts.onProgress?.(done, total + 1),
  }).catch(abortedAs(opts.signal));
  opts.onProgress?.(total + 1, total + 1);
  return {
    pixels: result.pixels,
    stats: {
      ms: performance.now() - times.start,
      compileMs: 0,
      tiles: 1,
      precision: 'perturbation-f64',
      corrected: result.corrected,
      correctedRate: result.corrected / total,
      backwardMax: result.backwardMax,
      blaLevels: result.blaLevels,
      blaMs: result.blaMs,
      referenceMs: times.referenceMs,
      referenceLength: orbit.main.length,
      correctMs: result.correctMs,
    },
  };
}

/** Colors corrected channels into the current render target (the canvas when null). */
function colorize(gl: GLRenderer, spec: SceneSpec, raw: Float32Array): void {
  const res = resourcesOf(gl);
  const program = GLRenderer.program(spec, 'color');
  const mat = gl.passMaterial(program, ['d_channels']);
  const texture = new THREE.DataTexture(raw, spec.width, spec.height, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  try {
    mat.uniforms.d_channels!.value = texture;
    mat.uniforms.u_imageSize!.value = new THREE.Vector2(spec.width, spec.height);
    mat.uniforms.u_tileOrigin!.value = new THREE.Vector2(0, 0);
    res.mesh.material = mat;
    gl.three.render(res.scene, res.camera);
  } finally {
    texture.dispose();
  }
}

export async function renderDeepToCanvas(
  gl: GLRenderer,
  spec: SceneSpec,
  opts: RenderOptions = {},
): Promise<DeepRenderStats> {
  const { pixels, stats } = await renderDeepRaw(gl, spec, opts);
  const size = new THREE.Vector2();
  gl.three.getSize(size);
  if (size.x !== spec.width || size.y !== spec.height) gl.three.setSize(spec.width, spec.height, false);
  gl.three.setRenderTarget(null);
  gl.three.setViewport(0, 0, spec.width, spec.height);
  const start = performance.now();
  colorize(gl, spec, pixels);
  publishDeepFrame(spec, { ...stats, draws: stats.tiles });
  return { ...stats, ms: stats.ms + performance.now() - start };
}

/** RGBA8 rows from the top. */
export async function renderDeepPixels(
  gl: GLRenderer,
  spec: SceneSpec,
  opts: RenderOptions = {},
): Promise<{ pixels: Uint8Array; stats: DeepRenderStats }> {
  const { pixels: raw, stats } = await renderDeepRaw(gl, spec, opts);
  const start = performance.now();
  const target = passTarget(spec.width, spec.height, THREE.UnsignedByteType);
  const out = new Uint8Array(spec.width * spec.height * 4);
  try {
    gl.three.setRenderTarget(target);
    gl.three.setViewport(0, 0, spec.width, spec.height);
    colorize(gl, spec, raw);
    const data = new Uint8Array(spec.width * spec.height * 4);
    gl.three.readRenderTargetPixels(target, 0, 0, spec.width, spec.height, data);
    const row = spec.width * 4;
    for (let y = 0; y < spec.height; y++)
      out.set(data.subarray((spec.height - 1 - y) * row, (spec.height - y) * row), y * row);
  } finally {
    gl.three.setRenderTarget(null);
    target.dispose();
  }
  return { pixels: out, stats: { ...stats, ms: stats.ms + performance.now() - start } };
}
