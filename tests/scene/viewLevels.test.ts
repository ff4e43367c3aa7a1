import { describe, expect, it } from 'vitest';
import { FIT_BINS } from '../../src/colorings/fit.ts';
import { fractals } from '../../src/registry/registry.ts';
import type { EscapeFractalPlugin } from '../../src/plugins/types.ts';
import { levelsLimit, viewLevels } from '../../src/scene/viewLevels.ts';
import { fixedLimit } from '../../src/schema/fields.ts';
import { SEAHORSE } from '../support/referenceCases.ts';

/** The Mandelbrot plugin with its reference counting the points it is asked for and recording its limits. */
function counted(): { plugin: EscapeFractalPlugin; calls: () => number; limits: number[] } {
  const base = fractals.require('mandelbrot') as EscapeFractalPlugin;
  let calls = 0;
  const limits: number[] = [];
  const plugin: EscapeFractalPlugin = {
    ...base,
    reference: (params, ctx) => {
      limits.push(fixedLimit(base.iterations(params)));
      const at = base.reference(params, ctx);
      return (x, y) => {
        calls++;
        return at(x, y);
      };
    },
  };
  return { plugin, calls: () => calls, limits };
}

const frame = (scale: string) => ({ center: ['-0.75', '0.1'] as const, scale, rotation: 0, aspect: 16 / 9 });

describe('view levels', () => {
  it('samples a 16-row grid for an ordinary iteration cap', () => {
    const { plugin, calls } = counted();
    const params = plugin.schema.parse({ type: 'mandelbrot', iterations: 1000 });
    const levels = viewLevels(plugin, params, { needs: [] }, frame('2.5')) ?? [];
    // the quantiles of the escaping samples' levels: rising from the view's lowest to its highest
    expect(levels.length).toBeGreaterThan(2);
    expect(levels.every((level, k) => k === 0 || level >= levels[k - 1]!)).toBe(true);
    expect(levels[levels.length - 1]!).toBeGreaterThan(levels[0]!);
    expect(calls()).toBe(16 * 28);
  });

  it('samples the same grid at every limit, counting its points only up to what its work allows', () => {
    const { plugin, calls, limits } = counted();
    const params = plugin.schema.parse({ type: 'mandelbrot', iterations: 1_000_000 });
    const levels = viewLevels(plugin, params, { needs: [] }, frame('2.4'));
    expect(calls()).toBe(16 * 28);
    expect(limits).toEqual([levelsLimit(1_000_000, 16 * 28)]);
    expect(limits[0]! * 16 * 28).toBeLessThanOrEqual(4e6);
    // the same levels as at any other limit past that cap: nothing to sample again
    const again = viewLevels(plugin, plugin.withLimit(params, 50_000), { needs: [] }, frame('2.4'));
    expect(again).toBe(levels);
    expect(calls()).toBe(16 * 28);
  });

  it('at the seahorse point keep the levels of a limit that doubled, and have none past double precision', () => {
    const plugin = fractals.require('mandelbrot') as EscapeFractalPlugin;
    const seahorse = (scale: string) => ({ center: SEAHORSE, scale, rotation: 0, aspect: 16 / 9 });
    // auto's limit at 1e-12 leaves a few of the grid's points running; doubled, they escape
    const at = (limit: number, scale: string) =>
      viewLevels(
        plugin,
        plugin.schema.parse({ type: 'mandelbrot', iterations: limit }),
        { needs: [] },
        seahorse(scale),
      );
    const chosen = at(4145, '1e-12');
    expect(chosen).toHaveLength(FIT_BINS + 1);
    expect(at(8290, '1e-12')).toEqual(chosen);
    // the grid's points are a few roundings apart: their double counts would say nothing of the view
    expect(at(17630, '1e-20')).toBeUndefined();
  });
});
