import type { LineFractalPlugin } from '../../plugins/types.ts';

/** Line fractals drawn on Canvas2D. */
export const lineFractals: readonly LineFractalPlugin[] = [];
