import { fractals } from '../../src/registry/registry.ts';
import { deepSupport } from '../../src/scene/sceneSpec.ts';

/** A fractal's own deep-zoom support at these document parameters (defaults filled in by its schema). */
export function supportOf(fractal: { type: string } & Record<string, unknown>) {
  const plugin = fractals.require(fractal.type);
  return deepSupport(plugin, plugin.schema.parse(fractal));
}
