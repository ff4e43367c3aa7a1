import { hexToRgb } from '../../core/color.ts';
import { z } from '../../schema/zod.ts';
import { color, num, oneOf, vec3Schema } from '../../schema/fields.ts';
import type { ColoringPlugin, ShaderPart } from '../../plugins/types.ts';
import { paletteName, paletteUniforms } from '../palettes.ts';

/**
 * Lit surfaces of ray-marched fractals: albedo from the orbit trap, the escape iteration or one color
 * (through the same palettes as the 2D colorings), then Blinn–Phong with up to three directional lights,
 * ambient occlusion, soft shadows, fog and a background gradient. Occlusion, shadows and fog are compiled in
 * only when enabled (strength, flag, density above zero).
 */
export const COLOR_BY = ['trap', 'iteration', 'solid'] as const;
export const LIGHT_SPACES = ['camera', 'world'] as const;

export const lightSchema = z.strictObject({
  /** toward the light; in camera space x is right, y up, z toward the viewer */
  direction: vec3Schema('a direction')
    .refine(([x, y, zz]) => x * x + y * y + zz * zz > 0, {
      message: 'expected a direction other than [0, 0, 0]',
    })
    .default([0.5, 0.8, 0.6]),
  color: color.default('#fff2dd'),
  intensity: num(0, 100).default(1),
  space: oneOf(LIGHT_SPACES).default('camera'),
});
export type Light = z.output<typeof lightSchema>;

const defaultLights = (): Light[] => [
  lightSchema.parse({}),
  lightSchema.parse({ direction: [-0.6, -0.2, -0.8], color: '#9bb7ff', intensity: 0.3, space: 'world' }),
];

export const surfaceSchema = z.strictObject({
  type: z.literal('surface'),
  colorBy: oneOf(COLOR_BY).default('trap'),
  palette: paletteName.default('classic'),
  /** palette cycles per unit of trap distance, or per iteration cap */
  density: num(0, 1000).default(1),
  offset: num(0, 1).default(0),
  baseColor: color.default('#d8c3a0'),
  ambient: num(0, 10).default(0.2),
  specular: num(0, 10).default(0.35),
  shininess: num(1, 1000).default(32),
  lights: z
    .array(lightSchema, { error: 'expected a list of lights' })
    .max(3, { error: 'expected at most 3 lights' })
    .default(defaultLights),
  /** strength of ambient occlusion, 0 for none */
  ambientOcclusion: num(0, 1).default(0.6),
  /** how far occlusion looks, in world units */
  occlusionRadius: num(0, 100, { exclusiveMin: true }).default(0.1),
  shadows: z.boolean({ error: 'expected true or false' }).default(true),
  /** larger is harder-edged */
  shadowSharpness: num(1, 256).default(16),
  /** fog per unit distance, 0 for none */
  fog: num(0, 100).default(0),
  fogColor: color.default('#9aa7b8'),
  skyTop: color.default('#2b3f5c'),
  skyBottom: color.default('#0b0d12'),
});
export type SurfaceParams = z.output<typeof surfaceSchema>;

/** The shader parts of a surface coloring: the chunks, and each optional feature only when it is on. */
export function surfaceShader(p: SurfaceParams, iterations: number): ShaderPart {
  const chunks = ['coloring/palette', 'lighting/surfaceColor'];
  const slots: Record<string, string[]> = {};
  const uniforms: Record<string, number | number[] | number[][]> = {
    ...paletteUniforms(p.palette),
    c_density: p.density,
    c_offset: p.offset,
    c_baseColor: hexToRgb(p.baseColor),
    c_iterations: Math.max(1, iterations),
    c_ambient: p.ambient,
    c_specular: p.specular,
    c_shininess: p.shininess,
    c_skyTop: hexToRgb(p.skyTop),
    c_skyBottom: hexToRgb(p.skyBottom),
  };
  if (p.ambientOcclusion > 0) {
    chunks.push('lighting/occlusion');
    slots.shade_occlusion = ['lighting/occlusionApply'];
    uniforms.c_aoStrength = p.ambientOcclusion;
    uniforms.c_aoRadius = p.occlusionRadius;
  }
  if (p.shadows && p.lights.length > 0) {
    chunks.push('lighting/shadow');
    slots.shade_shadow = ['lighting/shadowApply'];
    uniforms.c_shadowSharpness = p.shadowSharpness;
  }
  if (p.fog > 0) {
    chunks.push('lighting/fog');
    slots.shade_fog = ['lighting/fogApply'];
    uniforms.c_fogDensity = p.fog;
    uniforms.c_fogColor = hexToRgb(p.fogColor);
  }
  if (p.lights.length > 0) {
    // Light colors are sRGB; the shading adds light linearly.
    uniforms.c_lightDir = p.lights.map((l) => [...l.direction]);
    uniforms.c_lightColor = p.lights.map((l) => hexToRgb(l.color).map((c) => Math.pow(c, 2.2) * l.intensity));
    uniforms.c_lightInCamera = p.lights.map((l) => (l.space === 'camera' ? 1 : 0));
  }
  chunks.push('lighting/shade');
  return {
    chunks,
    defines: { C_COLOR_BY: COLOR_BY.indexOf(p.colorBy), C_LIGHTS: p.lights.length },
    slots,
    uniforms,
  };
}

export const surface: ColoringPlugin<typeof surfaceSchema> = {
  id: 'surface',
  label: 'Lit surface',
  description:
    'Blinn–Phong lights, ambient occlusion, soft shadows and fog on a trap, iteration or solid color.',
  schema: surfaceSchema,
  interpolation: {
    colorBy: 'step',
    palette: 'step',
    density: 'linear',
    offset: 'linear',
    baseColor: 'color',
    ambient: 'linear',
    specular: 'linear',
    shininess: 'log',
    lights: 'step',
    ambientOcclusion: 'linear',
    occlusionRadius: 'log',
    shadows: 'step',
    shadowSharpness: 'log',
    fog: 'linear',
    fogColor: 'color',
    skyTop: 'color',
    skyBottom: 'color',
  },
  appliesTo: ['distance'],
  needs: [],
  shader: (p, ctx) => surfaceShader(p, ctx.iterations),
};
