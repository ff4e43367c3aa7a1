import type { DocumentStore } from '../document/store.ts';

export interface ShortcutActions {
  save(): void;
  open(): void;
}

/** Fields where the browser's own undo and typing keys must win. */
export function isTextEntry(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  if (target.isContentEditable || target instanceof HTMLTextAreaElement) return true;
  return (
    target instanceof HTMLInputElement &&
    !['range', 'checkbox', 'radio', 'button', 'color', 'file'].includes(target.type)
  );
}

/** Ctrl/Cmd+Z undo, Ctrl/Cmd+Shift+Z (or Ctrl+Y) redo, Ctrl/Cmd+S save, Ctrl/Cmd+O open. */
export function installShortcuts(store: DocumentStore, actions: ShortcutActions): () => void {
  const onKey = (event: KeyboardEvent) => {
    if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
    const key = event.key.toLowerCase();
    if (key === 'z' || key === 'y') {
      if (isTextEntry(event.target)) return;
      event.preventDefault();
      if (key === 'y' || event.shiftKey) store.redo();
      else store.undo();
    } else if (key === 's') {
      event.preventDefault();
      actions.save();
    } else if (key === 'o') {
      event.preventDefault();
      actions.open();
    }
  };
  window.addEventListener('keydown', onKey);
  return () => window.removeEventListener('keydown', onKey);
}
