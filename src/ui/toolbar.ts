import type { DocumentStore } from '../document/store.ts';
import { el } from './dom.ts';

export interface ToolbarActions {
  copyLink(): void;
  save(): void;
  open(): void;
  togglePanel(): void;
}

/** Undo/redo, copy link, save/open, and the panel toggle; undo/redo enable themselves from the store. */
export function toolbar(store: DocumentStore, actions: ToolbarActions): HTMLElement {
  const button = (name: string, text: string, title: string, onClick: () => void) => {
    const b = el('button', { type: 'button', 'data-action': name, title, 'aria-label': title, text });
    b.addEventListener('click', onClick);
    return b;
  };
  const undo = button('undo', '↶', 'Undo (Ctrl+Z)', () => store.undo());
  const redo = button('redo', '↷', 'Redo (Ctrl+Shift+Z)', () => store.redo());
  const bar = el('nav', { class: 'toolbar', 'aria-label': 'Document' }, [
    undo,
    redo,
    button('copy-link', 'Copy link', 'Copy a link that opens this document', actions.copyLink),
    button('save', 'Save', 'Save as .chaos.json (Ctrl+S)', actions.save),
    button('open', 'Open', 'Open a .chaos.json file (Ctrl+O), or drop one on the page', actions.open),
    button('panel', '☰', 'Show or hide the panel', actions.togglePanel),
  ]);
  const refresh = () => {
    undo.disabled = !store.canUndo;
    redo.disabled = !store.canRedo;
  };
  store.subscribe(refresh);
  refresh();
  return bar;
}
