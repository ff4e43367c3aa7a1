import type { DistanceFractalPlugin } from '../../plugins/types.ts';

/** Distance-estimated 3D fractals for the ray marcher. */
export const distanceFractals: readonly DistanceFractalPlugin[] = [];
