import type { ColoringPlugin } from '../../plugins/types.ts';
import { surface } from './surface.ts';

/** Colorings of ray-marched surfaces (distance fractals). */
export const surfaceColorings: readonly ColoringPlugin[] = [surface];
