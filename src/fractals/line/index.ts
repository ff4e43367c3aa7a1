import type { LineFractalPlugin } from '../../plugins/types.ts';
import { apollonian } from './apollonian.ts';
import { cantor } from './cantor.ts';
import { cantorFunction } from './cantorFunction.ts';
import { chaosGame } from './chaosGame.ts';
import { koch } from './koch.ts';
import { sierpinskiCarpet } from './sierpinskiCarpet.ts';
import { sierpinskiTriangle } from './sierpinskiTriangle.ts';
import { tree } from './tree.ts';
import { weierstrass } from './weierstrass.ts';

/** Line fractals drawn on Canvas2D. */
export const lineFractals: readonly LineFractalPlugin[] = [
  cantor,
  cantorFunction,
  tree,
  koch,
  sierpinskiTriangle,
  sierpinskiCarpet,
  weierstrass,
  apollonian,
  chaosGame,
];
