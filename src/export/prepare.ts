import { z } from '../schema/zod.ts';
import { parseDocument, parseJson } from '../document/document.ts';
import type { ChaosDocument } from '../document/schema.ts';
import { formatIssues } from '../document/errors.ts';
import type { DeviceProfile } from '../precision/choose.ts';
import type { Df64Check } from '../renderers/df64Check.ts';
import { chooseBackend, type AutoChoice } from '../renderers/dispatch.ts';
import type { BackendId } from '../renderers/renderer.ts';
import type { IterationChoice } from '../scene/iterationLimit.ts';
import { documentScene, type SceneSpec } from '../scene/sceneSpec.ts';
import type { RenderFailure, RenderRequestOptions } from './renderApi.ts';

/** Largest side of a line drawing's canvas that every current browser allocates (their area limit is its square). */
export const DRAWING_MAX_SIDE = 16384;

/** A validated request: the scene to draw and the backend that will draw it. */
export interface PreparedRender {
  readonly ok: true;
  readonly doc: ChaosDocument;
  readonly keyframe: number;
  readonly spec: SceneSpec;
  readonly backend: BackendId;
  /** why `auto` gave that backend (absent: the backend was forced, or the scene is a drawing) */
  readonly backendReason?: string;
  readonly notices: readonly string[];
  /** iterations per draw, where the backend cuts the escape loop (see `RenderOptions.sliceIterations`) */
  readonly sliceIterations?: number;
}

const optionsSchema = z.strictObject({
  keyframe: z.number().int().min(0, { error: 'expected an integer ≥ 0' }).optional(),
  // Checked by the document schema once placed, so they get the document's messages.
  width: z.unknown().optional(),
  height: z.unknown().optional(),
  precision: z.unknown().optional(),
  backend: z.unknown().optional(),
  sliceIterations: z
    .number()
    .int({ error: 'expected an integer ≥ 1' })
    .min(1, { error: 'expected an integer ≥ 1' })
    .optional(),
});

/**
 * Turns whatever a caller sends (a document object or its JSON text, plus overrides) into a scene, or one
 * message naming the problem. Pure: no DOM, no GPU, so the command line and the page agree on every check;
 * `device` is the renderer's, once one has started; `limit` the scene's iteration limit, where a deep view's
 * was resolved beforehand (`resolveLimit` on the prepared spec's keyframe and size); `auto` what `auto`
 * picked from the device's measurement (`autoMayPick` tells when the caller needs one); `df64` the WebGPU
 * adapter's df64 self-test verdict, for a df64 view (`df64CheckWanted` tells when).
 */
export function prepareRender(
  input: unknown,
  options: RenderRequestOptions = {},
  device?: DeviceProfile,
  limit?: IterationChoice,
  auto?: AutoChoice,
  df64?: Df64Check,
): PreparedRender | RenderFailure {
  let json = input;
  if (typeof input === 'string') {
    const parsed = parseJson(input);
    if (!parsed.ok) return fail(parsed.error);
    json = parsed.value;
  }
  const opts = optionsSchema.safeParse(options ?? {});
  if (!opts.success) return fail(formatIssues(opts.error).join('; '));

  const first = parseDocument(json);
  if (!first.ok) return fail(first.errors.join('; '));
  const index = opts.data.keyframe ?? 0;
  if (index >= first.doc.keyframes.length) {
    const n = first.doc.keyframes.length;
    return fail(`keyframe: no keyframe ${index}; the document has ${n} (0 to ${n - 1})`);
  }

  const { width, height, backend, precision } = opts.data;
  let doc = first.doc;
  if (width !== undefined || height !== undefined || backend !== undefined || precision !== undefined) {
    // Overrides go into the document and through the same schema, so they get the same checks and messages.
    const copy = structuredClone(doc) as ChaosDocument & { keyframes: Record<string, unknown>[] };
    const settings = copy.settings as Record<string, unknown>;
    if (width !== undefined) settings.width = width;
    if (height !== undefined) settings.height = height;
    if (backend !== undefined) settings.backend = backend;
    if (precision !== undefined) {
      const render = copy.keyframes[index]!.render as Record<string, unknown>;
      if (!('precision' in render)) {
        return fail(`precision: render method ${String(render.method)} has no precision setting`);
      }
      render.precision = precision;
    }
    const second = parseDocument(copy);
    if (!second.ok) return fail(second.errors.join('; '));
    doc = second.doc;
  }

  let spec: SceneSpec;
  try {
    spec = documentScene(doc, index, undefined, device, limit);
  } catch (error) {
    return fail((error as Error).message);
  }
  // Pixel scenes stream band by band at any size; a line drawing is drawn whole on one canvas.
  if (spec.renderer === 'canvas2d' && Math.max(spec.width, spec.height) > DRAWING_MAX_SIDE) {
    const field = spec.width > DRAWING_MAX_SIDE ? 'width' : 'height';
    return fail(
      `settings.${field}: a line drawing is drawn on one canvas, at most ${DRAWING_MAX_SIDE} pixels a side; ` +
        `got ${spec.width}×${spec.height}`,
    );
  }
  const choice = chooseBackend(doc.settings.backend, spec, auto, df64);
  if ('error' in choice) return fail(`settings.backend: ${choice.error}`);
  const slices = opts.data.sliceIterations;
  return {
    ok: true,
    doc,
    keyframe: index,
    spec,
    backend: choice.backend,
    ...(choice.reason ? { backendReason: choice.reason } : {}),
    notices: spec.notices,
    ...(slices !== undefined ? { sliceIterations: slices } : {}),
  };
}

function fail(error: string): RenderFailure {
  return { ok: false, error };
}
