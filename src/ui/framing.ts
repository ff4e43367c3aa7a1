import type { Keyframe } from '../document/schema.ts';
import {
  applyGesture,
  planeViewOf,
  type PlaneView,
  type ScreenPoint,
  type ViewportSize,
} from './navigation/viewMath.ts';

/**
 * On-screen framing: the canvas fills the window, but panels cover part of it, so the app draws the
 * document's view centered in the free area (the part no panel covers) instead of the canvas. Only the app's
 * own screen does this: a document's view is the view, and the CLI and exports render it centered.
 */
export interface Framing {
  /** the free area's center minus the view's center, CSS pixels */
  readonly offset: ScreenPoint;
  /** the free area's size, CSS pixels */
  readonly free: ViewportSize;
}

export const UNFRAMED: Framing = { offset: { x: 0, y: 0 }, free: { width: 1, height: 1 } };

/**
 * The free area as the layout places it: `probe` is an invisible element the stylesheet sizes to the part
 * of the window that panels leave uncovered (the stylesheet is the one home of the layout).
 */
export function measureFraming(view: HTMLElement, probe: HTMLElement): Framing {
  const v = view.getBoundingClientRect();
  const f = probe.getBoundingClientRect();
  if (!(f.width > 0 && f.height > 0)) return { ...UNFRAMED, free: { width: v.width, height: v.height } };
  return {
    offset: {
      x: f.left + f.width / 2 - (v.left + v.width / 2),
      y: f.top + f.height / 2 - (v.top + v.height / 2),
    },
    free: { width: f.width, height: f.height },
  };
}

export function sameFraming(a: Framing, b: Framing): boolean {
  return (
    a.offset.x === b.offset.x &&
    a.offset.y === b.offset.y &&
    a.free.width === b.free.width &&
    a.free.height === b.free.height
  );
}

/** The keyframe drawn on screen: its plane view moved so its center lies at the free area's center. */
export function framedKeyframe(keyframe: Keyframe, size: ViewportSize, framing: Framing): Keyframe {
  const { x, y } = framing.offset;
  const view = planeViewOf(keyframe.render);
  if (!view || (x === 0 && y === 0)) return keyframe;
  const middle = { x: size.width / 2, y: size.height / 2 };
  // the point under the canvas's center is the document's center: bring it to the free area's center
  const moved = applyGesture(view, size, { from: { x: middle.x - x, y: middle.y - y }, to: middle });
  return { ...keyframe, render: { ...keyframe.render, center: [...moved.center] } } as Keyframe;
}

/**
 * A view that shows at least what `view` shows in a frame of `aspect` (width / height) when it is drawn in
 * the free area: a free area narrower than that frame gets a larger scale. The default and reset views are
 * made for the document's frame, so in a tall phone's free area the whole set stays in sight.
 */
export function fittedView(view: PlaneView, free: ViewportSize, aspect: number): PlaneView {
  const freeAspect = free.width / Math.max(1, free.height);
  if (!(freeAspect > 0) || freeAspect >= aspect) return view;
  const widened = applyGesture(view, free, {
    from: { x: free.width / 2, y: free.height / 2 },
    to: { x: free.width / 2, y: free.height / 2 },
    zoom: freeAspect / aspect,
  });
  return { ...view, scale: widened.scale };
}
