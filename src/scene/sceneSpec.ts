import type { ChaosDocument, Keyframe } from '../document/schema.ts';
import { complexPlotSchema } from '../renderMethods/complexPlot.ts';
import { orbitShaderSlots } from '../fractals/escape/orbit.ts';
import {
  choosePrecision,
  DF64_ITERATION_COST,
  deepCapability,
  type DeepCapability,
} from '../precision/choosePrecision.ts';
import { deepColorParts, deepPlan, deepRawPart, type DeepPlan } from '../precision/deepScene.ts';
import { df64Parts, type Df64View } from '../precision/df64Scene.ts';
import { colorings, fractals, renderMethods } from '../plugins/registry.ts';
import { deviceProfile, deviceRecorded, type DeviceProfile } from './device.ts';
import type {
  ColoringPlugin,
  FractalPlugin,
  RendererId,
  RenderMethodPlugin,
  ShaderPart,
  ViewSize,
} from '../plugins/types.ts';

export type OutputMode = 'color' | 'raw';

/**
 * Everything a renderer needs for one image, computed purely from a keyframe and a size: which plugins,
 * which chunks, which uniforms, which notices. Renderers never read the document.
 */
export interface SceneSpec {
  readonly width: number;
  readonly height: number;
  readonly keyframe: Keyframe;
  readonly fractal: FractalPlugin;
  readonly coloring: ColoringPlugin;
  readonly method: RenderMethodPlugin;
  readonly renderer: RendererId;
  /** iteration cap of the fractal */
  readonly iterations: number;
  /**
   * Work per pixel in plain float32 iterations, for sizing watchdog-safe tiles: the iteration cap, times
   * DF64_ITERATION_COST when the program iterates in df64.
   */
  readonly pixelCost: number;
  /** Shader parts per output mode, for GPU render methods. */
  readonly program?: { readonly color: readonly ShaderPart[]; readonly raw: readonly ShaderPart[] };
  /** Plain-language warnings for the status bar (a precision limit, say). */
  readonly notices: readonly string[];
  /** Precision actually used. */
  readonly precision: string;
  /** Present when the view renders by perturbation (`renderers/webgl2/deepRenderer.ts`). */
  readonly deep?: DeepPlan;
}

/** float32 carries 24 significant bits. */
const F32_EPSILON = 2 ** -23;

/** How many float32 steps a pixel spans at this view: below ~2 the image turns into blocks. */
export function float32Margin(center: readonly [string, string], scale: string, height: number): number {
  const pixel = Number(scale) / height;
  const magnitude = Math.max(Math.abs(Number(center[0])), Math.abs(Number(center[1])), pixel * height);
  return pixel / (magnitude * F32_EPSILON);
}

/** The color and raw programs of one full-screen pass: fractal, coloring, pixel mapping, output. */
function passProgram(
  parts: { readonly fractal: ShaderPart; readonly method: ShaderPart },
  coloring: ShaderPart,
  outputs: { readonly color: string; readonly raw: string },
): NonNullable<SceneSpec['program']> {
  const output = (chunk: string): ShaderPart => ({ chunks: [], slots: { output: [chunk] }, uniforms: {} });
  return {
    color: [parts.fractal, coloring, parts.method, output(outputs.color)],
    raw: [parts.fractal, parts.method, output(outputs.raw)],
  };
}

/** `device`: where deep deltas run best depends on the GPU (see `choosePrecision`). */
export function keyframeScene(
  keyframe: Keyframe,
  size: ViewSize,
  device: DeviceProfile = deviceProfile(),
): SceneSpec {
  const fractal = fractals.require(keyframe.fractal.type);
  const coloring = colorings.require(keyframe.shader.type);
  const method = renderMethods.require(keyframe.render.method);
  const notices: string[] = [];
  let precision = 'f32';
  let deep: DeepPlan | undefined;
  let df64: { readonly cap: DeepCapability; readonly view: Df64View } | undefined;

  // Plugins parse their own parameter types: the keyframe was validated with these very schemas.
  const fractalParams = fractal.schema.parse(keyframe.fractal);
  const coloringParams = coloring.schema.parse(keyframe.shader);
  const methodParams = method.schema.parse(keyframe.render);
  const iterations = fractal.kind === 'line' ? 0 : fractal.iterations(fractalParams);
  if (fractal.kind === 'line' && fractal.notices) notices.push(...fractal.notices(fractalParams));

  if (method.id === 'complexPlot') {
    const render = complexPlotSchema.parse(keyframe.render);
    const fp = fractalParams as { power?: number; bailout?: number; c?: readonly [number, number] };
    const capability = deepCapability(fractal.id, fp.power ?? 2);
    const choice = choosePrecision(render.precision, capability, render.center, render.scale, size.height, {
      device,
    });
    precision = choice.precision;
    notices.push(...choice.notices);
    const perturbation = choice.precision === 'perturbation' || choice.precision === 'perturbation-f64';
    if (perturbation && typeof capability !== 'string') {
      deep = deepPlan(
        capability,
        { ...render, c: fp.c, iterations, bailout: fp.bailout ?? 2, height: size.height },
        choice.precision === 'perturbation-f64' ? 'cpu' : 'gpu',
      );
    }
    if (choice.precision === 'df64' && typeof capability !== 'string') {
      const flags = fractalParams as { interiorCheck?: boolean; periodicity?: boolean };
      df64 = {
        cap: capability,
        view: {
          ...render,
          height: size.height,
          ...(fp.c ? { c: fp.c } : {}),
          iterations,
          bailout: fp.bailout ?? 2,
          interiorCheck: flags.interiorCheck ?? false,
          periodicity: flags.periodicity ?? false,
        },
      };
    }
    const margin = float32Margin(render.center, render.scale, size.height);
    // choosePrecision already reported an inadequate float32; this older notice covers the rest
    if (margin < 2 && choice.precision === 'f32' && choice.notices.length === 0) {
      const pixel = Number(render.scale) / size.height;
      notices.push(
        `float32 limit: pixels are ${pixel.toPrecision(2)} apart here, finer than float32 resolves at this ` +
          `center (about ${((2 * pixel) / margin).toPrecision(2)}), so the image shows blocks.`,
      );
    }
  }

  let program: SceneSpec['program'];
  if (method.renderer === 'webgl2' && fractal.kind !== 'line' && method.shader && coloring.shader) {
    const needs = coloring.needs;
    const coloringPart = coloring.shader(coloringParams, { iterations });
    const outputs = {
      color: method.outputChunks?.color ?? 'output/color',
      raw: method.outputChunks?.raw ?? 'output/raw',
    };
    if (deep) {
      // double deltas are iterated on the CPU: the GPU only colors their channels
      program = {
        color: deepColorParts(coloringPart),
        raw: deep.deltas === 'double' ? [] : deepRawPart(deep, orbitShaderSlots(needs)),
      };
    } else {
      // df64 replaces the float32 fractal and pixel mapping; colorings and outputs stay the same
      const parts = df64
        ? df64Parts(df64.cap, df64.view, orbitShaderSlots(needs), needs.includes('trap'))
        : { fractal: fractal.shader(fractalParams, { needs }), method: method.shader(methodParams, size) };
      program = passProgram(parts, coloringPart, outputs);
    }
  }

  return {
    width: size.width,
    height: size.height,
    keyframe,
    fractal,
    coloring,
    method,
    renderer: method.renderer,
    iterations,
    pixelCost:
      (method.pixelCost?.(methodParams, iterations) ?? Math.max(1, iterations)) *
      (precision === 'df64' ? DF64_ITERATION_COST : 1),
    ...(program ? { program } : {}),
    notices,
    precision,
    ...(deep ? { deep } : {}),
  };
}

export function documentScene(
  doc: ChaosDocument,
  index = 0,
  size?: ViewSize,
  device: DeviceProfile = deviceProfile(),
): SceneSpec {
  const keyframe = doc.keyframes[index];
  if (!keyframe) throw new Error(`keyframes[${index}]: no such keyframe`);
  return keyframeScene(keyframe, size ?? { width: doc.settings.width, height: doc.settings.height }, device);
}

/**
 * Whether this spec's precision was chosen for a device not yet known: past float32, `choosePrecision` picks
 * df64 or where deltas run by the GPU. Such a spec is chosen again once the GL renderer has started.
 */
export function awaitsDevice(spec: SceneSpec): boolean {
  return spec.precision !== 'f32' && !deviceRecorded();
}
