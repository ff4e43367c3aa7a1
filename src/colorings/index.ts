import type { ColoringPlugin } from '../plugins/types.ts';
import { dichromatic } from './dichromatic.ts';
import { iterative } from './iterative.ts';
import { monochromatic } from './monochromatic.ts';
import { orbitTrap } from './orbitTrap.ts';
import { random } from './random.ts';
import { root } from './root.ts';
import { smooth } from './smooth.ts';
import { trichromatic } from './trichromatic.ts';

/** Colorings of escape-time channels. */
export const escapeColorings: readonly ColoringPlugin[] = [
  smooth,
  iterative,
  monochromatic,
  dichromatic,
  trichromatic,
  orbitTrap,
  random,
  root,
];
