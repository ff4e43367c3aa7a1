import type { DocumentStore } from '../document/store.ts';

/**
 * Which keyframe the app shows and edits. It is view state, not document state: selecting is not an undo
 * step and does not change the share link. It follows the document when keyframes are removed.
 */
export class KeyframeSelection {
  #index = 0;
  readonly #listeners = new Set<(index: number) => void>();

  constructor(readonly store: DocumentStore) {
    store.subscribe(({ doc }) => {
      if (this.#index >= doc.keyframes.length) this.set(doc.keyframes.length - 1);
    });
  }

  get index(): number {
    return Math.min(this.#index, this.store.document.keyframes.length - 1);
  }

  set(index: number): void {
    const clamped = Math.max(0, Math.min(Math.round(index), this.store.document.keyframes.length - 1));
    if (clamped === this.#index) return;
    this.#index = clamped;
    for (const listener of [...this.#listeners]) listener(clamped);
  }

  subscribe(listener: (index: number) => void): () => void {
    this.#listeners.add(listener);
    return () => this.#listeners.delete(listener);
  }
}
