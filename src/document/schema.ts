import { z } from '../schema/zod.ts';
import { colorings, fractals, renderMethods } from '../registry/registry.ts';
import { int, oneOf } from '../schema/fields.ts';
import { EASINGS, type Easing } from './animation/easing.ts';
import { MAX_IMAGE_SIDE, MAX_KEYFRAMES } from '../schema/limits.ts';
import { DEFAULT_FRACTAL } from './defaults.ts';
import { pluginUnion } from './pluginUnion.ts';

export const FORMAT = 'chaos';
export const VERSION = 4;

export const BACKENDS = ['auto', 'webgl2', 'webgpu'] as const;
export const VIDEO_CODECS = ['h264', 'vp9', 'gif'] as const;
export type VideoCodecId = (typeof VIDEO_CODECS)[number];
export type Backend = (typeof BACKENDS)[number];

export const settingsSchema = z.strictObject({
  width: int(1, MAX_IMAGE_SIDE).default(1280),
  height: int(1, MAX_IMAGE_SIDE).default(720),
  fps: int(1, 240).default(30),
  framesPerKeyframe: int(1, 100000).default(60),
  backend: oneOf(BACKENDS).default('auto'),
  // Video export (optional, so older documents stay as they are; defaults in `export/video/videoSettings.ts`).
  /** bits per second */
  bitrate: int(10_000, 500_000_000).optional(),
  /** h264 → MP4, vp9 → WebM, gif → GIF */
  codec: oneOf(VIDEO_CODECS).optional(),
  /** video frame size; default width × height rounded down to even */
  resolution: z
    .tuple([int(2, 8192), int(2, 8192)], { error: 'expected [width, height] in pixels' })
    .refine(([w, h]) => w % 2 === 0 && h % 2 === 0, {
      message: 'expected even numbers (video frames are 4:2:0)',
    })
    .optional(),
});
export type Settings = z.output<typeof settingsSchema>;

/** Parameters of one plugin: its discriminator plus its own fields, validated by its schema. */
export type FractalParams = { readonly type: string; readonly [key: string]: unknown };
export type RenderParams = { readonly method: string; readonly [key: string]: unknown };
export type ShaderParams = { readonly type: string; readonly [key: string]: unknown };

const fractalParams = pluginUnion('type', 'fractal', fractals, () => DEFAULT_FRACTAL);
const renderParams = pluginUnion('method', 'render method', renderMethods, () => 'complexPlot');
const shaderParams = pluginUnion('type', 'coloring', colorings, () => 'smooth');

const easingSchema = oneOf(EASINGS).optional();

/** A keyframe: fractal + render method + coloring. Missing parts take the fractal's defaults. */
export const keyframeSchema = z.unknown().transform((value, ctx) => {
  if (value !== undefined && (typeof value !== 'object' || value === null || Array.isArray(value))) {
    ctx.addIssue({ code: 'custom', message: 'expected an object' });
    return z.NEVER;
  }
  const record = (value ?? {}) as Record<string, unknown>;
  const unknownKeys = Object.keys(record).filter(
    (k) => !['fractal', 'render', 'shader', 'easing'].includes(k),
  );
  if (unknownKeys.length) {
    ctx.addIssue({
      code: 'custom',
      message: `unknown field${unknownKeys.length > 1 ? 's' : ''} ${unknownKeys.map((k) => `"${k}"`).join(', ')}`,
    });
    return z.NEVER;
  }
  const fractal = fractalParams.safeParse(record.fractal);
  const plugin = fractal.success ? fractals.require(fractal.data.type as string) : undefined;
  // A method the fractal cannot use is the problem to report, not the fields that method does not know.
  const asked = (record.render as { method?: unknown } | null | undefined)?.method;
  if (
    plugin &&
    typeof asked === 'string' &&
    renderMethods.get(asked) &&
    !plugin.methods.includes(asked as never)
  ) {
    ctx.addIssue({ code: 'custom', path: ['render', 'method'], message: methodMismatch(plugin, asked) });
    return z.NEVER;
  }
  const render = renderParams.safeParse(
    record.render ??
      (plugin
        ? { method: plugin.methods[0], ...(plugin.kind === 'distance' ? plugin.defaultRender : {}) }
        : undefined),
  );
  const shader = shaderParams.safeParse(
    record.shader ?? (plugin ? { type: plugin.defaultColoring } : undefined),
  );
  if (!fractal.success) forward(ctx, 'fractal', fractal.error);
  if (!render.success) forward(ctx, 'render', render.error);
  if (!shader.success) forward(ctx, 'shader', shader.error);
  if (!fractal.success || !render.success || !shader.success || !plugin) return z.NEVER;
  const method = render.data.method as string;
  if (!plugin.methods.includes(method as never)) {
    ctx.addIssue({
      code: 'custom',
      path: ['render', 'method'],
      message: methodMismatch(plugin, method),
    });
    return z.NEVER;
  }
  const coloring = colorings.require(shader.data.type as string);
  if (!coloring.appliesTo.includes(plugin.kind)) {
    ctx.addIssue({
      code: 'custom',
      path: ['shader', 'type'],
      message: `coloring ${coloring.id} does not apply to ${plugin.kind} fractals like ${plugin.id}`,
    });
    return z.NEVER;
  }
  const easing = easingSchema.safeParse(record.easing);
  if (!easing.success) {
    ctx.addIssue({ code: 'custom', path: ['easing'], message: easing.error.issues[0]!.message });
    return z.NEVER;
  }
  return {
    fractal: fractal.data as FractalParams,
    render: render.data as RenderParams,
    shader: shader.data as ShaderParams,
    // How the segment to the next keyframe moves; absent means linear (older documents).
    ...(easing.data ? { easing: easing.data as Easing } : {}),
  };
});
export type Keyframe = z.output<typeof keyframeSchema>;

function methodMismatch(plugin: { id: string; methods: readonly string[] }, method: string): string {
  return `${plugin.id} cannot be rendered with ${method}; use ${plugin.methods.join(' or ')}`;
}

function forward(ctx: z.RefinementCtx, key: string, error: z.ZodError): void {
  for (const issue of error.issues)
    ctx.addIssue({ code: 'custom', path: [key, ...issue.path], message: issue.message });
}

export const documentSchema = z.strictObject({
  format: z.literal(FORMAT, { error: `expected "${FORMAT}"` }).default(FORMAT),
  version: z.literal(VERSION, { error: `expected ${VERSION}` }).default(VERSION),
  settings: settingsSchema.default(() => settingsSchema.parse({})),
  keyframes: z
    .array(z.unknown(), { error: 'expected a list of keyframes' })
    .min(1, { error: 'expected at least one keyframe' })
    // counted before any keyframe is parsed, so a huge list is refused at once
    .max(MAX_KEYFRAMES, {
      error: (issue) =>
        `expected at most ${MAX_KEYFRAMES} keyframes, got ${(issue.input as unknown[]).length}`,
    })
    .pipe(z.array(keyframeSchema))
    .default(() => [keyframeSchema.parse({})]),
});
export type ChaosDocument = z.output<typeof documentSchema>;
