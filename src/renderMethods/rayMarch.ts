import { z } from '../schema/zod.ts';
import { cross, dot, normalize, sub, type Vec3 } from '../core/vector.ts';
import { int, num, vec3Schema } from '../schema/fields.ts';
import type { RenderMethodPlugin, ViewSize } from '../plugins/types.ts';

/**
 * Ray marching (sphere tracing) of distance-estimated fractals through a pinhole camera. Pixel (i, j) looks
 * along normalize(forward + x·t·right + y·t·up′), t = tan(fov/2), x = (i + 0.5 − W/2)/(H/2),
 * y = (H/2 − j − 0.5)/(H/2), forward = normalize(target − position), right = normalize(forward × up),
 * up′ = right × forward. A ray hits when the estimate falls below `detail` pixels' footprint at its distance.
 */
export const cameraSchema = z
  .strictObject({
    position: vec3Schema('a position').default([0, 0, 4]),
    target: vec3Schema('a target').default([0, 0, 0]),
    up: vec3Schema('an up direction').default([0, 1, 0]),
    /** vertical field of view, degrees */
    fov: num(1, 179).default(45),
  })
  .superRefine((c, ctx) => {
    const forward = sub(c.target, c.position);
    if (dot(forward, forward) === 0) {
      ctx.addIssue({
        code: 'custom',
        path: ['target'],
        message: 'expected a target different from the position',
      });
    } else if (dot(cross(normalize(forward), c.up), cross(normalize(forward), c.up)) < 1e-12) {
      ctx.addIssue({
        code: 'custom',
        path: ['up'],
        message: 'expected an up direction not along the view direction',
      });
    }
  });
export type Camera = z.output<typeof cameraSchema>;

export const rayMarchSchema = z.strictObject({
  method: z.literal('rayMarch'),
  camera: cameraSchema.default(() => cameraSchema.parse({})),
  /** hit threshold, in pixel footprints at the ray's distance: smaller is finer and slower */
  detail: num(0.01, 100).default(1),
  maxSteps: int(1, 100000).default(300),
  maxDistance: num(0, 1e6, { exclusiveMin: true }).default(100),
  /** fraction of the estimate each step advances: below 1 for estimators that overshoot */
  stepFactor: num(0, 1, { exclusiveMin: true }).default(0.9),
  /** jittered samples accumulated per pixel when the view is still (anti-aliasing) */
  samples: int(1, 4096).default(16),
});
export type RayMarchParams = z.output<typeof rayMarchSchema>;

export interface CameraBasis {
  readonly position: Vec3;
  readonly forward: Vec3;
  readonly right: Vec3;
  readonly up: Vec3;
  /** tan(fov/2) */
  readonly tanHalfFov: number;
}

export function cameraBasis(camera: Camera): CameraBasis {
  const forward = normalize(sub(camera.target, camera.position));
  const right = normalize(cross(forward, camera.up));
  return {
    position: camera.position,
    forward,
    right,
    up: cross(right, forward),
    tanHalfFov: Math.tan((camera.fov * Math.PI) / 360),
  };
}

/** Direction of pixel (i, j)'s ray; `jitter` moves the sample inside the pixel (0, 0 = its centre). */
export function primaryRay(
  basis: CameraBasis,
  size: ViewSize,
  i: number,
  j: number,
  jitter: readonly [number, number] = [0, 0],
): Vec3 {
  const half = size.height / 2;
  const x = ((i + 0.5 + jitter[0] - size.width / 2) / half) * basis.tanHalfFov;
  const y = ((half - j - 0.5 - jitter[1]) / half) * basis.tanHalfFov;
  const { forward: f, right: r, up: u } = basis;
  return normalize([f[0] + x * r[0] + y * u[0], f[1] + x * r[1] + y * u[1], f[2] + x * r[2] + y * u[2]]);
}

/** How a ray ended: on the surface, past the far limit (or missing the bound), or out of steps. */
export const RAY_HIT = 0;
export const RAY_MISS = 1;
export const RAY_OUT_OF_STEPS = 2;

export interface MarchResult {
  /** distance from the camera along the ray: −1 for a miss; where it stopped when out of steps */
  readonly distance: number;
  readonly steps: number;
  readonly status: typeof RAY_HIT | typeof RAY_MISS | typeof RAY_OUT_OF_STEPS;
}

export interface MarchSettings {
  readonly maxSteps: number;
  readonly maxDistance: number;
  readonly stepFactor: number;
  /** hit threshold per unit of distance: detail · 2·tan(fov/2) / H */
  readonly footprint: number;
  /** radius of the fractal's bounding sphere about the origin */
  readonly bound: number;
}

export function marchSettings(params: RayMarchParams, size: ViewSize, bound: number): MarchSettings {
  const footprint = (params.detail * 2 * Math.tan((params.camera.fov * Math.PI) / 360)) / size.height;
  return {
    maxSteps: params.maxSteps,
    maxDistance: params.maxDistance,
    stepFactor: params.stepFactor,
    footprint,
    bound,
  };
}

/**
 * One iteration of a 3D distance estimate (powers, trigonometry or folds of a 3-vector, and its running
 * derivative) in plain z² + c iterations, for sizing tiles.
 */
export const DE_ITERATION_COST = 8;
/** Estimates shading may add to a hit: the normal (4), ambient occlusion (5), the shadow ray (up to 128). */
export const SHADING_ESTIMATES = 137;

/** Smallest hit threshold: keeps a camera on the surface (distance 0) from stalling. */
export const MIN_THRESHOLD = 1e-6;

/**
 * Sphere tracing, the CPU reference of `raymarch/march.glsl` (same order of operations): the ray enters the
 * bounding sphere, then advances by stepFactor × the estimate until the estimate is below the footprint
 * threshold (hit), it leaves the sphere or passes maxDistance (miss), or the steps run out.
 */
export function march(
  de: (x: number, y: number, z: number) => number,
  origin: Vec3,
  dir: Vec3,
  s: MarchSettings,
): MarchResult {
  // Bounding sphere |origin + t·dir| = bound: t = −b ± √(b² − c).
  const b = dot(origin, dir);
  const c = dot(origin, origin) - s.bound * s.bound;
  const disc = b * b - c;
  if (disc < 0) return { distance: -1, steps: 0, status: RAY_MISS };
  const root = Math.sqrt(disc);
  const far = Math.min(-b + root, s.maxDistance);
  let t = Math.max(-b - root, 0);
  for (let steps = 0; steps < s.maxSteps; steps++) {
    if (t > far) return { distance: -1, steps, status: RAY_MISS };
    const d = de(origin[0] + t * dir[0], origin[1] + t * dir[1], origin[2] + t * dir[2]);
    if (d < Math.max(s.footprint * t, MIN_THRESHOLD)) return { distance: t, steps, status: RAY_HIT };
    t += d * s.stepFactor;
  }
  return { distance: t, steps: s.maxSteps, status: RAY_OUT_OF_STEPS };
}

export const rayMarch: RenderMethodPlugin<typeof rayMarchSchema> = {
  id: 'rayMarch',
  label: 'Ray march',
  description: 'Sphere tracing through a pinhole camera, with the fractal’s distance estimate.',
  schema: rayMarchSchema,
  interpolation: {
    camera: 'linear',
    detail: 'log',
    maxSteps: 'step',
    maxDistance: 'log',
    stepFactor: 'linear',
    samples: 'step',
  },
  renderer: 'webgl2',
  fractalKinds: ['distance'],
  outputChunks: { color: 'raymarch/outputColor', raw: 'raymarch/outputRaw' },
  // every ray may run out of steps and then be shaded: the worst case, as the 2D tiles assume
  pixelCost: (p, iterations) =>
    Math.max(1, iterations) * (p.maxSteps + SHADING_ESTIMATES) * DE_ITERATION_COST,
  shader: (p, size) => {
    const basis = cameraBasis(p.camera);
    return {
      chunks: ['raymarch/main'],
      uniforms: {
        r_position: basis.position,
        r_forward: basis.forward,
        r_right: basis.right,
        r_up: basis.up,
        r_tanHalfFov: basis.tanHalfFov,
        r_footprint: (p.detail * 2 * basis.tanHalfFov) / size.height,
        r_maxSteps: p.maxSteps,
        r_maxDistance: p.maxDistance,
        r_stepFactor: p.stepFactor,
        // Sub-pixel sample offset; the accumulator replaces it per sample, (0, 0) is the pixel centre.
        r_jitter: [0, 0],
      },
    };
  },
};
