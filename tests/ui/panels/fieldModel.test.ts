import { describe, expect, it } from 'vitest';
import { settingsSchema } from '../../../src/document/schema.ts';
import { colorings, fractals, renderMethods } from '../../../src/registry/registry.ts';
import {
  fieldsOf,
  getIn,
  labelOf,
  setIn,
  sliderScale,
  type FieldModel,
} from '../../../src/ui/panels/fieldModel.ts';

const byKey = (fields: FieldModel[], key: string) => fields.find((f) => f.key === key)!;

describe('fieldModel', () => {
  it('reads ranges, integers, booleans, enums, colors and complex pairs from plugin schemas', () => {
    const mandelbrot = fieldsOf(fractals.require('mandelbrot').schema, ['type']);
    expect(mandelbrot.map((f) => f.key)).toEqual([
      'power',
      'iterations',
      'bailout',
      'interiorCheck',
      'periodicity',
    ]);
    expect(byKey(mandelbrot, 'power')).toMatchObject({ kind: 'number', integer: true, min: 2, max: 32 });
    // a limit or "auto": the number's editor with a switch for the word, and the number it switches back to
    expect(byKey(mandelbrot, 'iterations')).toMatchObject({
      kind: 'number',
      integer: true,
      min: 1,
      max: 10_000_000,
      word: 'auto',
      example: 1000,
    });
    expect(byKey(mandelbrot, 'power')).not.toHaveProperty('word');
    expect(byKey(mandelbrot, 'bailout')).toMatchObject({
      kind: 'number',
      integer: false,
      min: 1,
      exclusiveMin: true,
      max: 1e18,
    });
    expect(byKey(mandelbrot, 'interiorCheck')).toMatchObject({ kind: 'boolean', label: 'Interior check' });
    const julia = fieldsOf(fractals.require('julia').schema, ['type']);
    expect(byKey(julia, 'c')).toMatchObject({
      kind: 'tuple',
      items: [{ kind: 'number' }, { kind: 'number' }],
    });
    const smooth = fieldsOf(colorings.require('smooth').schema, ['type']);
    expect(byKey(smooth, 'palette')).toMatchObject({
      kind: 'enum',
      options: expect.arrayContaining(['classic', 'fire']),
    });
    expect(byKey(smooth, 'interior')).toMatchObject({ kind: 'color' });
  });

  it('gives Newton and the formula fractal the same limit editor with its auto switch', () => {
    const newton = byKey(fieldsOf(fractals.require('newton').schema, ['type']), 'iterations');
    expect(newton).toMatchObject({ kind: 'number', integer: true, min: 1, max: 100_000, word: 'auto' });
    const formula = byKey(fieldsOf(fractals.require('formula').schema, ['type']), 'iterations');
    expect(formula).toMatchObject({ kind: 'number', integer: true, min: 1, max: 10_000_000, word: 'auto' });
  });

  it('gives deep coordinates decimal text fields and nested objects their own group', () => {
    const plot = fieldsOf(renderMethods.require('complexPlot').schema, ['method']);
    expect(byKey(plot, 'center')).toMatchObject({
      kind: 'tuple',
      items: [{ kind: 'decimal' }, { kind: 'decimal' }],
    });
    expect(byKey(plot, 'scale')).toMatchObject({ kind: 'decimal' });
    const march = fieldsOf(renderMethods.require('rayMarch').schema, ['method']);
    const camera = byKey(march, 'camera');
    expect(camera.kind).toBe('object');
    if (camera.kind === 'object')
      expect(camera.fields.map((f) => f.kind)).toEqual(['tuple', 'tuple', 'tuple', 'number']);
  });

  it('edits lists as JSON and marks optional settings', () => {
    const newton = fieldsOf(fractals.require('newton').schema, ['type']);
    expect(byKey(newton, 'roots')).toMatchObject({ kind: 'json' });
    const settings = fieldsOf(settingsSchema);
    expect(byKey(settings, 'bitrate')).toMatchObject({ kind: 'number', optional: true });
    expect(byKey(settings, 'width')).toMatchObject({ kind: 'number', optional: false });
  });

  it('gives every registered plugin a form without errors', () => {
    for (const plugin of [...fractals.all(), ...colorings.all(), ...renderMethods.all()]) {
      const fields = fieldsOf(plugin.schema, ['type', 'method']);
      expect(fields.length, plugin.id).toBeGreaterThan(0);
    }
  });

  it('maps sliders linearly for small ranges and logarithmically over decades', () => {
    const linear = sliderScale({
      kind: 'number',
      key: 'offset',
      label: 'Offset',
      integer: false,
      min: 0,
      max: 1,
      optional: false,
    })!;
    expect(linear.toValue(0.35)).toBe(0.35);
    expect(linear.toPosition(0.35)).toBeCloseTo(0.35, 12);
    const log = sliderScale({
      kind: 'number',
      key: 'iterations',
      label: 'Iterations',
      integer: true,
      min: 1,
      max: 1e7,
      optional: false,
    })!;
    expect(log.toValue(0)).toBe(1);
    expect(log.toValue(1)).toBe(1e7);
    expect(log.toValue(log.toPosition(1000))).toBe(1000);
    expect(
      sliderScale({ kind: 'number', key: 'x', label: 'X', integer: false, optional: false }),
    ).toBeUndefined();
  });

  it('sets and gets nested values without touching the original', () => {
    const camera = { position: [0, 0, 4], fov: 45 };
    const next = setIn(camera, ['position', 2], 6);
    expect(next).toEqual({ position: [0, 0, 6], fov: 45 });
    expect(camera.position[2]).toBe(4);
    expect(getIn({ camera: next }, ['camera', 'position', 2])).toBe(6);
    expect(labelOf('framesPerKeyframe')).toBe('Frames per keyframe');
  });
});
