import type { DeepPlan } from './deepScene.ts';
import { pixelGeometry, pixelOffset, type DeepView } from './deepView.ts';
import { perturbPixel } from './perturb.ts';
import type { ReferenceOrbit } from './referenceOrbit.ts';

/**
 * The correction pass of a deep render: the GPU marks pixels whose float32 deltas lost too many bits at a
 * rebase (class + 2); each is recomputed here with double deltas and the mark removed.
 * `raw` holds [count, class, nu, trap] rows from the top. Returns how many pixels were corrected.
 */
export function correctUnreliable(
  raw: Float32Array,
  view: DeepView,
  plan: DeepPlan,
  orbit: ReferenceOrbit,
  keepTrap: boolean,
): number {
  const g = pixelGeometry(view);
  const params = { fractal: plan.fractal, power: plan.power, maxiter: plan.maxiter, bailout: plan.bailout };
  let corrected = 0;
  for (let j = 0; j < view.height; j++) {
    for (let i = 0; i < view.width; i++) {
      const k = (j * view.width + i) * 4;
      if (!(raw[k + 1]! >= 2)) continue;
      const res = perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64');
      raw[k] = res.count;
      raw[k + 1] = res.cls;
      raw[k + 2] = res.nu;
      raw[k + 3] = keepTrap ? res.trap : 0;
      corrected++;
    }
  }
  return corrected;
}
