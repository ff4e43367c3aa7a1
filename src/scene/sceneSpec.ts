import type { ChaosDocument, Keyframe } from '../document/schema.ts';
import { complexPlotSchema } from '../renderMethods/complexPlot.ts';
import { orbitShaderSlots } from '../fractals/escape/orbit.ts';
import { choosePrecision, DF64_ITERATION_COST, type DeviceProfile } from '../precision/choose.ts';
import { deepColorParts, deepPlan, deepRawPart, type DeepPlan } from '../precision/pipeline/plan.ts';
import { df64MethodPart } from '../precision/df64/scene.ts';
import { colorings, fractals, renderMethods } from '../registry/registry.ts';
import { viewLevels } from './viewLevels.ts';
import { AUTO_LIMIT_FLOOR, autoFloor, limitNotice, type IterationChoice } from './iterationLimit.ts';
import { fixedLimit } from '../schema/fields.ts';
import { chooseIterations, probesApart, startLimit, type LimitView } from './limitProbe.ts';
import type {
  ColoringContext,
  ColoringPlugin,
  DeepSupport,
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
  /** iteration cap of the fractal (auto's choice, for `iterations: "auto"`) */
  readonly iterations: number;
  /** How an escape-time view's limit was chosen and the share of the view it leaves at the limit. */
  readonly limit?: IterationChoice;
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
  /** Present when the view renders by perturbation (`precision/pipeline/deepFrame.ts`). */
  readonly deep?: DeepPlan;
  /** The device the precision was chosen for; absent while no renderer has reported one. */
  readonly device?: DeviceProfile;
  /** The view's count quantiles, when the coloring fits its palette to them (`scene/viewLevels.ts`). */
  readonly viewLevels?: readonly number[];
}

/**
 * What a fractal offers past float32 at these (parsed) parameters, or why it offers nothing. An auto limit is
 * taken at auto's floor: a frame's own limit is the scene's to choose (`keyframeScene`).
 */
export function deepSupport(fractal: FractalPlugin, params: unknown): DeepSupport | string {
  if (fractal.kind !== 'escape' || !fractal.deep)
    return `perturbation does not support the ${fractal.id} fractal`;
  const auto = fractal.iterations(params) === 'auto';
  return fractal.deep(auto ? fractal.withLimit(params, AUTO_LIMIT_FLOOR) : params);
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

/** What a coloring's shader and CPU reference know of the scene: the iteration cap and the view's counts. */
export function coloringContext(spec: Pick<SceneSpec, 'iterations' | 'viewLevels'>): ColoringContext {
  return { iterations: spec.iterations, ...(spec.viewLevels ? { viewLevels: spec.viewLevels } : {}) };
}

/**
 * `device`: where deep deltas run best depends on the GPU (see `choosePrecision`); undefined until a renderer
 * has reported one, when the GPU is taken as hardware (see `awaitsDevice`). `heldLevels`: count levels to
 * use instead of sampling the view (a moving view keeps those of its last settled frame, so its colors hold
 * still and its previews sample nothing). `heldLimit`: likewise the iteration limit of the last settled frame,
 * so a moving view probes nothing, or the limit `resolveLimit` chose for this very view. A view whose probe
 * runs apart (it perturbs, or costs much: `probesApart`) without one is not probed here: it takes the limit
 * the probe starts from, the depth's for auto.
 */
export function keyframeScene(
  keyframe: Keyframe,
  size: ViewSize,
  device?: DeviceProfile,
  heldLevels?: readonly number[],
  heldLimit?: IterationChoice,
): SceneSpec {
  const fractal = fractals.require(keyframe.fractal.type);
  const coloring = colorings.require(keyframe.shader.type);
  const method = renderMethods.require(keyframe.render.method);
  const notices: string[] = [];
  let precision = 'f32';
  let deep: DeepPlan | undefined;
  let df64: { readonly fractal: ShaderPart; readonly method: ShaderPart } | undefined;
  let levels: readonly number[] | undefined;

  // Plugins parse their own parameter types: the keyframe was validated with these very schemas.
  let fractalParams: unknown = fractal.schema.parse(keyframe.fractal);
  const coloringParams = coloring.schema.parse(keyframe.shader);
  const methodParams = method.schema.parse(keyframe.render);
  let limit: IterationChoice | undefined;
  if (fractal.kind === 'escape') {
    // every program, reference and coloring below sees the resolved limit, never "auto"
    const requested = fractal.iterations(fractalParams);
    const held =
      heldLimit && (requested === 'auto' ? heldLimit.mode === 'auto' : heldLimit.iterations === requested)
        ? heldLimit
        : undefined;
    const view: LimitView | undefined =
      method.id === 'complexPlot'
        ? {
            fractal,
            params: fractalParams,
            ctx: { needs: coloring.needs },
            frame: { ...complexPlotSchema.parse(keyframe.render), aspect: size.width / size.height },
          }
        : undefined;
    // a probe that perturbs or costs much runs apart: it was resolved beforehand (`resolveLimit`), or the
    // view starts unprobed
    limit = view && (held ?? (probesApart(view) ? undefined : chooseIterations(view)));
    const resolved =
      limit?.iterations ?? (view ? startLimit(view) : requested === 'auto' ? autoFloor(fractal) : requested);
    fractalParams = fractal.withLimit(fractalParams, resolved);
    const notice = limit && limitNotice(limit);
    if (notice) notices.push(notice);
  }
  const iterations = fractal.kind === 'line' ? 0 : fixedLimit(fractal.iterations(fractalParams));
  if (fractal.kind === 'line' && fractal.notices) notices.push(...fractal.notices(fractalParams));

  if (method.id === 'complexPlot' && fractal.kind === 'escape') {
    const render = complexPlotSchema.parse(keyframe.render);
    const support =
      fractal.deep?.(fractalParams) ?? `perturbation does not support the ${fractal.id} fractal`;
    const choice = choosePrecision(
      render.precision,
      support,
      render.center,
      render.scale,
      size.height,
      device ? { device } : {},
    );
    // a map given as opcodes is perturbed with double deltas on the CPU only
    const map = typeof support === 'string' ? undefined : support.map;
    const cpuOnly = typeof map !== 'string' && map?.steps !== undefined;
    precision = cpuOnly && choice.precision === 'perturbation' ? 'perturbation-f64' : choice.precision;
    notices.push(...choice.notices);
    const mode = precision;
    if (
      (mode === 'perturbation' || mode === 'perturbation-f64') &&
      map !== undefined &&
      typeof map !== 'string'
    )
      deep = deepPlan(map, { ...render, height: size.height }, mode);
    if (choice.precision === 'df64' && typeof support !== 'string' && support.df64)
      df64 = {
        fractal: support.df64({ needs: coloring.needs }),
        method: df64MethodPart({ ...render, ...size }),
      };
    if (coloring.fitsView?.(coloringParams))
      levels =
        heldLevels ??
        viewLevels(
          fractal,
          fractalParams,
          { needs: coloring.needs },
          { ...render, aspect: size.width / size.height },
        );
  }

  let program: SceneSpec['program'];
  if (method.renderer === 'webgl2' && fractal.kind !== 'line' && method.shader && coloring.shader) {
    const needs = coloring.needs;
    const coloringPart = coloring.shader(coloringParams, coloringContext({ iterations, viewLevels: levels }));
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
      const parts = df64 ?? {
        fractal: fractal.shader(fractalParams, { needs }),
        method: method.shader(methodParams, size),
      };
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
    ...(device ? { device } : {}),
    ...(levels ? { viewLevels: levels } : {}),
    ...(limit ? { limit } : {}),
  };
}

/** `limit`: the keyframe's iteration limit resolved beforehand (`resolveLimit`), as for `keyframeScene`. */
export function documentScene(
  doc: ChaosDocument,
  index = 0,
  size?: ViewSize,
  device?: DeviceProfile,
  limit?: IterationChoice,
): SceneSpec {
  const keyframe = doc.keyframes[index];
  if (!keyframe) throw new Error(`keyframes[${index}]: no such keyframe`);
  const at = size ?? { width: doc.settings.width, height: doc.settings.height };
  return keyframeScene(keyframe, at, device, undefined, limit);
}

/**
 * Whether this spec's precision was chosen for a device not yet known: past float32, `choosePrecision` picks
 * df64 or where deltas run by the GPU. Such a spec is chosen again once a renderer reports its device.
 */
export function awaitsDevice(spec: SceneSpec): boolean {
  return spec.precision !== 'f32' && spec.device === undefined;
}
