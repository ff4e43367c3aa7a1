import { setView } from '../../document/commands.ts';
import { renderMethods } from '../../registry/registry.ts';
import { fittedView } from '../framing.ts';
import type { Navigator, NavigatorContext, NavigatorFactory } from './types.ts';
import {
  applyGesture,
  planeViewOf,
  screenAngle,
  type Gesture,
  type PlaneView,
  type ScreenPoint,
} from './viewMath.ts';

/**
 * Navigation of 2D views (complex plots and drawings). Drag pans, a wheel zooms about the cursor, two fingers
 * pinch-zoom and rotate about their midpoint, a double tap zooms in; keys: arrows pan, +/− zoom, [ ] rotate,
 * 0 resets. Every gesture is computed from the view at its start (no error piles up over a long drag), sent as
 * one coalesced `move view` command per event and sealed on release, so one gesture is one undo step.
 */

/** Pause after which the next wheel tick or key press starts a new undo step and the view settles. */
const GESTURE_GAP_MS = 250;
const WHEEL_ZOOM_PER_PIXEL = 0.002;
const KEY_PAN = 0.1;
const KEY_ZOOM = 1.25;
const KEY_TURN = Math.PI / 24;
const DOUBLE_TAP_MS = 320;
const DOUBLE_TAP_SLOP = 24;
const TAP_SLOP = 8;

function planeView(ctx: NavigatorContext): PlaneView | undefined {
  const render = ctx.store.document.keyframes[ctx.keyframeIndex()]?.render;
  return render ? planeViewOf(render) : undefined;
}

interface Anchor {
  view: PlaneView;
  points: ScreenPoint[];
}

export const createPlaneNavigator: NavigatorFactory = (ctx) => new PlaneNavigator(ctx);

class PlaneNavigator implements Navigator {
  readonly #ctx: NavigatorContext;
  readonly #pointers = new Map<number, ScreenPoint>();
  #anchor: Anchor | undefined;
  #gesture = 0;
  #moved = false;
  #lastTap: { time: number; point: ScreenPoint } | undefined;
  #downAt: ScreenPoint | undefined;
  #gapTimer: ReturnType<typeof setTimeout> | undefined;
  #gapGesture: string | undefined;
  readonly #remove: (() => void)[] = [];

  constructor(ctx: NavigatorContext) {
    this.#ctx = ctx;
    const el = ctx.element;
    el.style.touchAction = 'none';
    this.#listen(el, 'pointerdown', (e) => this.#down(e));
    this.#listen(el, 'pointermove', (e) => this.#move(e));
    this.#listen(el, 'pointerup', (e) => this.#up(e));
    this.#listen(el, 'pointercancel', (e) => this.#up(e));
    this.#listen(el, 'wheel', (e) => this.#wheel(e), { passive: false });
    this.#listen(el, 'keydown', (e) => this.#key(e));
  }

  detach(): void {
    for (const remove of this.#remove) remove();
    this.#remove.length = 0;
    this.#endGap();
    if (this.#anchor) this.#end();
  }

  #listen<K extends keyof HTMLElementEventMap>(
    target: HTMLElement,
    type: K,
    handler: (event: HTMLElementEventMap[K]) => void,
    opts?: AddEventListenerOptions,
  ): void {
    target.addEventListener(type, handler, opts);
    this.#remove.push(() => target.removeEventListener(type, handler, opts));
  }

  /** A pointer's position where the document's view puts it: the view is drawn framed in the free area. */
  #point(e: { clientX: number; clientY: number }): ScreenPoint {
    const rect = this.#ctx.element.getBoundingClientRect();
    const { offset } = this.#ctx.framing();
    return { x: e.clientX - rect.left - offset.x, y: e.clientY - rect.top - offset.y };
  }

  #down(e: PointerEvent): void {
    if (e.pointerType === 'mouse' && e.button !== 0) return;
    this.#ctx.element.focus({ preventScroll: true });
    try {
      this.#ctx.element.setPointerCapture(e.pointerId);
    } catch {
      // a pointer the browser no longer tracks (or a synthetic one): follow it without capture
    }
    this.#pointers.set(e.pointerId, this.#point(e));
    if (this.#pointers.size > 1) this.#moved = true; // a pinch is never a tap
    if (this.#pointers.size === 1) {
      this.#endGap();
      this.#gesture++;
      this.#moved = false;
      this.#downAt = this.#point(e);
      this.#ctx.moving();
    }
    this.#rebase();
  }

  #move(e: PointerEvent): void {
    if (!this.#pointers.has(e.pointerId)) return;
    this.#pointers.set(e.pointerId, this.#point(e));
    const anchor = this.#anchor;
    if (!anchor) return;
    const now = [...this.#pointers.values()];
    if (this.#downAt && Math.hypot(now[0]!.x - this.#downAt.x, now[0]!.y - this.#downAt.y) > TAP_SLOP)
      this.#moved = true;
    if (now.length !== anchor.points.length) return;
    this.#send(anchor.view, gestureBetween(anchor.points, now), `gesture-${this.#gesture}`);
  }

  #up(e: PointerEvent): void {
    if (!this.#pointers.delete(e.pointerId)) return;
    if (this.#pointers.size > 0) {
      this.#rebase(); // a finger lifted: the other goes on panning from where the view is now
      return;
    }
    const point = this.#point(e);
    const tapped = !this.#moved && e.type === 'pointerup';
    this.#end();
    if (!tapped) return;
    const last = this.#lastTap;
    if (
      last &&
      e.timeStamp - last.time < DOUBLE_TAP_MS &&
      Math.hypot(point.x - last.point.x, point.y - last.point.y) < DOUBLE_TAP_SLOP
    ) {
      this.#lastTap = undefined;
      this.#once({ from: point, to: point, zoom: 2 }, 'double tap');
    } else {
      this.#lastTap = { time: e.timeStamp, point };
    }
  }

  #rebase(): void {
    const view = planeView(this.#ctx);
    this.#anchor = view ? { view, points: [...this.#pointers.values()].slice(0, 2) } : undefined;
  }

  #end(): void {
    this.#anchor = undefined;
    this.#pointers.clear();
    this.#ctx.store.seal();
    this.#ctx.settled();
  }

  #wheel(e: WheelEvent): void {
    e.preventDefault();
    const lines = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? this.#ctx.viewSize().height : 1;
    // a trackpad pinch arrives as a wheel with ctrlKey and small deltas: give it more zoom per unit
    const dy = e.deltaY * lines * (e.ctrlKey ? 5 : 1);
    const zoom = Math.exp(-dy * WHEEL_ZOOM_PER_PIXEL);
    const p = this.#point(e);
    this.#stepped({ from: p, to: p, zoom }, 'wheel');
  }

  #key(e: KeyboardEvent): void {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const { width, height } = this.#ctx.viewSize();
    const c = { x: width / 2, y: height / 2 };
    const pan = (dx: number, dy: number): Gesture => ({
      from: c,
      to: { x: c.x - dx * height, y: c.y - dy * height },
    });
    let gesture: Gesture | undefined;
    switch (e.key) {
      case 'ArrowLeft':
        gesture = pan(-KEY_PAN, 0);
        break;
      case 'ArrowRight':
        gesture = pan(KEY_PAN, 0);
        break;
      case 'ArrowUp':
        gesture = pan(0, -KEY_PAN);
        break;
      case 'ArrowDown':
        gesture = pan(0, KEY_PAN);
        break;
      case '+':
      case '=':
        gesture = { from: c, to: c, zoom: KEY_ZOOM };
        break;
      case '-':
      case '_':
        gesture = { from: c, to: c, zoom: 1 / KEY_ZOOM };
        break;
      case '[':
        gesture = { from: c, to: c, turn: KEY_TURN };
        break;
      case ']':
        gesture = { from: c, to: c, turn: -KEY_TURN };
        break;
      case '0':
        e.preventDefault();
        this.#reset();
        return;
      default:
        return;
    }
    e.preventDefault();
    this.#stepped(gesture, `key-${e.key}`);
  }

  /** A wheel tick or key press: ticks in quick succession are one step and one preview burst. */
  #stepped(gesture: Gesture, kind: string): void {
    const view = planeView(this.#ctx);
    if (!view) return;
    if (this.#gapGesture === undefined || !this.#gapGesture.startsWith(kind + ':')) {
      this.#endGap();
      this.#gapGesture = `${kind}:${++this.#gesture}`;
      this.#ctx.moving();
    }
    this.#send(view, gesture, this.#gapGesture);
    clearTimeout(this.#gapTimer);
    this.#gapTimer = setTimeout(() => this.#endGap(), GESTURE_GAP_MS);
  }

  #endGap(): void {
    clearTimeout(this.#gapTimer);
    this.#gapTimer = undefined;
    if (this.#gapGesture === undefined) return;
    this.#gapGesture = undefined;
    this.#ctx.store.seal();
    this.#ctx.settled();
  }

  #once(gesture: Gesture, label: string): void {
    const view = planeView(this.#ctx);
    if (view) this.#send(view, gesture, `${label}-${++this.#gesture}`);
    this.#ctx.store.seal();
  }

  #reset(): void {
    const index = this.#ctx.keyframeIndex();
    const render = this.#ctx.store.document.keyframes[index]?.render;
    if (!render) return;
    // the render method's own defaults, so a new plane method resets without a table here
    const defaults = renderMethods.get(render.method)?.schema.safeParse({ method: render.method });
    const view = defaults?.success ? planeViewOf(defaults.data as Record<string, unknown>) : undefined;
    if (!view) return;
    const { width, height } = this.#ctx.store.document.settings;
    const fitted = fittedView(view, this.#ctx.framing().free, width / height);
    this.#ctx.store.dispatch(setView(index, fitted), { origin: this });
  }

  #send(view: PlaneView, gesture: Gesture, key: string): void {
    const next = applyGesture(view, this.#ctx.viewSize(), gesture);
    if (next === view) return;
    try {
      this.#ctx.store.dispatch(setView(this.#ctx.keyframeIndex(), next), {
        history: 'coalesce',
        coalesceKey: key,
        origin: this,
      });
    } catch (error) {
      // a view the schema refuses (a scale that underflowed to 0, say) is simply not taken
      console.warn('view change refused', error);
    }
  }
}

/** The similarity that takes the anchor pointers to the current ones (one pointer: a pure pan). */
export function gestureBetween(from: readonly ScreenPoint[], to: readonly ScreenPoint[]): Gesture {
  if (from.length < 2 || to.length < 2) return { from: from[0]!, to: to[0]! };
  const [a0, b0] = from as [ScreenPoint, ScreenPoint];
  const [a1, b1] = to as [ScreenPoint, ScreenPoint];
  const d0 = Math.hypot(b0.x - a0.x, b0.y - a0.y);
  const d1 = Math.hypot(b1.x - a1.x, b1.y - a1.y);
  return {
    from: { x: (a0.x + b0.x) / 2, y: (a0.y + b0.y) / 2 },
    to: { x: (a1.x + b1.x) / 2, y: (a1.y + b1.y) / 2 },
    zoom: d0 > 0 && d1 > 0 ? d1 / d0 : 1,
    turn: screenAngle(a1, b1) - screenAngle(a0, b0),
  };
}
