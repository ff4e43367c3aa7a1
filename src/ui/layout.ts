import type { DocumentStore } from '../document/store.ts';
import { el } from './dom.ts';
import { measureFraming, sameFraming, type Framing } from './framing.ts';

/**
 * The app's layout state, kept on the root element where the stylesheet reads it: how far the parameter
 * panel is open (`data-panel`: a peek bar, half or full height; on wide screens peek means hidden) and
 * whether the timeline is open (`data-timeline`). The stylesheet places everything from these and the
 * window's size; this module measures the free area the result leaves for framing the view.
 */
export type PanelState = 'peek' | 'half' | 'full';
const PANEL_STATES: readonly PanelState[] = ['peek', 'half', 'full'];
const STORAGE_KEY = 'chaos:panel';

export class Layout {
  readonly probe: HTMLElement;
  #framing: Framing;
  readonly #listeners = new Set<(framing: Framing) => void>();
  /** the user's own choice for the timeline; until there is one it opens with a second keyframe */
  #timelineChoice: boolean | undefined;

  #keyframes = 1;

  constructor(
    readonly root: HTMLElement,
    readonly view: HTMLElement,
  ) {
    this.probe = el('div', { class: 'free-area', 'aria-hidden': 'true' });
    root.append(this.probe);
    root.dataset.panel = this.#savedPanel() ?? (this.compact ? 'peek' : 'half');
    this.#showTimeline();
    this.#framing = measureFraming(view, this.probe);
    const update = () => this.#update();
    new ResizeObserver(update).observe(this.probe);
    new MutationObserver(update).observe(root, { attributeFilter: ['data-panel', 'data-timeline'] });
    window.addEventListener('resize', update);
  }

  /** Phone-sized: the panel is a sheet (the stylesheet decides, by the window's size and pointer). */
  get compact(): boolean {
    return getComputedStyle(this.root).getPropertyValue('--layout').trim() === 'compact';
  }

  get framing(): Framing {
    return this.#framing;
  }

  /** The timeline opens by itself once the document has a second keyframe. */
  follow(store: DocumentStore): void {
    const count = () => {
      this.#keyframes = store.document.keyframes.length;
      this.#showTimeline();
    };
    store.subscribe(count);
    count();
  }

  onFraming(listener: (framing: Framing) => void): void {
    this.#listeners.add(listener);
  }

  get panel(): PanelState {
    return (this.root.dataset.panel as PanelState | undefined) ?? 'half';
  }

  setPanel(state: PanelState): void {
    this.root.dataset.panel = state;
    try {
      localStorage.setItem(`${STORAGE_KEY}:${this.#kind()}`, state);
    } catch {
      // storage disabled: the state holds for this visit
    }
  }

  /** The panel button and a tap on the handle: a closed panel opens to half height, an open one closes. */
  togglePanel(): void {
    this.setPanel(this.panel === 'peek' ? 'half' : 'peek');
  }

  get timelineOpen(): boolean {
    return this.root.dataset.timeline === 'open';
  }

  toggleTimeline(): void {
    this.#timelineChoice = !this.timelineOpen;
    this.#showTimeline();
  }

  #showTimeline(): void {
    const open = this.#timelineChoice ?? this.#keyframes > 1;
    const next = open ? 'open' : 'closed';
    if (this.root.dataset.timeline !== next) this.root.dataset.timeline = next;
  }

  #kind(): string {
    return this.compact ? 'compact' : 'wide';
  }

  #savedPanel(): PanelState | undefined {
    try {
      const saved = localStorage.getItem(`${STORAGE_KEY}:${this.#kind()}`);
      return PANEL_STATES.find((s) => s === saved);
    } catch {
      return undefined;
    }
  }

  /** Tells assistive technology whether the buttons that open the panel and the timeline have them open. */
  reflect(): void {
    const open = { panel: this.panel !== 'peek', sheet: this.panel !== 'peek', timeline: this.timelineOpen };
    for (const [action, expanded] of Object.entries(open))
      for (const button of this.root.querySelectorAll(`[data-action="${action}"]`))
        button.setAttribute('aria-expanded', String(expanded));
  }

  #update(): void {
    this.reflect();
    const next = measureFraming(this.view, this.probe);
    if (sameFraming(next, this.#framing)) return;
    this.#framing = next;
    for (const listener of this.#listeners) listener(next);
  }
}

/** How far a drag on the sheet's handle moves it before it counts as a drag rather than a tap. */
const DRAG_SLOP = 6;

/**
 * The sheet's handle: a tap opens or closes the sheet; a drag (up or down for a bottom sheet, sideways for a
 * side sheet) follows the finger and settles on the nearest of peek, half and full.
 */
export function attachSheetHandle(layout: Layout, handle: HTMLElement, sheet: HTMLElement): void {
  let start: { x: number; y: number; size: number; side: boolean; id: number } | undefined;
  let dragged = false;
  handle.addEventListener('click', () => {
    if (!dragged) layout.togglePanel();
    dragged = false;
  });
  handle.addEventListener('pointerdown', (e) => {
    if (!layout.compact) return;
    const rect = sheet.getBoundingClientRect();
    const side = getComputedStyle(layout.root).getPropertyValue('--sheet').trim() === 'side';
    start = { x: e.clientX, y: e.clientY, size: side ? rect.width : rect.height, side, id: e.pointerId };
    dragged = false;
    try {
      handle.setPointerCapture(e.pointerId);
    } catch {
      // a synthetic pointer: follow it without capture
    }
  });
  handle.addEventListener('pointermove', (e) => {
    if (!start || e.pointerId !== start.id) return;
    const delta = start.side ? start.x - e.clientX : start.y - e.clientY;
    if (!dragged && Math.abs(delta) < DRAG_SLOP) return;
    dragged = true;
    layout.root.dataset.sheetDrag = 'true';
    sheet.style.setProperty('--sheet-size', `${Math.max(0, start.size + delta)}px`);
  });
  const end = (e: PointerEvent) => {
    if (!start || e.pointerId !== start.id) return;
    const { side } = start;
    start = undefined;
    delete layout.root.dataset.sheetDrag;
    if (!dragged) return;
    const size = parseFloat(sheet.style.getPropertyValue('--sheet-size')) || 0;
    sheet.style.removeProperty('--sheet-size');
    const whole = side ? window.innerWidth : window.innerHeight;
    layout.setPanel(size < whole * 0.25 ? 'peek' : size < whole * 0.72 ? 'half' : 'full');
    // the click that follows a drag is not a tap
    setTimeout(() => (dragged = false), 0);
  };
  handle.addEventListener('pointerup', end);
  handle.addEventListener('pointercancel', end);
}
