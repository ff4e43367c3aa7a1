import { assemble, type AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import { keptRawParts } from '../../precision/pipeline/plan.ts';
import type { OutputMode, SceneSpec } from '../../scene/sceneSpec.ts';

/** The assembled WGSL fragment module of a scene (pure): the same parts as the GLSL one, the `.wgsl` twins. */
export function wgslSceneProgram(spec: SceneSpec, output: OutputMode): AssembledProgram {
  if (!spec.program) throw new Error(`${spec.method.id} does not render on the GPU`);
  return assemble(chunkLibraries.wgsl, { language: 'wgsl', parts: spec.program[output] });
}

/** A deep scene's float32 delta pass keeping the checkpoints a raise of its limit continues from. */
export function wgslKeptDeltaProgram(spec: SceneSpec): AssembledProgram {
  if (!spec.program) throw new Error(`${spec.method.id} does not render on the GPU`);
  return assemble(chunkLibraries.wgsl, { language: 'wgsl', parts: keptRawParts(spec.program.raw) });
}
