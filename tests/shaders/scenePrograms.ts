import { parseDocument } from '../../src/document/document.ts';
import { colorings, fractals } from '../../src/registry/registry.ts';
import { assemble, type AssembledProgram } from '../../src/shaders/assemble.ts';
import { chunkLibraries } from '../../src/shaders/library.ts';
import { keyframeScene, type OutputMode } from '../../src/scene/sceneSpec.ts';
import { wgslKeptDeltaProgram, wgslSceneProgram } from '../../src/renderers/webgpu/sceneProgram.ts';

/** The GLSL program the WebGL2 renderer would build for a keyframe (what `GLRenderer.program` does). */
export function programOf(keyframe: Record<string, unknown>, output: OutputMode = 'color'): AssembledProgram {
  const parsed = parseDocument({ keyframes: [keyframe] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 });
  if (!spec.program) throw new Error(`${spec.method.id} has no GPU program`);
  return assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program[output] });
}

export interface Combination {
  readonly name: string;
  readonly keyframe: Record<string, unknown>;
}

/** Every registered fractal with every coloring that applies to it and renders on the GPU. */
export function gpuCombinations(): Combination[] {
  const out: Combination[] = [];
  for (const fractal of fractals.all()) {
    for (const coloring of colorings.all()) {
      if (!coloring.appliesTo.includes(fractal.kind) || !coloring.shader) continue;
      const keyframe = { fractal: { type: fractal.id }, shader: { type: coloring.id } };
      const parsed = parseDocument({ keyframes: [keyframe] });
      if (!parsed.ok) continue;
      if (!keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 }).program) continue;
      out.push({ name: `${fractal.id} × ${coloring.id}`, keyframe });
    }
  }
  return out;
}

/** Parameter variants that switch defines (other code paths) on top of each fractal's defaults. */
export const DEFINE_VARIANTS: readonly Record<string, unknown>[] = [
  { fractal: { type: 'mandelbrot', power: 3, periodicity: false, interiorCheck: false } },
  { fractal: { type: 'mandelbrot', periodicity: false } },
  { fractal: { type: 'julia', power: 2.5 } },
  { fractal: { type: 'julia', power: 5, periodicity: false } },
];

/** The WGSL module the WebGPU renderer would build for a keyframe. */
export function wgslProgramOf(
  keyframe: Record<string, unknown>,
  output: OutputMode | 'kept' = 'color',
): AssembledProgram {
  const parsed = parseDocument({ keyframes: [keyframe] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 });
  // `kept`: a deep scene's delta pass that keeps checkpoints for a raise of its limit
  return output === 'kept' ? wgslKeptDeltaProgram(spec) : wgslSceneProgram(spec, output);
}
