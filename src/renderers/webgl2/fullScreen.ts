/**
 * What every full-screen WebGL2 pass shares: the context's attributes, the vertex stage and the one
 * triangle. Dependency-free, so the boot warm-up (`src/boot/warmup.ts`) can use it before anything loads.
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
