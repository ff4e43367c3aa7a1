import { parseDocumentJson, serializeDocument, type ParseResult } from './document.ts';
import type { ChaosDocument } from './schema.ts';

/**
 * Autosave of open documents to IndexedDB, one slot per document a tab works on, so a reload, a crash or a
 * second tab loses nothing. The stored text is the document's JSON and goes through `parseDocument` on the
 * way back, like any file: a damaged or newer entry is reported, never trusted.
 */
const DB_NAME = 'chaos';
const DB_VERSION = 2;
const SLOTS = 'documents';
/** The single slot of the first versions, moved into `documents` on upgrade. */
const LEGACY_STORE = 'autosave';
const LEGACY_KEY = 'current';
/** Older slots beyond this many are dropped when a new one is made (never one a tab has open). */
export const MAX_SLOTS = 20;

/** One autosaved document. `lineage` is shared by the copies two tabs made of one document. */
export interface SlotRecord {
  readonly id: string;
  readonly lineage: string;
  /** Date.now() of the last write. */
  readonly savedAt: number;
  readonly text: string;
}

/** A slot as the recent-documents list and the start of a tab see it: parsed, never trusted. */
export interface SavedSlot {
  readonly id: string;
  readonly lineage: string;
  readonly savedAt: number;
  readonly parsed: ParseResult;
}

export interface AutosaveStore {
  /** Every slot, the most recently saved first. */
  list(): Promise<SavedSlot[]>;
  save(record: SlotRecord): Promise<void>;
  remove(id: string): Promise<void>;
}

export function newSlotId(): string {
  return crypto.randomUUID();
}

/** A stored slot; its document is parsed when first asked for (a start looks at one or two of them). */
export function readSlot(record: SlotRecord): SavedSlot {
  let parsed: ParseResult | undefined;
  const parse = (): ParseResult => {
    const result = parseDocumentJson(record.text);
    return result.ok ? result : { ok: false, errors: result.errors.map((m) => `autosave: ${m}`) };
  };
  return {
    id: record.id,
    lineage: record.lineage,
    savedAt: record.savedAt,
    get parsed() {
      return (parsed ??= parse());
    },
  };
}

export function slotRecord(id: string, lineage: string, doc: ChaosDocument): SlotRecord {
  return { id, lineage, savedAt: Date.now(), text: serializeDocument(doc) };
}

function isRecord(value: unknown): value is SlotRecord {
  const r = value as Partial<SlotRecord> | undefined;
  return (
    typeof r === 'object' &&
    r !== null &&
    typeof r.id === 'string' &&
    typeof r.lineage === 'string' &&
    typeof r.savedAt === 'number' &&
    typeof r.text === 'string'
  );
}

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB request failed'));
  });
}

function done(tx: IDBTransaction): Promise<void> {
  return new Promise<void>((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error ?? new Error('autosave failed'));
    tx.onabort = () => reject(tx.error ?? new Error('autosave aborted'));
  });
}

function openDatabase(name: string): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const open = indexedDB.open(name, DB_VERSION);
    open.onupgradeneeded = (event) => {
      const db = open.result;
      const slots = db.createObjectStore(SLOTS, { keyPath: 'id' });
      if (event.oldVersion < 1 || !db.objectStoreNames.contains(LEGACY_STORE)) return;
      const legacy = open.transaction!.objectStore(LEGACY_STORE);
      legacy.get(LEGACY_KEY).onsuccess = (got) => {
        const text = (got.target as IDBRequest<unknown>).result;
        if (typeof text === 'string') {
          const id = newSlotId();
          slots.put({ id, lineage: id, savedAt: Date.now(), text } satisfies SlotRecord);
        }
        db.deleteObjectStore(LEGACY_STORE);
      };
    };
    open.onsuccess = () => {
      const db = open.result;
      // a newer Chaos in another tab upgrading the database: let it, this tab's next write reopens
      db.onversionchange = () => db.close();
      resolve(db);
    };
    open.onerror = () => reject(open.error ?? new Error('could not open IndexedDB'));
    open.onblocked = () => reject(new Error('IndexedDB is blocked by another tab'));
  });
}

export function autosaveStore(dbName = DB_NAME): AutosaveStore {
  let db: Promise<IDBDatabase> | undefined;
  const database = async () => {
    const open = (db ??= openDatabase(dbName));
    try {
      return await open;
    } catch (error) {
      db = undefined; // the next call tries again
      throw error;
    }
  };
  const transaction = async (mode: IDBTransactionMode) => {
    const handle = await database();
    try {
      return handle.transaction(SLOTS, mode, { durability: 'relaxed' });
    } catch {
      db = undefined; // closed by a version change
      return (await database()).transaction(SLOTS, mode, { durability: 'relaxed' });
    }
  };
  return {
    async list() {
      const all = await request((await transaction('readonly')).objectStore(SLOTS).getAll());
      return all
        .filter(isRecord)
        .map(readSlot)
        .sort((a, b) => b.savedAt - a.savedAt);
    },
    async save(record) {
      const tx = await transaction('readwrite');
      tx.objectStore(SLOTS).put(record);
      // commit now rather than at the end of the task: the sooner it is on disk, the less a crash can take
      tx.commit();
      await done(tx);
    },
    async remove(id) {
      const tx = await transaction('readwrite');
      tx.objectStore(SLOTS).delete(id);
      tx.commit();
      await done(tx);
    },
  };
}

/** Of the main thread's time during a long drag, at most about this share goes to writing a large document. */
const SERIALIZE_SHARE = 0.2;

/**
 * Writes each change at once, so a crash a moment after an edit finds it on disk: a write starts as soon
 * as the one before it is stored, with the newest document of each slot (a drag writes as fast as the disk
 * allows, never a queue of stale frames). Writes never overlap. A document slow to serialize (thousands of
 * keyframes) waits a little between writes, so a drag still gets most of the main thread.
 */
export class Autosaver {
  readonly #pending = new Map<string, () => SlotRecord>();
  #writing: Promise<void> | undefined;
  readonly #save: (record: SlotRecord) => Promise<void>;
  readonly #onError: (error: unknown) => void;
  readonly #onSaved: (record: SlotRecord) => void;

  constructor(
    save: (record: SlotRecord) => Promise<void>,
    opts: { onError?: (error: unknown) => void; onSaved?: (record: SlotRecord) => void } = {},
  ) {
    this.#save = save;
    this.#onError = opts.onError ?? ((error) => console.error('autosave failed', error));
    this.#onSaved = opts.onSaved ?? (() => undefined);
  }

  /** Saves `doc` into slot `id` (lineage `lineage`) as soon as the write before it is done. */
  schedule(id: string, lineage: string, doc: ChaosDocument): void {
    this.#pending.set(id, () => slotRecord(id, lineage, doc));
    this.#writing ??= this.#drain();
  }

  /** Resolves when every document scheduled so far is stored. */
  async flush(): Promise<void> {
    while (this.#writing) await this.#writing;
  }

  async #drain(): Promise<void> {
    // settle the caller's assignment of #writing first, whatever the save below does
    await Promise.resolve();
    try {
      for (;;) {
        const next = this.#pending.entries().next();
        if (next.done) return;
        const [id, make] = next.value;
        this.#pending.delete(id);
        const started = performance.now();
        const record = make();
        const spent = performance.now() - started;
        try {
          await this.#save(record);
          this.#onSaved(record);
        } catch (error) {
          this.#onError(error);
        }
        const pause = spent / SERIALIZE_SHARE - spent;
        if (pause >= 1 && this.#pending.size) await new Promise((resolve) => setTimeout(resolve, pause));
      }
    } finally {
      this.#writing = undefined;
    }
  }
}
