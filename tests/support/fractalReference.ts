import type { EscapeChannels } from '../../src/plugins/types.ts';
import { fractals } from '../../src/registry/registry.ts';

/**
 * The CPU reference of an escape-time fractal, looked up by its `type` in the plugin registry and given its
 * parameters through its own schema (defaults filled in): what the GPU's counts are compared with.
 */
export function fractalReference(params: {
  readonly type: string;
}): (x: number, y: number) => EscapeChannels {
  const plugin = fractals.require(params.type);
  if (plugin.kind !== 'escape') throw new Error(`fractal "${params.type}" is not an escape-time fractal`);
  return plugin.reference(plugin.schema.parse(params), { needs: [] });
}
