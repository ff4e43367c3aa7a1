import * as THREE from 'three';
import { correctUnreliable } from '../../precision/correct.ts';
import { publishDeepFrame } from '../../precision/deepFrame.ts';
import { ORBIT_TEXTURE_WIDTH, type DeepPlan } from '../../precision/deepScene.ts';
import { pixelGeometry, type DeepView } from '../../precision/deepView.ts';
import { computeReferenceOrbit } from '../../precision/orbitClient.ts';
import type { OrbitArrays, ReferenceOrbit } from '../../precision/referenceOrbit.ts';
import type { AssembledProgram } from '../../shaders/assemble.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import { DEFAULT_TILE_BUDGET, planTiles, type TileRect } from '../tiles.ts';
import {
  FULL_SCREEN_VERTEX,
  GLRenderer,
  RenderAborted,
  uniformValue,
  type RenderOptions,
  type RenderStats,
} from './glRenderer.ts';

/**
 * Perturbation rendering on WebGL2, loaded only for deep views (the GL renderer imports it dynamically).
 * Passes: reference orbit (worker) → orbit texture → float32 delta pass in watchdog-sized tiles → CPU
 * correction of the pixels the GPU marked unreliable → (for images) a coloring pass over the channels.
 */
export interface DeepRenderStats extends RenderStats {
  readonly precision: 'perturbation';
  /** pixels recomputed with double deltas */
  readonly corrected: number;
  readonly correctedRate: number;
  readonly referenceMs: number;
  readonly referenceLength: number;
  readonly correctMs: number;
}

/** One perturbation iteration costs about four plain float32 iterations (extended-exponent arithmetic). */
const DEEP_COST = 4;

interface Resources {
  readonly scene: THREE.Scene;
  readonly camera: THREE.Camera;
  readonly mesh: THREE.Mesh;
  readonly materials: Map<string, THREE.RawShaderMaterial>;
  orbit?: {
    readonly orbit: ReferenceOrbit;
    readonly texture: THREE.DataTexture;
    readonly rebaseStart: number;
  };
}

const resources = new WeakMap<GLRenderer, Resources>();

function resourcesOf(gl: GLRenderer): Resources {
  let res = resources.get(gl);
  if (res) return res;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array([-1, -1, 3, -1, -1, 3]), 2));
  geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(), Infinity);
  const mesh = new THREE.Mesh(geometry);
  mesh.frustumCulled = false;
  const scene = new THREE.Scene();
  scene.add(mesh);
  res = { scene, camera: new THREE.Camera(), mesh, materials: new Map() };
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
  const texture = new THREE.DataTexture(data, ORBIT_TEXTURE_WIDTH, rows, THREE.RGBAFormat, THREE.FloatType);
  texture.minFilter = THREE.NearestFilter;
  texture.magFilter = THREE.NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  const entry = { orbit, texture, rebaseStart: parts.length === 1 ? 0 : orbit.main.length };
  res.orbit = entry;
  return entry;
}

/** Compiles on first use; throws with the driver's log when the program does not link. */
function material(
  gl: GLRenderer,
  res: Resources,
  program: AssembledProgram,
  extra: readonly string[],
): THREE.RawShaderMaterial {
  let mat = res.materials.get(program.source);
  if (mat) {
    // one source serves views that differ only in uniform values
    for (const [name, value] of Object.entries(program.uniforms))
      mat.uniforms[name]!.value = uniformValue(value);
    return mat;
  }
  const uniforms: Record<string, THREE.IUniform> = {};
  for (const name of [...Object.keys(program.uniforms), ...extra, 'u_imageSize', 'u_tileOrigin']) {
    uniforms[name] = { value: name in program.uniforms ? uniformValue(program.uniforms[name]!) : 0 };
  }
  mat = new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: FULL_SCREEN_VERTEX,
    fragmentShader: program.source,
    uniforms,
    depthTest: false,
    depthWrite: false,
  });
  let failure: string | undefined;
  const previous = gl.three.debug.onShaderError;
  gl.three.debug.onShaderError = (ctx, prog, vs, fs) => {
    failure =
      (ctx.getShaderInfoLog(fs) || '') +
      (ctx.getShaderInfoLog(vs) || '') +
      (ctx.getProgramInfoLog(prog) || '');
  };
  try {
    res.mesh.material = mat;
    gl.three.compile(res.scene, res.camera);
  } finally {
    gl.three.debug.onShaderError = previous;
  }
  if (failure !== undefined) {
    mat.dispose();
    throw new Error(`deep shader failed to compile: ${failure}`);
  }
  // keep a handful: a deep session alternates few programs
  if (res.materials.size >= 8) {
    const [oldKey, old] = res.materials.entries().next().value!;
    old.dispose();
    res.materials.delete(oldKey);
  }
  res.materials.set(program.source, mat);
  return mat;
}

/** Shortest pass worth a draw of its own: below it, draw overhead would dominate. */
const MIN_PASS_ITERATIONS = 256;

/** Longest pass even for a tiny image: progress keeps moving and a cancel waits for one pass at most. */
const MAX_PASS_ITERATIONS = 65536;

/** Iterations one pass of this tile may run within the pixel-iteration budget of one draw. */
export function passLength(budget: number, tile: TileRect): number {
  const fit = Math.floor(budget / (DEEP_COST * tile.width * tile.height));
  return Math.max(1, Math.min(MAX_PASS_ITERATIONS, fit));
}

/** [start, end) iteration ranges covering firstN..maxiter, `length` iterations each. */
export function passRanges(firstN: number, maxiter: number, length: number): [number, number][] {
  const ranges: [number, number][] = [];
  for (let n = firstN; n <= maxiter; n += length) ranges.push([n, Math.min(n + length, maxiter + 1)]);
  // maxiter 0 for Mandelbrot: one pass still writes the initial state
  if (ranges.length === 0) ranges.push([firstN, firstN]);
  return ranges;
}

function stateTarget(width: number, height: number): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(width, height, {
    count: 2,
    type: THREE.FloatType,
    format: THREE.RGBAFormat,
    depthBuffer: false,
    stencilBuffer: false,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    generateMipmaps: false,
  });
}

/** Resolves once the GPU has finished the commands issued so far (a fence, polled between tasks). */
async function gpuDone(gl: GLRenderer): Promise<void> {
  await gl.finish();
  // the shared wait returns on a lost context; a deep render must fail then rather than read garbage
  if (gl.three.getContext().isContextLost()) throw new Error('the GPU context was lost during a deep render');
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
      fractal: plan.fractal,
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

  const res = resourcesOf(gl);
  const program = GLRenderer.program(spec, 'raw');
  const compileStart = performance.now();
  const mat = material(gl, res, program, [
    'd_orbit',
    'd_state0',
    'd_state1',
    'd_mainLength',
    'd_rebaseStart',
    'd_rebaseLength',
    'd_passStart',
    'd_passEnd',
    'r_pixelMant',
    'r_pixelExp',
  ]);
  const compileMs = performance.now() - compileStart;
  const tex = orbitTexture(res, orbit);
  mat.uniforms.d_orbit!.value = tex.texture;
  mat.uniforms.d_mainLength!.value = orbit.main.length;
  mat.uniforms.d_rebaseStart!.value = tex.rebaseStart;
  mat.uniforms.d_rebaseLength!.value = orbit.rebase.length;
  mat.uniforms.r_pixelMant!.value = geometry.mant;
  mat.uniforms.r_pixelExp!.value = geometry.exp;
  mat.uniforms.u_imageSize!.value = new THREE.Vector2(spec.width, spec.height);
  res.mesh.material = mat;

  const budget = opts.tileBudget ?? DEFAULT_TILE_BUDGET;
  const maxSide = Math.min(gl.maxTextureSize, 4096);
  const tiles = planTiles(spec.width, spec.height, DEEP_COST * Math.min(plan.maxiter, MIN_PASS_ITERATIONS), {
    budget,
    maxSide,
  });
  const firstN = plan.fractal === 'julia' ? 0 : 1;
  const schedule = tiles.map((tile) => passRanges(firstN, plan.maxiter, passLength(budget, tile)));
  const totalDraws = schedule.reduce((n, passes) => n + passes.length, 0);
  const tileW = Math.max(...tiles.map((t) => t.width));
  const tileH = Math.max(...tiles.map((t) => t.height));
  // two states, ping-ponged: a pass reads one and writes the other
  const targets = [stateTarget(tileW, tileH), stateTarget(tileW, tileH)] as const;
  const all = new Float32Array(spec.width * spec.height * 4);
  let draws = 0;
  try {
    for (let k = 0; k < tiles.length; k++) {
      const tile = tiles[k]!;
      mat.uniforms.u_tileOrigin!.value = new THREE.Vector2(tile.x, tile.y);
      let read = 0;
      for (const [passStart, passEnd] of schedule[k]!) {
        if (opts.signal?.aborted) throw new RenderAborted();
        const write = 1 - read;
        mat.uniforms.d_state0!.value = targets[read].textures[0];
        mat.uniforms.d_state1!.value = targets[read].textures[1];
        mat.uniforms.d_passStart!.value = passStart;
        mat.uniforms.d_passEnd!.value = passEnd;
        // set again each pass: other work may have run on this context while the last one finished
        res.mesh.material = mat;
        gl.three.setRenderTarget(targets[write]);
        gl.three.setViewport(0, 0, tile.width, tile.height);
        gl.three.render(res.scene, res.camera);
        read = write;
        // wait for each draw: keeps the page responsive, the queue shallow and cancelling prompt
        await gpuDone(gl);
        opts.onProgress?.(++draws, totalDraws + 1);
      }
      const data = new Float32Array(tile.width * tile.height * 4);
      // attachment 1 holds the raw channels
      gl.three.readRenderTargetPixels(targets[read], 0, 0, tile.width, tile.height, data, undefined, 1);
      // GL rows run from the bottom; the output runs from the top
      const top = spec.height - tile.y - tile.height;
      for (let row = 0; row < tile.height; row++) {
        const src = (tile.height - 1 - row) * tile.width * 4;
        all.set(data.subarray(src, src + tile.width * 4), ((top + row) * spec.width + tile.x) * 4);
      }
    }
  } finally {
    gl.three.setRenderTarget(null);
    for (const target of targets) target.dispose();
  }
  const correctStart = performance.now();
  const keepTrap = spec.coloring.needs.includes('trap');
  const corrected = correctUnreliable(all, view, plan, orbit, keepTrap);
  const correctMs = performance.now() - correctStart;
  opts.onProgress?.(totalDraws + 1, totalDraws + 1);
  const end = performance.now();
  return {
    pixels: all,
    orbit,
    stats: {
      ms: end - start,
      compileMs,
      tiles: totalDraws,
      precision: 'perturbation',
      corrected,
      correctedRate: corrected / (spec.width * spec.height),
      referenceMs,
      referenceLength: orbit.main.length,
      correctMs,
    },
  };
}

/** Colors corrected channels into the current render target (the canvas when null). */
function colorize(gl: GLRenderer, spec: SceneSpec, raw: Float32Array): void {
  const res = resourcesOf(gl);
  const program = GLRenderer.program(spec, 'color');
  const mat = material(gl, res, program, ['d_channels']);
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
  const target = new THREE.WebGLRenderTarget(spec.width, spec.height, {
    type: THREE.UnsignedByteType,
    format: THREE.RGBAFormat,
    depthBuffer: false,
    stencilBuffer: false,
    generateMipmaps: false,
  });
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
