import type { DistanceFractalPlugin } from '../../plugins/types.ts';
import { juliabulb, mandelbulb } from './bulb.ts';
import { kaleidoscopicIFS } from './kaleidoscopicIFS.ts';
import { mandelbox } from './mandelbox.ts';
import { mengerSponge } from './mengerSponge.ts';
import { quaternionJulia } from './quaternionJulia.ts';

/** Distance-estimated 3D fractals for the ray marcher. */
export const distanceFractals: readonly DistanceFractalPlugin[] = [
  mandelbulb,
  juliabulb,
  mandelbox,
  quaternionJulia,
  mengerSponge,
  kaleidoscopicIFS,
];
