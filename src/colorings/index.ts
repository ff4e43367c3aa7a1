import type { ColoringPlugin } from '../plugins/types.ts';
import { smooth } from './smooth.ts';

/** Colorings of escape-time channels. */
export const escapeColorings: readonly ColoringPlugin[] = [smooth];
