import { escapeColorings } from '../colorings/index.ts';
import { lineColorings } from '../colorings/line/index.ts';
import { surfaceColorings } from '../colorings/surface/index.ts';
import { distanceFractals } from '../fractals/distance/index.ts';
import { escapeFractals } from '../fractals/escape/index.ts';
import { lineFractals } from '../fractals/line/index.ts';
import { complexPlot } from '../renderMethods/complexPlot.ts';
import { draw } from '../renderMethods/draw.ts';
import { rayMarch } from '../renderMethods/rayMarch.ts';
import type { ColoringPlugin, FractalPlugin, RenderMethodPlugin } from '../plugins/types.ts';

/**
 * The one place plugins are registered. The document schema looks plugins up here when it parses, so a
 * plugin registered at run time (the plugin API) is immediately valid in documents, URLs and panels.
 */
class Registry<P extends { readonly id: string }> {
  readonly #items = new Map<string, P>();
  constructor(readonly kind: string) {}

  register(plugin: P): void {
    if (this.#items.has(plugin.id)) throw new Error(`${this.kind} "${plugin.id}" is already registered`);
    this.#items.set(plugin.id, plugin);
  }
  get(id: string): P | undefined {
    return this.#items.get(id);
  }
  require(id: string): P {
    const plugin = this.#items.get(id);
    if (!plugin) throw new Error(`unknown ${this.kind} "${id}"`);
    return plugin;
  }
  ids(): string[] {
    return [...this.#items.keys()];
  }
  all(): P[] {
    return [...this.#items.values()];
  }
}

export const fractals = new Registry<FractalPlugin>('fractal');
export const colorings = new Registry<ColoringPlugin>('coloring');
export const renderMethods = new Registry<RenderMethodPlugin>('render method');

for (const plugin of [...escapeFractals, ...distanceFractals, ...lineFractals]) fractals.register(plugin);
for (const plugin of [...escapeColorings, ...lineColorings, ...surfaceColorings]) colorings.register(plugin);
for (const plugin of [complexPlot, draw, rayMarch]) renderMethods.register(plugin);
