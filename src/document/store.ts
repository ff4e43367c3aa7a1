import type { ChaosDocument } from './schema.ts';
import type { Command } from './commands.ts';

/**
 * How a change enters history (tldraw's and Excalidraw's three modes): `record` makes an undo step,
 * `coalesce` merges into the previous step when it carries the same key (a slider drag, a pan gesture),
 * `ignore` replaces the document without touching history (loading a URL or a file).
 */
export type HistoryMode = 'record' | 'coalesce' | 'ignore';

export interface ChangeOptions {
  readonly history?: HistoryMode;
  /** Steps with the same key coalesce (one drag = one step). */
  readonly coalesceKey?: string;
  /** Who sent the change; observers can skip their own echo (the paper's observer feedback, §7.2). */
  readonly origin?: unknown;
}

export interface StoreChange {
  readonly doc: ChaosDocument;
  readonly previous: ChaosDocument;
  readonly origin: unknown;
  readonly cause: 'command' | 'undo' | 'redo' | 'load';
  readonly label: string;
}

export type Observer = (change: StoreChange) => void;

interface Step {
  readonly before: ChaosDocument;
  after: ChaosDocument;
  readonly label: string;
  readonly coalesceKey: string | undefined;
}

/**
 * Holds the open document. Nothing else writes it: commands are pure functions of the document, observers
 * are told after each change. A change sent while observers run is queued, so an observer that answers a
 * notification with a command cannot recurse into a feedback loop.
 */
export class DocumentStore {
  #doc: ChaosDocument;
  readonly #observers = new Set<Observer>();
  readonly #undo: Step[] = [];
  readonly #redo: Step[] = [];
  readonly #queue: (() => void)[] = [];
  #notifying = false;
  readonly limit: number;

  constructor(doc: ChaosDocument, opts: { historyLimit?: number } = {}) {
    this.#doc = doc;
    this.limit = opts.historyLimit ?? 200;
  }

  get document(): ChaosDocument {
    return this.#doc;
  }
  get canUndo(): boolean {
    return this.#undo.length > 0;
  }
  get canRedo(): boolean {
    return this.#redo.length > 0;
  }

  subscribe(observer: Observer): () => void {
    this.#observers.add(observer);
    return () => this.#observers.delete(observer);
  }

  dispatch(command: Command, opts: ChangeOptions = {}): void {
    this.#run(() => {
      const previous = this.#doc;
      const next = command.apply(previous);
      if (next === previous) return;
      const mode = opts.history ?? 'record';
      if (mode !== 'ignore') {
        const last = this.#undo[this.#undo.length - 1];
        if (
          mode === 'coalesce' &&
          last &&
          opts.coalesceKey !== undefined &&
          last.coalesceKey === opts.coalesceKey &&
          this.#redo.length === 0
        ) {
          last.after = next;
        } else {
          this.#undo.push({
            before: previous,
            after: next,
            label: command.label,
            coalesceKey: mode === 'coalesce' ? opts.coalesceKey : undefined,
          });
          if (this.#undo.length > this.limit) this.#undo.shift();
        }
        this.#redo.length = 0;
      }
      this.#set(next, previous, opts.origin, mode === 'ignore' ? 'load' : 'command', command.label);
    });
  }

  /** Replaces the document (a URL, a file, a script) without making an undo step of it. */
  load(doc: ChaosDocument, origin?: unknown): void {
    this.#run(() => {
      const previous = this.#doc;
      this.#undo.length = 0;
      this.#redo.length = 0;
      this.#set(doc, previous, origin, 'load', 'load');
    });
  }

  /** Ends coalescing: the next coalesced change starts a new step even with the same key. */
  seal(): void {
    const last = this.#undo[this.#undo.length - 1];
    if (last && last.coalesceKey !== undefined)
      this.#undo[this.#undo.length - 1] = { ...last, coalesceKey: undefined };
  }

  undo(): void {
    this.#run(() => {
      const step = this.#undo.pop();
      if (!step) return;
      this.#redo.push(step);
      this.#set(step.before, this.#doc, undefined, 'undo', step.label);
    });
  }

  redo(): void {
    this.#run(() => {
      const step = this.#redo.pop();
      if (!step) return;
      this.#undo.push(step);
      this.#set(step.after, this.#doc, undefined, 'redo', step.label);
    });
  }

  #set(
    doc: ChaosDocument,
    previous: ChaosDocument,
    origin: unknown,
    cause: StoreChange['cause'],
    label: string,
  ): void {
    this.#doc = doc;
    const change: StoreChange = { doc, previous, origin, cause, label };
    this.#notifying = true;
    try {
      for (const observer of [...this.#observers]) {
        try {
          observer(change);
        } catch (error) {
          console.error('observer failed', error);
        }
      }
    } finally {
      this.#notifying = false;
    }
  }

  #run(task: () => void): void {
    if (this.#notifying) {
      this.#queue.push(task);
      return;
    }
    task();
    while (this.#queue.length && !this.#notifying) this.#queue.shift()!();
  }
}
