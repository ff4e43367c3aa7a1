import { describe, expect, it } from 'vitest';
import { defaultDocument } from '../../src/document/document.ts';
import { complexPlotSchema } from '../../src/renderMethods/complexPlot.ts';
import { framedKeyframe, fittedView, UNFRAMED } from '../../src/ui/framing.ts';
import { planeViewOf, screenToPlane } from '../../src/ui/navigation/viewMath.ts';

const size = { width: 1280, height: 800 };

function keyframe(rotation: number) {
  const doc = defaultDocument();
  const k = doc.keyframes[0]!;
  return { ...k, render: { ...k.render, center: ['-0.75', '0.1'], scale: '2.5', rotation } } as typeof k;
}

describe('framing the free area', () => {
  it('draws the document center at the free area center, at any rotation', () => {
    for (const rotation of [0, 0.7, -2.4]) {
      const k = keyframe(rotation);
      const framing = { offset: { x: -168, y: 40 }, free: { width: 944, height: 720 } };
      const framed = planeViewOf(framedKeyframe(k, size, framing).render)!;
      const at = screenToPlane(framed, size, { x: size.width / 2 - 168, y: size.height / 2 + 40 });
      expect(at[0]).toBeCloseTo(-0.75, 9);
      expect(at[1]).toBeCloseTo(0.1, 9);
      expect(framed.scale).toBe('2.5');
      expect(framed.rotation).toBe(rotation);
    }
  });

  it('leaves the document untouched when nothing is covered, and views without a plane alone', () => {
    const k = keyframe(0.3);
    expect(framedKeyframe(k, size, UNFRAMED)).toBe(k);
    const marched = { ...k, render: { method: 'rayMarch' } } as unknown as typeof k;
    expect(framedKeyframe(marched, size, { offset: { x: 10, y: 0 }, free: size })).toBe(marched);
  });

  it('widens the scale for a free area narrower than the frame, and only then', () => {
    const view = planeViewOf(complexPlotSchema.parse({ method: 'complexPlot' }))!;
    const tall = fittedView(view, { width: 375, height: 623 }, 16 / 9);
    expect(Number(tall.scale)).toBeCloseTo((2.5 * (16 / 9)) / (375 / 623), 9);
    expect(tall.center).toEqual(view.center);
    expect(fittedView(view, { width: 1920, height: 1080 }, 16 / 9)).toBe(view);
  });
});
