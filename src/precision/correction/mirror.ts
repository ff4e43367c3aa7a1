import type { BlaPair } from '../bla/linearBla.ts';
import type { DeepPlan } from '../pipeline/plan.ts';
import { pixelGeometry, pixelOffset, type DeepView } from '../pipeline/view.ts';
import { perturbPixel } from '../kernels/pixelMirror.ts';
import type { ReferenceOrbit } from '../orbit/referenceOrbit.ts';
import { SLICE_MS, yieldToBrowser } from '../../core/work.ts';

/**
 * The correction pass of a deep render: the GPU marks pixels whose backward error is too large (class + 2);
 * each is recomputed here with double deltas (and the BLA steps valid for them) and the mark removed.
 * `raw` holds [count, class, nu, trap] rows from the top. Yields to the event loop every few milliseconds
 * and then calls `checkpoint`, which may throw to cancel. Returns how many pixels were corrected and the
 * largest backward error (pixels) of the recomputed counts.
 */
export async function correctUnreliable(
  raw: Float32Array,
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
  bla?: BlaPair,
  checkpoint?: () => void,
): Promise<{ corrected: number; backwardMax: number }> {
  const g = pixelGeometry(view);
  const params = { plane: plan.plane, power: plan.power, maxiter: plan.maxiter, bailout: plan.bailout };
  const options = { ...(bla ? { bla } : {}), pixel: { mant: g.mant, exp: g.exp } };
  let corrected = 0;
  let backwardMax = 0;
  let sliceStart = performance.now();
  for (let j = 0; j < view.height; j++) {
    for (let i = 0; i < view.width; i++) {
      const k = (j * view.width + i) * 4;
      if (!(raw[k + 1]! >= 2)) continue;
      const res = perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64', options);
      raw[k] = res.count;
      raw[k + 1] = res.cls;
      raw[k + 2] = res.nu;
      raw[k + 3] = keepTrap ? res.trap : 0;
      corrected++;
      backwardMax = Math.max(backwardMax, res.backward);
      if (performance.now() - sliceStart > SLICE_MS) {
        await yieldToBrowser();
        checkpoint?.();
        sliceStart = performance.now();
      }
    }
  }
  return { corrected, backwardMax };
}
