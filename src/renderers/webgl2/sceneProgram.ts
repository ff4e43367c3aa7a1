import { assemble, type AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import { keptRawParts } from '../../precision/pipeline/plan.ts';
import type { OutputMode, SceneSpec } from '../../scene/sceneSpec.ts';

/**
 * The GLSL a WebGL2 pass runs for a scene, without three.js: the three.js renderer and the raw first frame
 * (`firstFrame.ts`) compile the very same source.
 */

/** The assembled fragment program of a scene (pure). */
export function sceneProgram(spec: SceneSpec, output: OutputMode): AssembledProgram {
  if (!spec.program) throw new Error(`${spec.method.id} does not render on the GPU`);
  return assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program[output] });
}

/** A deep scene's float32 delta pass keeping the checkpoints a raise of its limit continues from. */
export function keptDeltaProgram(spec: SceneSpec): AssembledProgram {
  if (!spec.program) throw new Error(`${spec.method.id} does not render on the GPU`);
  return assemble(chunkLibraries.glsl, { language: 'glsl', parts: keptRawParts(spec.program.raw) });
}
