import type { DocumentStore } from '../../document/store.ts';
import type { Framing } from '../framing.ts';

/**
 * A navigator turns pointer, touch, wheel and key input on the view into document commands. The app picks
 * one per render method (plane navigation for complex plots and drawings, a camera for ray marching) and
 * swaps them when the method changes.
 */
export interface NavigatorContext {
  readonly element: HTMLElement;
  readonly store: DocumentStore;
  /** index of the keyframe being shown */
  keyframeIndex(): number;
  /** size in CSS pixels of the view the image fills */
  viewSize(): { width: number; height: number };
  /** the view is drawn centered in the free area: its offset from the element's center, and its size */
  framing(): Framing;
  /** the view is moving (drag, pinch, fly): the app renders a fast preview until `settled()` */
  moving(): void;
  settled(): void;
}

export interface Navigator {
  /** Removes every listener it added. */
  detach(): void;
}

export type NavigatorFactory = (ctx: NavigatorContext) => Navigator;
