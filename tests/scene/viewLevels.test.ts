import { describe, expect, it } from 'vitest';
import { fractals } from '../../src/registry/registry.ts';
import type { EscapeFractalPlugin } from '../../src/plugins/types.ts';
import { viewLevels } from '../../src/scene/viewLevels.ts';

/** The Mandelbrot plugin with its reference counting the points it is asked for. */
function counted(): { plugin: EscapeFractalPlugin; calls: () => number } {
  const base = fractals.require('mandelbrot') as EscapeFractalPlugin;
  let calls = 0;
  const plugin: EscapeFractalPlugin = {
    ...base,
    reference: (params, ctx) => {
      const at = base.reference(params, ctx);
      return (x, y) => {
        calls++;
        return at(x, y);
      };
    },
  };
  return { plugin, calls: () => calls };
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

  it('coarsens the grid where the iteration cap would stall the page, never below 2 rows', () => {
    const { plugin, calls } = counted();
    const params = plugin.schema.parse({ type: 'mandelbrot', iterations: 1_000_000 });
    viewLevels(plugin, params, { needs: [] }, frame('2.4'));
    // 2 rows × 4 columns: at most 8 points of at most 10⁶ iterations each
    expect(calls()).toBe(8);
  });
});
