import { describe, expect, it } from 'vitest';
import { julia, juliaSchema } from '../../src/fractals/escape/julia.ts';
import { mandelbrot, mandelbrotSchema } from '../../src/fractals/escape/mandelbrot.ts';
import { pixelToPoint } from '../../src/scene/pixelContract.ts';
import { referenceCase, type ReferenceCase } from '../referenceCases.ts';

const noNeeds = { needs: [] } as const;

function evaluator(ref: ReferenceCase) {
  if (ref.fractal === 'mandelbrot') {
    const params = mandelbrotSchema.parse({
      type: 'mandelbrot',
      iterations: ref.maxiter,
      bailout: ref.bailout,
    });
    return mandelbrot.reference(params, noNeeds);
  }
  const params = juliaSchema.parse({
    type: 'julia',
    c: [Number(ref.c![0]), Number(ref.c![1])],
    iterations: ref.maxiter,
    bailout: ref.bailout,
  });
  return julia.reference(params, noNeeds);
}

describe.each(['pub-full', 'pub-julia'])('CPU reference against %s', (id) => {
  const ref = referenceCase(id);
  it('matches every stable sample exactly', () => {
    const f = evaluator(ref);
    const center = [Number(ref.center[0]), Number(ref.center[1])] as const;
    const stable = ref.samples.filter((s) => s.stable);
    expect(stable.length).toBeGreaterThan(150);
    const wrong = stable
      .map((s) => {
        const [x, y] = pixelToPoint(
          s.i,
          s.j,
          ref.width,
          ref.height,
          center,
          Number(ref.scale),
          ref.rotation ?? 0,
        );
        return { ...s, got: f(x, y).count };
      })
      .filter((s) => s.got !== s.count);
    expect(wrong).toEqual([]);
  });
});
