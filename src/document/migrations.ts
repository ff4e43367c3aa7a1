/**
 * Numbered migrations: migration k turns a version k−1 document into version k. The list must grow by one
 * each time the format changes; an old file always loads by running the steps after its version.
 */
import { colorings, fractals } from '../registry/registry.ts';
import { DEFAULT_FRACTAL } from './defaults.ts';

type Json = Record<string, unknown>;

export interface Migration {
  readonly version: number;
  readonly description: string;
  up(doc: Json): Json;
}

function object(value: unknown): Json {
  return typeof value === 'object' && value !== null && !Array.isArray(value) ? (value as Json) : {};
}

/**
 * Migration `version` of the escape-time fractals whose `iterations` default became `"auto"` there (their
 * `autoDefault`): a keyframe that left the field out gets the fixed limit it meant before.
 */
function keepFormerLimits(doc: Json, version: number): Json {
  const keyframes = Array.isArray(doc.keyframes) ? doc.keyframes : [];
  return {
    ...doc,
    version,
    keyframes: keyframes.map((raw) => {
      // anything but an object (or a missing keyframe, all defaults) is left for the schema to report
      if (raw !== undefined && object(raw) !== raw) return raw;
      const keyframe = object(raw);
      const fractal = keyframe.fractal === undefined ? {} : object(keyframe.fractal);
      if (keyframe.fractal !== undefined && fractal !== keyframe.fractal) return raw;
      if (fractal.iterations !== undefined) return raw;
      const type = fractal.type ?? DEFAULT_FRACTAL;
      const plugin = typeof type === 'string' ? fractals.get(type) : undefined;
      if (plugin?.kind !== 'escape' || plugin.autoDefault?.since !== version) return raw;
      return { ...keyframe, fractal: { ...fractal, type, iterations: plugin.autoDefault.formerly } };
    }),
  };
}

export const MIGRATIONS: readonly Migration[] = [
  {
    version: 1,
    description:
      'Version 0 (the pre-release draft) kept the view as `center: {x, y}` numbers with a `zoom` magnification ' +
      '(1 = a view 2.5 high) and named colorings `shader.name`; version 1 uses decimal strings, `scale` and `type`.',
    up(doc) {
      const keyframes = Array.isArray(doc.keyframes) ? doc.keyframes : [];
      return {
        ...doc,
        version: 1,
        keyframes: keyframes.map((raw) => {
          const keyframe = object(raw);
          const render = { ...object(keyframe.render) };
          if (render.center !== undefined && !Array.isArray(render.center)) {
            const c = object(render.center);
            render.center = [String(c.x ?? 0), String(c.y ?? 0)];
          }
          if (render.zoom !== undefined) {
            render.scale = String(2.5 / Number(render.zoom));
            delete render.zoom;
          }
          const out: Json = { ...keyframe };
          if (keyframe.render !== undefined) out.render = render;
          if (keyframe.shader !== undefined) {
            const { name, ...rest } = object(keyframe.shader);
            out.shader = name === undefined ? rest : { type: name, ...rest };
          }
          return out;
        }),
      };
    },
  },
  {
    version: 2,
    description:
      'Version 2 adds `fit` to the colorings that map counts through a palette: `view` (the default for new ' +
      'keyframes) spreads the view’s own counts over the palette, `cycle` is the fixed mapping of version 1, ' +
      'which version 1 keyframes keep.',
    up(doc) {
      const keyframes = Array.isArray(doc.keyframes) ? doc.keyframes : [];
      return {
        ...doc,
        version: 2,
        keyframes: keyframes.map((raw) => {
          // anything but an object (or a missing keyframe, all defaults) is left for the schema to report
          if (raw !== undefined && object(raw) !== raw) return raw;
          const keyframe = object(raw);
          const shader = keyframe.shader === undefined ? undefined : object(keyframe.shader);
          if (shader !== undefined && shader !== keyframe.shader) return raw;
          // a keyframe without a shader takes its fractal's default coloring, as the schema does
          const fractal = object(keyframe.fractal).type ?? DEFAULT_FRACTAL;
          const type = shader
            ? shader.type
            : typeof fractal === 'string'
              ? fractals.get(fractal)?.defaultColoring
              : undefined;
          const coloring = typeof type === 'string' ? colorings.get(type) : undefined;
          if (!coloring?.fitsView || shader?.fit !== undefined) return raw;
          return { ...keyframe, shader: { ...shader, type, fit: 'cycle' } };
        }),
      };
    },
  },
  {
    version: 3,
    description:
      'Version 3 lets the escape-time fractals’ `iterations` be `"auto"` (a limit chosen per frame from the ' +
      'view), the default for new Mandelbrot and Julia keyframes; a version 2 keyframe of those that left it ' +
      'out meant the fixed 1000 of version 2, which it keeps.',
    up: (doc) => keepFormerLimits(doc, 3),
  },
  {
    version: 4,
    description:
      'Version 4 makes `"auto"` the default `iterations` of new Newton and formula keyframes too; a version 3 ' +
      'keyframe of those that left it out keeps the fixed limit it meant (100 for Newton, 1000 for a formula).',
    up: (doc) => keepFormerLimits(doc, 4),
  },
];

/** Runs every migration after `from`; throws with a message naming `version` when it cannot. */
export function migrate(doc: Json, from: number, to: number): Json {
  let current = doc;
  for (let v = from + 1; v <= to; v++) {
    const step = MIGRATIONS.find((m) => m.version === v);
    if (!step) throw new Error(`version: no migration to version ${v}`);
    current = step.up(current);
  }
  return current;
}
