import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { keyframeSchema } from '../../src/document/schema.ts';
import {
  cameraBasis,
  cameraSchema,
  march,
  marchSettings,
  primaryRay,
  RAY_HIT,
  RAY_MISS,
  RAY_OUT_OF_STEPS,
  rayMarchSchema,
} from '../../src/renderMethods/rayMarch.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';
import { assemble } from '../../src/shaders/assemble.ts';
import { distanceFractals } from '../../src/fractals/distance/index.ts';
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';

/** The GLSL chunks read from disk (the app loads them with import.meta.glob, which node lacks). */
function chunkLibrary(): Record<string, string> {
  const root = join(import.meta.dirname, '../../src/shaders');
  const out: Record<string, string> = {};
  for (const dir of readdirSync(root, { withFileTypes: true })) {
    if (!dir.isDirectory()) continue;
    for (const file of readdirSync(join(root, dir.name))) {
      if (file.endsWith('.glsl'))
        out[`${dir.name}/${file.slice(0, -5)}`] = readFileSync(join(root, dir.name, file), 'utf8');
    }
  }
  return out;
}

describe('camera ray formula', () => {
  const camera = cameraSchema.parse({ position: [1, 2, 5], target: [0, 0.5, 0], up: [0, 1, 0], fov: 50 });
  const basis = cameraBasis(camera);
  const size = { width: 8, height: 6 };

  it('builds an orthonormal basis with up′ = right × forward', () => {
    const f = basis.forward;
    const len = Math.hypot(1, 1.5, 5);
    expect(f[0]).toBeCloseTo(-1 / len, 14);
    expect(f[1]).toBeCloseTo(-1.5 / len, 14);
    expect(f[2]).toBeCloseTo(-5 / len, 14);
    const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
    expect(dot(basis.right, f)).toBeCloseTo(0, 14);
    expect(dot(basis.up, f)).toBeCloseTo(0, 14);
    expect(dot(basis.up, basis.right)).toBeCloseTo(0, 14);
    expect(basis.right[1]).toBeCloseTo(0, 14); // right ⟂ world up
    expect(basis.up[1]).toBeGreaterThan(0);
  });

  it('sends pixel (i, j) through its centre: forward + x·t·right + y·t·up′', () => {
    const t = Math.tan((50 * Math.PI) / 360);
    for (const [i, j] of [
      [0, 0],
      [7, 5],
      [3, 2],
    ] as const) {
      const x = ((i + 0.5 - 4) / 3) * t;
      const y = ((3 - j - 0.5) / 3) * t;
      const raw = [0, 1, 2].map((k) => basis.forward[k]! + x * basis.right[k]! + y * basis.up[k]!);
      const n = Math.hypot(...raw);
      const d = primaryRay(basis, size, i, j);
      for (let k = 0; k < 3; k++) expect(d[k]).toBeCloseTo(raw[k]! / n, 14);
    }
    // Pixel (0, 0) is the top-left: left of and above the view direction.
    const d = primaryRay(basis, size, 0, 0);
    const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
    expect(dot(d, basis.right)).toBeLessThan(0);
    expect(dot(d, basis.up)).toBeGreaterThan(0);
    // The vertical field of view spans the image height: the top edge is fov/2 above forward.
    const top = primaryRay(basis, { width: 1, height: 2 }, 0, 0, [0, -0.5]);
    expect(Math.acos(dot(top, basis.forward))).toBeCloseTo((25 * Math.PI) / 180, 12);
  });

  it('rejects a camera looking at itself or along its up vector, naming the field', () => {
    const same = cameraSchema.safeParse({ position: [1, 1, 1], target: [1, 1, 1] });
    expect(same.success).toBe(false);
    expect(same.error!.issues[0]!.path).toEqual(['target']);
    const along = cameraSchema.safeParse({ position: [0, 5, 0], target: [0, 0, 0], up: [0, 1, 0] });
    expect(along.success).toBe(false);
    expect(along.error!.issues[0]!.message).toBe('expected an up direction not along the view direction');
    expect(cameraSchema.safeParse({ fov: 0 }).error!.issues[0]!.message).toBe(
      'expected a number ≥ 1 and ≤ 179',
    );
  });
});

describe('sphere tracing', () => {
  const sphere = (x: number, y: number, z: number) => Math.hypot(x, y, z) - 1;
  const params = rayMarchSchema.parse({ method: 'rayMarch' });
  const settings = marchSettings(params, { width: 100, height: 100 }, 1.5);

  it('hits a unit sphere at its exact distance, within the pixel footprint', () => {
    const r = march(sphere, [0, 0, 4], [0, 0, -1], settings);
    expect(r.status).toBe(RAY_HIT);
    // Sphere tracing never passes the surface of an exact distance: it stops short by less than the threshold.
    expect(r.distance).toBeLessThanOrEqual(3);
    expect(3 - r.distance).toBeLessThan(settings.footprint * 3);
    // Oblique ray: analytic intersection.
    const dir = [0.2, 0, -1].map((v) => v / Math.hypot(0.2, 1)) as [number, number, number];
    const b = 4 * dir[2];
    const exact = -b - Math.sqrt(b * b - 15);
    const oblique = march(sphere, [0, 0, 4], dir, settings);
    expect(oblique.status).toBe(RAY_HIT);
    // Oblique incidence: the along-ray gap is the threshold over the cosine of the incidence angle.
    expect(Math.abs(oblique.distance - exact)).toBeLessThan(2 * settings.footprint * exact);
  });

  it('misses outside the bounding sphere without a step, and past it after some', () => {
    expect(march(sphere, [0, 0, 4], [0, 1, 0], settings)).toEqual({
      distance: -1,
      steps: 0,
      status: RAY_MISS,
    });
    const grazing = march(sphere, [0, 0, 4], [0.3, 0, -Math.sqrt(1 - 0.09)], settings);
    expect(grazing.status).toBe(RAY_MISS);
    expect(grazing.steps).toBeGreaterThan(0);
  });

  it('reports rays that run out of steps instead of calling them misses', () => {
    const r = march(sphere, [0, 0, 4], [0, 0, -1], { ...settings, maxSteps: 2, stepFactor: 0.1 });
    expect(r.status).toBe(RAY_OUT_OF_STEPS);
    expect(r.distance).toBeGreaterThan(0);
    expect(r.steps).toBe(2);
  });

  it('does not stall on a grazing ray along a surface (threshold grows with distance)', () => {
    const plane = (_x: number, y: number) => y + 1;
    const dir = [0, -0.001, -1].map((v) => v / Math.hypot(0.001, 1)) as [number, number, number];
    const r = march(plane, [0, 0, 0], dir, { ...settings, bound: 1e4, maxDistance: 1e4 });
    expect(r.status).toBe(RAY_HIT);
    expect(r.steps).toBeLessThan(300);
  });
});

describe('3D documents and programs', () => {
  it('a distance fractal defaults to rayMarch with a framing camera and the lit surface coloring', () => {
    const keyframe = keyframeSchema.parse({ fractal: { type: 'mandelbox' } });
    expect(keyframe.render.method).toBe('rayMarch');
    expect((keyframe.render.camera as { position: number[] }).position).toEqual([3.8, 3.0, 5.6]);
    expect(keyframe.shader.type).toBe('surface');
  });

  it('reports bad camera input through the document with the path', () => {
    const result = parseDocument({
      keyframes: [{ fractal: { type: 'mandelbulb' }, render: { method: 'rayMarch', camera: { fov: 500 } } }],
    });
    expect(result.ok).toBe(false);
    expect(JSON.stringify(result)).toContain('camera.fov');
  });

  const library = chunkLibrary();
  const program = (shader: Record<string, unknown>, output: 'color' | 'raw', fractal = 'mandelbulb') => {
    const keyframe = keyframeSchema.parse({
      fractal: { type: fractal },
      shader: { type: 'surface', ...shader },
    });
    const spec = keyframeScene(keyframe, { width: 96, height: 72 });
    return assemble(library, { language: 'glsl', parts: spec.program![output] });
  };

  it('compiles only the shading features that are on', () => {
    const plain = program({ shadows: false, ambientOcclusion: 0, fog: 0 }, 'color');
    expect(plain.source).not.toContain('softShadow');
    expect(plain.source).not.toContain('ambientOcclusion');
    expect(plain.source).not.toContain('applyFog');
    expect(plain.source).toContain('surfaceNormal');
    const full = program({ shadows: true, ambientOcclusion: 0.5, fog: 0.1 }, 'color');
    expect(full.source).toContain('shadow = softShadow(');
    expect(full.source).toContain('occlusion = ambientOcclusion(');
    expect(full.source).toContain('color = applyFog(');
    expect(full.source).toContain('#define C_LIGHTS 2');
  });

  it('the raw program carries no lighting and writes [distance, steps, status, trap]', () => {
    for (const plugin of distanceFractals) {
      const raw = program({}, 'raw', plugin.id);
      expect(raw.source).not.toContain('shade(');
      expect(raw.source).toContain('hit.status == RAY_MISS ? -1.0 : hit.t');
      expect(raw.uniforms.f_bound).toBeCloseTo(plugin.bound(plugin.schema.parse({ type: plugin.id })), 12);
    }
  });
});
