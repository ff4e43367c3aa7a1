import { describe, expect, it } from 'vitest';
import { addDec, formatDec, parseDec } from '../../../src/core/decimal.ts';
import {
  applyGesture,
  screenAngle,
  screenToPlane,
  wrapAngle,
  type PlaneView,
} from '../../../src/ui/navigation/viewMath.ts';

const size = { width: 640, height: 400 };
const view: PlaneView = { center: ['-0.5', '0.25'], scale: '2.5', rotation: 0.7 };

// Centers keep digits down to ~1e-6 of a pixel (2.5 / 400 here), so that is the exactness to expect.
function close(a: [number, number], b: [number, number], tol = 1e-8) {
  expect(Math.abs(a[0] - b[0])).toBeLessThan(tol);
  expect(Math.abs(a[1] - b[1])).toBeLessThan(tol);
}

describe('applyGesture', () => {
  it('keeps the point under the pointer under it while dragging, for a rotated non-square view', () => {
    for (const rotation of [0, 0.7, -2.9, Math.PI / 2]) {
      const v = { ...view, rotation };
      const from = { x: 100, y: 300 };
      const to = { x: 421, y: 37 };
      const next = applyGesture(v, size, { from, to });
      close(screenToPlane(next, size, to), screenToPlane(v, size, from));
      // every other point moved by the same screen distance
      close(
        screenToPlane(next, size, { x: 10 + 321, y: 20 - 263 }),
        screenToPlane(v, size, { x: 10, y: 20 }),
      );
      expect(next.scale).toBe('2.5');
      expect(next.rotation).toBeCloseTo(rotation, 15);
    }
  });

  it('zooms about the cursor', () => {
    const p = { x: 500, y: 90 };
    const next = applyGesture(view, size, { from: p, to: p, zoom: 1.25 });
    close(screenToPlane(next, size, p), screenToPlane(view, size, p));
    expect(Number(next.scale)).toBeCloseTo(2, 15);
  });

  it('keeps both fingers of a pinch-rotate on their points', () => {
    const a0 = { x: 200, y: 150 };
    const b0 = { x: 400, y: 260 };
    const a1 = { x: 150, y: 210 };
    const b1 = { x: 470, y: 100 };
    const mid = (p: { x: number; y: number }, q: { x: number; y: number }) => ({
      x: (p.x + q.x) / 2,
      y: (p.y + q.y) / 2,
    });
    const zoom = Math.hypot(b1.x - a1.x, b1.y - a1.y) / Math.hypot(b0.x - a0.x, b0.y - a0.y);
    const turn = screenAngle(a1, b1) - screenAngle(a0, b0);
    const next = applyGesture(view, size, { from: mid(a0, b0), to: mid(a1, b1), zoom, turn });
    close(screenToPlane(next, size, a1), screenToPlane(view, size, a0), 1e-9);
    close(screenToPlane(next, size, b1), screenToPlane(view, size, b0), 1e-9);
  });

  it('pans a view 1e-300 deep exactly in decimal digits', () => {
    const deep: PlaneView = {
      center: ['-0.7436438870371587047521915061147', '0.1318259043091895'],
      scale: '1e-300',
      rotation: 0,
    };
    const next = applyGesture(deep, size, { from: { x: 320, y: 200 }, to: { x: 220, y: 200 } });
    // 100 px of a 400 px tall view is a quarter of the height
    // (dragging left moves the view right by 0.25e-300)
    expect(next.center[0]).toBe(formatDec(addDec(parseDec(deep.center[0]), parseDec('0.25e-300'))));
    expect(next.center[0]).toMatch(/^-0\.74364388703715870475219150611469{269}75$/);
    expect(next.center[1]).toBe('0.1318259043091895');
  });

  it('ignores degenerate gestures and wraps angles', () => {
    expect(applyGesture(view, size, { from: { x: 0, y: 0 }, to: { x: 1, y: 1 }, zoom: 0 })).toBe(view);
    expect(applyGesture(view, size, { from: { x: 0, y: 0 }, to: { x: 1, y: 1 }, zoom: NaN })).toBe(view);
    expect(wrapAngle(3 * Math.PI)).toBeCloseTo(Math.PI, 12);
    expect(wrapAngle(-Math.PI)).toBe(Math.PI);
  });
});
