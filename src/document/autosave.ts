import { parseDocumentJson, serializeDocument, type ParseResult } from './document.ts';
import type { ChaosDocument } from './schema.ts';

/**
 * Autosave of the open document to IndexedDB, so a reload or a crash loses nothing. The stored text is the
 * document's JSON and goes through `parseDocument` on the way back, like any file: a damaged or newer entry is
 * reported, never trusted.
 */
const DB_NAME = 'chaos';
const STORE = 'autosave';
const KEY = 'current';

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB request failed'));
  });
}

function openDatabase(name: string): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const open = indexedDB.open(name, 1);
    open.onupgradeneeded = () => open.result.createObjectStore(STORE);
    open.onsuccess = () => resolve(open.result);
    open.onerror = () => reject(open.error ?? new Error('could not open IndexedDB'));
    open.onblocked = () => reject(new Error('IndexedDB is blocked by another tab'));
  });
}

export interface AutosaveSlot {
  /** The saved document, parsed; undefined when nothing was saved. */
  load(): Promise<ParseResult | undefined>;
  save(doc: ChaosDocument): Promise<void>;
}

export function autosaveSlot(dbName = DB_NAME): AutosaveSlot {
  let db: Promise<IDBDatabase> | undefined;
  const database = () => (db ??= openDatabase(dbName));
  return {
    async load() {
      const text = await request((await database()).transaction(STORE).objectStore(STORE).get(KEY));
      if (text === undefined) return undefined;
      if (typeof text !== 'string')
        return { ok: false, errors: ['autosave: the saved entry is not a document'] };
      const parsed = parseDocumentJson(text);
      return parsed.ok ? parsed : { ok: false, errors: parsed.errors.map((m) => `autosave: ${m}`) };
    },
    async save(doc) {
      const tx = (await database()).transaction(STORE, 'readwrite');
      tx.objectStore(STORE).put(serializeDocument(doc), KEY);
      await new Promise<void>((resolve, reject) => {
        tx.oncomplete = () => resolve();
        tx.onerror = () => reject(tx.error ?? new Error('autosave failed'));
        tx.onabort = () => reject(tx.error ?? new Error('autosave aborted'));
      });
    },
  };
}

/**
 * Saves shortly after each change (a drag writes once, not per frame) and at once when asked, e.g. when the
 * page is hidden. Writes never overlap; the newest document always wins.
 */
export class Autosaver {
  #timer: ReturnType<typeof setTimeout> | undefined;
  #next: ChaosDocument | undefined;
  #writing: Promise<void> = Promise.resolve();
  #onError: (error: unknown) => void;

  constructor(
    readonly slot: AutosaveSlot,
    readonly delayMs = 300,
    onError: (error: unknown) => void = (error) => console.error('autosave failed', error),
  ) {
    this.#onError = onError;
  }

  schedule(doc: ChaosDocument): void {
    this.#next = doc;
    clearTimeout(this.#timer);
    this.#timer = setTimeout(() => void this.flush(), this.delayMs);
  }

  /** Writes the pending document (if any); resolves when every write so far is stored. */
  flush(): Promise<void> {
    clearTimeout(this.#timer);
    this.#timer = undefined;
    const doc = this.#next;
    this.#next = undefined;
    if (doc) {
      this.#writing = this.#writing.then(() => this.slot.save(doc)).catch(this.#onError);
    }
    return this.#writing;
  }
}
