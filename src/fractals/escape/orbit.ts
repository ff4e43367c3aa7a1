import type { ChannelNeed } from '../../plugins/types.ts';

/** Slot contributions for the optional per-iteration channels a coloring asked for. */
export function orbitShaderSlots(needs: readonly ChannelNeed[]): Record<string, readonly string[]> {
  if (!needs.includes('trap')) return {};
  return { orbit_init: ['channel/trapInit'], orbit_step: ['channel/trapStep'] };
}
