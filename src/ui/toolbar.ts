import type { DocumentStore } from '../document/store.ts';
import { el } from './dom.ts';

export interface ToolbarActions {
  copyLink(): void;
  save(): void;
  open(): void;
  togglePanel(): void;
  toggleTimeline(): void;
}

/** Stroke paths of the toolbar's icons (24 × 24, drawn in the text color). */
const ICONS: Readonly<Record<string, string>> = {
  undo: 'M9 14 4 9l5-5M4 9h10a6 6 0 0 1 0 12h-3',
  redo: 'm15 14 5-5-5-5M20 9H10a6 6 0 0 0 0 12h3',
  'copy-link':
    'M10 14a4 4 0 0 0 5.7 0l3-3a4 4 0 0 0-5.7-5.7l-1 1M14 10a4 4 0 0 0-5.7 0l-3 3a4 4 0 0 0 5.7 5.7l1-1',
  save: 'M12 4v11m-5-5 5 5 5-5M5 20h14',
  open: 'M3 7a2 2 0 0 1 2-2h4l2 2h8a2 2 0 0 1 2 2v8a2 2 0 0 1-2 2H5a2 2 0 0 1-2-2z',
  timeline: 'M3 12h18M7 8l3 4-3 4-3-4zM17 8l3 4-3 4-3-4z',
  panel: 'M4 6h9m4 0h3M4 12h3m4 0h9M4 18h11m4 0h1M15 4v4M9 10v4M17 16v4',
  recent: 'M12 7v5l3 2M4 12a8 8 0 1 0 2.3-5.6M4 4v4h4',
};

/** A toolbar icon by name (`ICONS`), for the toolbar's buttons and those other modules add to it. */
export function icon(name: string): SVGSVGElement {
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('viewBox', '0 0 24 24');
  svg.setAttribute('aria-hidden', 'true');
  svg.classList.add('icon');
  const path = document.createElementNS('http://www.w3.org/2000/svg', 'path');
  path.setAttribute('d', ICONS[name]!);
  svg.append(path);
  return svg;
}

/**
 * One row of icon buttons, each named for assistive technology (and in its tooltip): undo/redo (enabled
 * from the store), copy link, save, open, the timeline and the panel.
 */
export function toolbar(store: DocumentStore, actions: ToolbarActions): HTMLElement {
  const button = (name: string, title: string, onClick: () => void) => {
    const b = el('button', { type: 'button', 'data-action': name, title, 'aria-label': title });
    b.append(icon(name));
    b.addEventListener('click', onClick);
    return b;
  };
  const undo = button('undo', 'Undo (Ctrl+Z)', () => store.undo());
  const redo = button('redo', 'Redo (Ctrl+Shift+Z)', () => store.redo());
  const bar = el('nav', { class: 'toolbar', 'aria-label': 'Document' }, [
    undo,
    redo,
    button('copy-link', 'Copy a link that opens this document', actions.copyLink),
    button('save', 'Save as .chaos.json (Ctrl+S)', actions.save),
    button('open', 'Open a .chaos.json file (Ctrl+O), or drop one on the page', actions.open),
    button('timeline', 'Show or hide the keyframes', actions.toggleTimeline),
    button('panel', 'Show or hide the parameters', actions.togglePanel),
  ]);
  const refresh = () => {
    undo.disabled = !store.canUndo;
    redo.disabled = !store.canRedo;
  };
  store.subscribe(refresh);
  refresh();
  return bar;
}
