import type { UniformValue } from '../../plugins/types.ts';
import { awaitsDevice, type SceneSpec } from '../../scene/sceneSpec.ts';
import { MAX_TILE_SIDE, planTiles } from '../tiles.ts';
import { yieldToBrowser } from '../../core/work.ts';
import { CONTEXT_ATTRIBUTES, fencePassed, FULL_SCREEN_TRIANGLE, FULL_SCREEN_VERTEX } from './fullScreen.ts';
import { sceneProgram } from './sceneProgram.ts';

/**
 * The app's first picture drawn with raw WebGL2, before three.js has loaded: loading three.js and building
 * its renderer cost more than the draw itself on a software GPU. It compiles the program the three.js
 * renderer would (`sceneProgram`), draws it in the same watchdog-sized tiles into the canvas's one WebGL2
 * context, and leaves the context in its default state, so `GLRenderer` adopts it afterwards without a
 * second context or a flicker.
 */

/** GL enums of the uniform types (WebGL2RenderingContext does not exist outside a browser). */
const GL = {
  FLOAT: 0x1406,
  FLOAT_VEC2: 0x8b50,
  FLOAT_VEC3: 0x8b51,
  FLOAT_VEC4: 0x8b52,
  INT: 0x1404,
  INT_VEC2: 0x8b53,
  INT_VEC3: 0x8b54,
  INT_VEC4: 0x8b55,
  BOOL: 0x8b56,
  BOOL_VEC2: 0x8b57,
  BOOL_VEC3: 0x8b58,
  BOOL_VEC4: 0x8b59,
  UNSIGNED_INT: 0x1405,
  FLOAT_MAT2: 0x8b5a,
  FLOAT_MAT3: 0x8b5b,
  FLOAT_MAT4: 0x8b5c,
} as const;

/** Most tiles of a first frame drawn out of sight and shown whole (the default scene has 4). */
const QUICK_TILES = 4;

/** One `gl.uniform*v` call: which family, how many components per element, the data. */
export type UniformSetting =
  | { readonly kind: 'float'; readonly size: 1 | 2 | 3 | 4; readonly data: Float32Array }
  | { readonly kind: 'int'; readonly size: 1 | 2 | 3 | 4; readonly data: Int32Array }
  | { readonly kind: 'uint'; readonly data: Uint32Array }
  | { readonly kind: 'matrix'; readonly size: 2 | 3 | 4; readonly data: Float32Array };

const VECTOR: Readonly<Record<number, readonly ['float' | 'int', 1 | 2 | 3 | 4]>> = {
  [GL.FLOAT]: ['float', 1],
  [GL.FLOAT_VEC2]: ['float', 2],
  [GL.FLOAT_VEC3]: ['float', 3],
  [GL.FLOAT_VEC4]: ['float', 4],
  [GL.INT]: ['int', 1],
  [GL.INT_VEC2]: ['int', 2],
  [GL.INT_VEC3]: ['int', 3],
  [GL.INT_VEC4]: ['int', 4],
  [GL.BOOL]: ['int', 1],
  [GL.BOOL_VEC2]: ['int', 2],
  [GL.BOOL_VEC3]: ['int', 3],
  [GL.BOOL_VEC4]: ['int', 4],
};

const MATRIX: Readonly<Record<number, 2 | 3 | 4>> = {
  [GL.FLOAT_MAT2]: 2,
  [GL.FLOAT_MAT3]: 3,
  [GL.FLOAT_MAT4]: 4,
};

/**
 * How a plugin's uniform value is uploaded to an active uniform of GL type `type` — what three.js does for a
 * RawShaderMaterial: booleans as 0/1, ints truncated, vectors and arrays of vectors flattened. Undefined for
 * a type the first frame does not upload (samplers: the scenes it draws have none), so the caller leaves
 * that scene to three.js.
 */
export function uniformSetting(type: number, value: UniformValue): UniformSetting | undefined {
  const flat =
    typeof value === 'number' || typeof value === 'boolean'
      ? [Number(value)]
      : (value as readonly (number | readonly number[])[]).flat();
  const vector = VECTOR[type];
  if (vector) {
    const [kind, size] = vector;
    return kind === 'float'
      ? { kind, size, data: Float32Array.from(flat) }
      : { kind, size, data: Int32Array.from(flat, Math.trunc) };
  }
  if (type === GL.UNSIGNED_INT) return { kind: 'uint', data: Uint32Array.from(flat, Math.trunc) };
  const matrix = MATRIX[type];
  if (matrix) return { kind: 'matrix', size: matrix, data: Float32Array.from(flat) };
  return undefined;
}

function applyUniform(gl: WebGL2RenderingContext, at: WebGLUniformLocation, s: UniformSetting): void {
  switch (s.kind) {
    case 'float':
      if (s.size === 1) gl.uniform1fv(at, s.data);
      else if (s.size === 2) gl.uniform2fv(at, s.data);
      else if (s.size === 3) gl.uniform3fv(at, s.data);
      else gl.uniform4fv(at, s.data);
      return;
    case 'int':
      if (s.size === 1) gl.uniform1iv(at, s.data);
      else if (s.size === 2) gl.uniform2iv(at, s.data);
      else if (s.size === 3) gl.uniform3iv(at, s.data);
      else gl.uniform4iv(at, s.data);
      return;
    case 'uint':
      gl.uniform1uiv(at, s.data);
      return;
    case 'matrix':
      if (s.size === 2) gl.uniformMatrix2fv(at, false, s.data);
      else if (s.size === 3) gl.uniformMatrix3fv(at, false, s.data);
      else gl.uniformMatrix4fv(at, false, s.data);
  }
}

/**
 * Whether the first frame of this scene can be drawn here: a single-pass WebGL2 program whose precision
 * does not wait on the device (this frame never records it; see `awaitsDevice`).
 */
export function drawsFirstFrame(spec: SceneSpec): boolean {
  return (
    spec.renderer === 'webgl2' && spec.program !== undefined && spec.deep === undefined && !awaitsDevice(spec)
  );
}

/** The canvas's WebGL2 context, created at the scene's size (resizing a drawing buffer costs a reallocation). */
export function firstFrameContext(
  canvas: HTMLCanvasElement,
  size: { width: number; height: number },
): WebGL2RenderingContext | null {
  if (canvas.width !== size.width) canvas.width = size.width;
  if (canvas.height !== size.height) canvas.height = size.height;
  return canvas.getContext('webgl2', CONTEXT_ATTRIBUTES);
}

export interface FirstFrameOptions {
  readonly signal?: AbortSignal;
  readonly onProgress?: (done: number, total: number) => void;
}

export interface FirstFrameStats {
  /** from the first draw to the finished last tile */
  readonly ms: number;
  readonly compileMs: number;
  readonly tiles: number;
}

/**
 * Draws `spec` into the context's canvas. Resolves with the stats; `'aborted'` when the signal fired or the
 * context was lost (the canvas may hold part of the picture); `'unsupported'` when the program needs
 * something only the three.js renderer provides, before anything was drawn. Throws when the program fails
 * to compile, as the three.js renderer would.
 */
export async function drawFirstFrame(
  gl: WebGL2RenderingContext,
  spec: SceneSpec,
  opts: FirstFrameOptions = {},
): Promise<FirstFrameStats | 'aborted' | 'unsupported'> {
  const assembled = sceneProgram(spec, 'color');
  const { width, height } = spec;
  if (gl.canvas.width !== width) gl.canvas.width = width;
  if (gl.canvas.height !== height) gl.canvas.height = height;
  const stopped = () => opts.signal?.aborted === true || gl.isContextLost();
  const vs = gl.createShader(gl.VERTEX_SHADER)!;
  const fs = gl.createShader(gl.FRAGMENT_SHADER)!;
  const program = gl.createProgram();
  const buffer = gl.createBuffer();
  const vao = gl.createVertexArray();
  const fences: (WebGLSync | null)[] = [];
  try {
    const compileStart = performance.now();
    gl.shaderSource(vs, `#version 300 es\n${FULL_SCREEN_VERTEX}`);
    gl.shaderSource(fs, `#version 300 es\n${assembled.source}`);
    gl.compileShader(vs);
    gl.compileShader(fs);
    gl.attachShader(program, vs);
    gl.attachShader(program, fs);
    gl.bindAttribLocation(program, 0, 'position');
    gl.linkProgram(program);
    // With parallel compilation the page stays free (modules load, the DOM builds) while the GPU compiles.
    const parallel = gl.getExtension('KHR_parallel_shader_compile');
    if (parallel) {
      while (!gl.getProgramParameter(program, parallel.COMPLETION_STATUS_KHR)) {
        await yieldToBrowser();
        if (stopped()) return 'aborted';
      }
    }
    if (stopped()) return 'aborted';
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      const log =
        (gl.getShaderInfoLog(fs) ?? '') +
        (gl.getShaderInfoLog(vs) ?? '') +
        (gl.getProgramInfoLog(program) ?? '');
      throw new Error(`shader failed to compile: ${log}`);
    }
    gl.useProgram(program);
    if (!setUniforms(gl, program, assembled.uniforms, { width, height })) return 'unsupported';

    gl.bindVertexArray(vao);
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(FULL_SCREEN_TRIANGLE), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, width, height);
    gl.disable(gl.BLEND);
    gl.enable(gl.SCISSOR_TEST);
    const compileMs = performance.now() - compileStart;
    // linked by ANGLE; SwiftShader turns it into machine code at the first draw
    performance.mark('chaos:first-program-linked');

    // The tiles and the pacing of GLRenderer.renderToCanvas: each tile one draw, two in flight at most.
    const tiles = planTiles(width, height, spec.pixelCost, { maxSide: MAX_TILE_SIDE });
    // A quick frame is shown whole: while the canvas is on screen, each frame the compositor presents waits
    // for the tiles in flight and, headless or in software, reads the page back. With nothing to show
    // between them, its tiles go in one batch. A long one keeps the pacing and shows its tiles as they finish.
    const quick = tiles.length <= QUICK_TILES;
    if (quick) setVisibility(gl, 'hidden');
    const start = performance.now();
    for (let k = 0; k < tiles.length; k++) {
      if (stopped()) return 'aborted';
      const tile = tiles[k]!;
      gl.scissor(tile.x, tile.y, tile.width, tile.height);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
      gl.flush();
      fences.push(fence);
      if (k >= 1 && !quick) {
        if (!(await fencePassed(gl, fences[k - 1]))) return 'aborted';
        opts.onProgress?.(k, tiles.length);
      }
    }
    if (!(await fencePassed(gl, fences[fences.length - 1]))) return 'aborted';
    opts.onProgress?.(tiles.length, tiles.length);
    return { ms: performance.now() - start, compileMs, tiles: tiles.length };
  } finally {
    setVisibility(gl, '');
    // Back to the default state three.js assumes of a fresh context.
    gl.disable(gl.SCISSOR_TEST);
    gl.scissor(0, 0, width, height);
    gl.useProgram(null);
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ARRAY_BUFFER, null);
    for (const fence of fences) if (fence) gl.deleteSync(fence);
    gl.deleteVertexArray(vao);
    gl.deleteBuffer(buffer);
    gl.deleteProgram(program);
    gl.deleteShader(vs);
    gl.deleteShader(fs);
  }
}

/** The canvas's CSS visibility (an OffscreenCanvas has none). */
function setVisibility(gl: WebGL2RenderingContext, visibility: '' | 'hidden'): void {
  const canvas = gl.canvas;
  if ('style' in canvas) canvas.style.visibility = visibility;
}

/** Uploads every active uniform; false when one has a type `uniformSetting` does not handle. */
function setUniforms(
  gl: WebGL2RenderingContext,
  program: WebGLProgram,
  values: Readonly<Record<string, UniformValue>>,
  size: { width: number; height: number },
): boolean {
  // The whole image is one viewport and tiles are scissored, as in GLRenderer.renderToCanvas.
  const builtIn: Readonly<Record<string, UniformValue>> = {
    u_imageSize: [size.width, size.height],
    u_tileOrigin: [0, 0],
  };
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS) as number;
  for (let i = 0; i < count; i++) {
    const info = gl.getActiveUniform(program, i);
    if (!info) continue;
    const name = info.name.replace(/\[0\]$/, '');
    const value = builtIn[name] ?? values[name];
    const setting = uniformSetting(info.type, value ?? 0);
    if (!setting) return false;
    // a uniform the scene does not set keeps GL's zero, as a three.js uniform of value 0 would
    if (value === undefined) continue;
    applyUniform(gl, gl.getUniformLocation(program, info.name)!, setting);
  }
  return true;
}
