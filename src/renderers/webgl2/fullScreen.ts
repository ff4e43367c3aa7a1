import { yieldToBrowser } from '../../core/work.ts';

/**
 * What every full-screen WebGL2 pass shares: the context's attributes, the vertex stage, the one triangle
 * and waiting on a fence. Dependency-free, so the first frame (`firstFrame.ts`) can use it before three.js
 * loads.
 */

/**
 * The attributes three.js's WebGLRenderer asks for with GLRenderer's options (three.js always asks for
 * alpha): the context it adopts is the one it would have created.
 */
export const CONTEXT_ATTRIBUTES: WebGLContextAttributes = {
  alpha: true,
  depth: false,
  stencil: false,
  antialias: false,
  premultipliedAlpha: true,
  preserveDrawingBuffer: true,
  powerPreference: 'high-performance',
  failIfMajorPerformanceCaveat: false,
};

/** The vertex stage of every full-screen pass: one triangle, positions in clip space. */
export const FULL_SCREEN_VERTEX = `in vec2 position;
void main() { gl_Position = vec4(position, 0.0, 1.0); }
`;

/** The one full-screen triangle, in clip space (`-1,-1  3,-1  -1,3`). */
export const FULL_SCREEN_TRIANGLE: readonly number[] = [-1, -1, 3, -1, -1, 3];

/**
 * Whether the GPU passed the fence (false: the context was lost meanwhile). WebGL updates a fence's status
 * between tasks, so this polls between them.
 */
export async function fencePassed(
  gl: WebGL2RenderingContext,
  fence: WebGLSync | null | undefined,
): Promise<boolean> {
  if (!fence) return !gl.isContextLost();
  for (;;) {
    if (gl.isContextLost()) return false;
    if (gl.clientWaitSync(fence, 0, 0) !== gl.TIMEOUT_EXPIRED) return true;
    await yieldToBrowser();
  }
}
