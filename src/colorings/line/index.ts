import type { ColoringPlugin } from '../../plugins/types.ts';
import { branch } from './branch.ts';
import { depth } from './depth.ts';
import { gradient } from './gradient.ts';
import { solid } from './solid.ts';

/** Colorings of line fractals (render method `draw`). */
export const lineColorings: readonly ColoringPlugin[] = [solid, depth, branch, gradient];
