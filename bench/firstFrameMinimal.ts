/**
 * The first-frame baseline (`bench/firstFrame.ts`): the minimal hand-written Mandelbrot drawing the default
 * view once at the window's size with the default scene's 1000 iterations, as a one-file page would: the
 * time a WebGL2 page with no start-up of its own takes to a picture here, browser and software GPU included.
 */
import { MinimalMandelbrot } from './minimalMandelbrot.ts';

const canvas = document.querySelector('canvas')!;
const ratio = Math.min(window.devicePixelRatio || 1, 2);
new MinimalMandelbrot(canvas).render(
  Math.round(canvas.clientWidth * ratio),
  Math.round(canvas.clientHeight * ratio),
  [-0.5, 0],
  2.5,
  1000,
);
performance.mark('chaos:first-frame');
