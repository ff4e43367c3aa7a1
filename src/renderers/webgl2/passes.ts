import * as THREE from 'three';
import type { AssembledProgram } from '../../shaders/assemble.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import type { TilePace } from '../tilePace.ts';

/**
 * What the WebGL2 renderer lends the modules that draw passes of their own (deep-zoom deltas, the ray
 * march's sample accumulation): its context, its program cache and its one full-screen triangle. Those
 * modules load on demand and see only this, never the renderer class.
 */
export interface PassHost {
  readonly three: THREE.WebGLRenderer;
  readonly maxTextureSize: number;
  /** the color attachments one draw may write (MAX_DRAW_BUFFERS) */
  readonly maxDrawBuffers: number;
  readonly contextLost: boolean;
  /**
   * The full-screen material of `program` from the renderer's cache (so a restored context recompiles it
   * too): `extra` names the uniforms the caller sets. Throws with the driver's log when it does not link.
   */
  passMaterial(program: AssembledProgram, extra?: readonly string[]): THREE.RawShaderMaterial;
  /** this GPU's measured speed, which sizes on-screen tiles */
  readonly pace: TilePace;
  /**
   * Draws the full-screen triangle with `material` into `target` (the canvas when null) over `viewport`,
   * only inside `scissor` when given.
   */
  drawPass(
    material: THREE.Material,
    target: THREE.WebGLRenderTarget | null,
    viewport: Viewport,
    scissor?: Viewport,
  ): void;
  /** Draws a scene's color program into `target` of the scene's size: all of it, or only `tile`. */
  drawScene(
    spec: { readonly width: number; readonly height: number },
    program: AssembledProgram,
    target: THREE.WebGLRenderTarget,
    tile?: Viewport,
  ): void;
  /** Compiles a scene's color program without blocking the page; the ms waited. */
  precompile(spec: SceneSpec): Promise<number>;
  /** Resolves once the GPU has finished every draw issued so far. */
  finish(): Promise<void>;
}

export interface Viewport {
  readonly x: number;
  readonly y: number;
  readonly width: number;
  readonly height: number;
}

/** An offscreen RGBA target for full-screen passes: no depth or stencil, nearest texels, `count` attachments. */
export function passTarget(
  width: number,
  height: number,
  type: THREE.TextureDataType,
  count = 1,
): THREE.WebGLRenderTarget {
  return new THREE.WebGLRenderTarget(width, height, {
    count,
    type,
    format: THREE.RGBAFormat,
    depthBuffer: false,
    stencilBuffer: false,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    generateMipmaps: false,
  });
}

/** Resizes the canvas's drawing buffer only when it differs: a resize clears it even to the same size. */
export function fitCanvas(three: THREE.WebGLRenderer, width: number, height: number): void {
  const size = three.getSize(new THREE.Vector2());
  if (size.x !== width || size.y !== height) three.setSize(width, height, false);
}
