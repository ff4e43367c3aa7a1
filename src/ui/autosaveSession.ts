import {
  Autosaver,
  MAX_SLOTS,
  newSlotId,
  type AutosaveStore,
  type SavedSlot,
  type SlotRecord,
} from '../document/autosave.ts';
import { chooseOpening, freshChoice, type OpeningChoice } from '../document/opening.ts';
import type { ChaosDocument } from '../document/schema.ts';
import type { DocumentStore } from '../document/store.ts';
import type { Messages } from './messages.ts';
import type { TabLocks } from './tabLocks.ts';

/** This tab's slot, kept across reloads (sessionStorage is per tab and survives a reload). */
const TAB_SLOT_KEY = 'chaos:tab-slot';
/** How long a reloaded tab waits for its own slot's lock, which the page before it may still hold. */
const RELOAD_CLAIM_MS = 1000;
/** Loads that bring a different document (not an edit of the open one): they start a slot of their own. */
const NEW_DOCUMENT_ORIGINS: readonly unknown[] = ['link', 'file'];

/** What one tab tells the others each time it saves. */
interface SavedNote {
  readonly slot: string;
  readonly lineage: string;
}

/** The parts of BroadcastChannel the session uses. */
export interface TabChannel {
  postMessage(message: SavedNote): void;
  onmessage: ((event: MessageEvent) => void) | null;
}

/** The parts of sessionStorage the session uses. */
export interface TabStorage {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

export interface RecentEntry {
  readonly slot: SavedSlot;
  /** the document this tab has open */
  readonly thisTab: boolean;
  /** another tab has it open */
  readonly otherTab: boolean;
}

export interface SessionDeps {
  readonly store: DocumentStore;
  readonly messages: Messages;
  readonly autosave: AutosaveStore;
  readonly locks: TabLocks;
  readonly channel?: TabChannel;
  readonly tabStorage?: TabStorage;
}

/** This tab wrote a slot before (it was reloaded, or came back through history). */
export function hasTabSlot(storage: TabStorage | undefined): boolean {
  return readTabSlot(storage) !== undefined;
}

function readTabSlot(storage: TabStorage | undefined): string | undefined {
  try {
    return storage?.getItem(TAB_SLOT_KEY) ?? undefined;
  } catch {
    return undefined; // storage disabled: the tab starts like a new one
  }
}

/** Decides, from what is saved and which tabs are open, what this tab opens; never rejects. */
export async function chooseAtStart(
  deps: Pick<SessionDeps, 'autosave' | 'locks' | 'tabStorage'>,
  opts: { linked?: ChaosDocument; reloaded: boolean },
): Promise<OpeningChoice> {
  try {
    const [slots, held] = await Promise.all([deps.autosave.list(), deps.locks.held()]);
    return chooseOpening({ ...opts, tabSlot: readTabSlot(deps.tabStorage), slots, held });
  } catch (error) {
    console.warn('autosave unavailable', error);
    return freshChoice(opts.linked ? 'link' : 'new', opts.linked);
  }
}

/**
 * Everything a tab saves: its slot (one per document it works on), every change written at once, a new slot
 * for a link or a file (the work before it stays in its own, listed under recent documents), a notice when
 * another tab changes a copy of the same document, and reopening a recent one.
 */
export class AutosaveSession {
  #slot: string | undefined;
  #lineage = '';
  /** the slot holds a saved document */
  #stored = false;
  /** a change made before the slot was chosen */
  #early: ChaosDocument | undefined;
  readonly #told = new Set<string>();
  readonly #pruned = new Set<string>();
  readonly #listeners = new Set<() => void>();
  readonly #autosaver: Autosaver;
  readonly #adopted: Promise<void>;
  #markAdopted!: () => void;

  constructor(readonly deps: SessionDeps) {
    this.#adopted = new Promise((resolve) => (this.#markAdopted = resolve));
    this.#autosaver = new Autosaver((record) => deps.autosave.save(record), {
      onSaved: (record) => this.#saved(record),
    });
    deps.store.subscribe(({ doc, cause, origin }) => {
      if (this.#slot === undefined) {
        if (origin !== 'autosave') this.#early = doc;
        return;
      }
      if (cause === 'load' && NEW_DOCUMENT_ORIGINS.includes(origin)) void this.#startNew(doc);
      else this.#save(doc);
    });
    if (deps.channel) deps.channel.onmessage = (event) => this.#heard(event.data as SavedNote);
  }

  /** This tab's slot; undefined until the start has chosen one. */
  get slot(): string | undefined {
    return this.#slot;
  }

  /**
   * Takes up the start's choice. `opened` is what the tab showed while it chose: a choice of another document
   * replaces it unless the user has already changed it, which then goes to a new slot instead.
   */
  async adopt(choice: OpeningChoice, opened: ChaosDocument): Promise<void> {
    const { store, messages, locks } = this.deps;
    let c = choice;
    if (c.doc && c.doc !== opened) {
      if (store.document === opened && !store.canUndo) store.load(c.doc, 'autosave');
      else c = freshChoice('new');
    }
    if (c.kind === 'reload' || c.kind === 'resume') {
      const claimed = await locks.claim(c.slot, c.kind === 'reload' ? RELOAD_CLAIM_MS : 0);
      // another tab took it meanwhile: work on a copy
      if (!claimed) c = { ...c, kind: 'copy', slot: newSlotId(), stored: false };
    }
    if (c.kind !== 'reload' && c.kind !== 'resume') await locks.claim(c.slot);
    this.#use(c.slot, c.lineage, c.stored);
    if (c.damaged)
      messages.show('error', 'The autosaved document could not be restored.', c.damaged.parsed.errors);
    if (c.kind === 'copy')
      messages.show('info', 'This document is open in another tab too; this tab keeps its own copy.');
    if (c.kind === 'link' && c.previous) this.#keptNotice();
    const early = this.#early;
    this.#early = undefined;
    if (early && early !== c.doc) this.#save(early);
    else if (c.kind === 'link') this.#save(store.document);
    this.#markAdopted();
  }

  /** Resolves when every change so far is stored (once the start has chosen a slot). */
  async flush(): Promise<void> {
    await this.#adopted;
    await this.#autosaver.flush();
  }

  /** Every saved document, the most recent first, with which tab has it open. */
  async recent(): Promise<RecentEntry[]> {
    const [slots, held] = await Promise.all([this.deps.autosave.list(), this.deps.locks.held()]);
    return slots.map((slot) => ({
      slot,
      thisTab: slot.id === this.#slot,
      otherTab: slot.id !== this.#slot && held.has(slot.id),
    }));
  }

  /** Called when another tab saved: the recent list may have changed. */
  onOthersSaved(listener: () => void): () => void {
    this.#listeners.add(listener);
    return () => this.#listeners.delete(listener);
  }

  /** Opens a saved document in this tab; this tab's own work stays in its slot. */
  async open(id: string): Promise<void> {
    const { store, messages, locks, autosave } = this.deps;
    if (id === this.#slot) return;
    await this.flush();
    const target = (await autosave.list()).find((s) => s.id === id);
    if (!target?.parsed.ok) {
      const problems = target && !target.parsed.ok ? target.parsed.errors : ['it is no longer saved'];
      messages.show('error', 'This document could not be opened.', problems);
      return;
    }
    const previous = this.#slot;
    if (await locks.claim(id)) this.#use(id, target.lineage, true);
    else {
      const copy = newSlotId();
      await locks.claim(copy);
      this.#use(copy, target.lineage, false);
      messages.show('info', 'This document is open in another tab; this tab works on a copy of it.');
    }
    if (previous !== undefined) locks.release(previous);
    store.load(target.parsed.doc, 'recent');
  }

  #use(slot: string, lineage: string, stored: boolean): void {
    this.#slot = slot;
    this.#lineage = lineage;
    this.#stored = stored;
    try {
      this.deps.tabStorage?.setItem(TAB_SLOT_KEY, slot);
    } catch {
      // storage disabled: a reload starts like a new tab, the work is still saved
    }
  }

  #save(doc: ChaosDocument): void {
    this.#autosaver.schedule(this.#slot!, this.#lineage, doc);
    this.#stored = true;
  }

  async #startNew(doc: ChaosDocument): Promise<void> {
    const hadWork = this.#stored;
    const previous = this.#slot!;
    const next = freshChoice('new');
    this.#use(next.slot, next.lineage, false);
    this.#save(doc);
    this.deps.locks.release(previous);
    await this.deps.locks.claim(next.slot);
    if (hadWork) this.#keptNotice();
  }

  #keptNotice(): void {
    this.deps.messages.show('notice', 'Your previous document is kept under Recent documents.', [
      'Open it again from the Recent button in the toolbar.',
    ]);
  }

  #saved(record: SlotRecord): void {
    this.deps.channel?.postMessage({ slot: record.id, lineage: record.lineage });
    if (!this.#pruned.has(record.id)) {
      this.#pruned.add(record.id);
      void this.#prune();
    }
  }

  /** Drops the oldest slots beyond the limit, never one a tab has open. */
  async #prune(): Promise<void> {
    try {
      const entries = await this.recent();
      const closed = entries.filter((e) => !e.thisTab && !e.otherTab);
      const excess = entries.length - MAX_SLOTS;
      if (excess <= 0) return;
      for (const entry of closed.slice(-excess)) await this.deps.autosave.remove(entry.slot.id);
    } catch (error) {
      console.warn('autosave: could not drop old documents', error);
    }
  }

  #heard(note: SavedNote): void {
    if (typeof note?.slot !== 'string' || typeof note.lineage !== 'string') return;
    for (const listener of this.#listeners) listener();
    if (note.lineage !== this.#lineage || note.slot === this.#slot || this.#told.has(note.slot)) return;
    this.#told.add(note.slot);
    this.deps.messages.show('notice', 'This document was changed in another tab.', [
      'Each tab keeps its own copy: open the other one from the Recent button in the toolbar.',
    ]);
  }
}
