import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { keyframeSchema } from '../../../src/document/schema.ts';
import { lineFractals } from '../../../src/fractals/line/index.ts';
import { colorings, fractals } from '../../../src/registry/registry.ts';
import { keyframeScene } from '../../../src/scene/sceneSpec.ts';
import { sceneDrawing } from '../../../src/renderers/canvas2d/sceneDrawing.ts';

const NAMES = [
  'cantor',
  'cantorFunction',
  'tree',
  'koch',
  'sierpinskiTriangle',
  'sierpinskiCarpet',
  'weierstrass',
  'apollonian',
  'chaosGame',
];

describe('line fractal plugins', () => {
  it('registers the type names scripts rely on, drawn with `draw`, and the four line colorings', () => {
    expect(lineFractals.map((f) => f.id)).toEqual(NAMES);
    for (const id of NAMES) expect(fractals.require(id).kind).toBe('line');
    for (const id of ['solid', 'depth', 'branch', 'gradient'])
      expect(colorings.require(id).appliesTo).toEqual(['line']);
  });

  it.each(NAMES)('%s renders a sensible default from its type alone', (type) => {
    const keyframe = keyframeSchema.parse({ fractal: { type } });
    expect(keyframe.render.method).toBe('draw');
    const spec = keyframeScene(keyframe, { width: 320, height: 180 });
    expect(spec.renderer).toBe('canvas2d');
    expect(spec.program).toBeUndefined();
    expect(spec.notices).toEqual([]);
    const { counts } = sceneDrawing(spec);
    expect(counts.segments + counts.polygons + counts.circles + counts.dots).toBeGreaterThan(50);
    // every parameter has an interpolation kind
    const fields = Object.keys(fractals.require(type).schema.parse({ type }) as object).filter(
      (k) => k !== 'type',
    );
    expect(Object.keys(fractals.require(type).interpolation).sort()).toEqual(fields.sort());
  });

  it('rejects bad parameters with a message naming the field', () => {
    const error = (fractal: unknown) => {
      const result = parseDocument({ keyframes: [{ fractal }] });
      return result.ok ? 'ok' : result.errors.join('\n');
    };
    expect(error({ type: 'cantor', keep: [0, 3] })).toMatch(
      /keyframes\[0\]\.fractal\.keep\[1\]: expected an index below the denominator 3/,
    );
    expect(error({ type: 'cantor', keep: [0, 1, 2] })).toMatch(
      /fractal\.keep: expected to remove at least one part/,
    );
    expect(error({ type: 'tree', branches: 1 })).toMatch(/fractal\.branches: expected an integer ≥ 2/);
    expect(error({ type: 'apollonian', radii: [1, 1, 0.01] })).toMatch(
      /fractal\.radii: expected radii whose circles fit/,
    );
    expect(error({ type: 'koch', variant: 'square' })).toMatch(
      /fractal\.variant: expected one of "snowflake", "curve"/,
    );
    expect(error({ type: 'chaosGame', ratio: 0 })).toMatch(/fractal\.ratio: expected a number > 0/);
    const drawn = parseDocument({ keyframes: [{ fractal: { type: 'koch' }, shader: { type: 'smooth' } }] });
    expect(drawn.ok ? '' : drawn.errors.join()).toMatch(
      /coloring smooth does not apply to line fractals like koch/,
    );
  });

  it('warns when the Weierstrass parameters break 0 < a < 1 and ab ≥ 1 + 3π/2', () => {
    const notices = (fractal: Record<string, unknown>) =>
      keyframeScene(keyframeSchema.parse({ fractal: { type: 'weierstrass', ...fractal } }), {
        width: 64,
        height: 64,
      }).notices;
    expect(notices({ a: 0.5, b: 13 })).toEqual([]);
    expect(notices({ a: 0.5, b: 7 }).join()).toMatch(/a·b = 3\.500 is below 1 \+ 3π\/2 ≈ 5\.712/);
    expect(notices({ a: 1.2, b: 13 }).join()).toMatch(/a = 1\.2 is outside 0 < a < 1/);
    expect(notices({ a: 0.5, b: 12 }).join()).toMatch(/b = 12 is not an odd integer/);
  });

  it('gives the tree a preset whose tips fill a Sierpiński triangle', () => {
    const preset = fractals.require('tree');
    expect(preset.kind === 'line' && preset.presets?.sierpinski).toMatchObject({ branches: 3, ratio: 0.5 });
  });
});
