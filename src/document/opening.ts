import { newSlotId, type SavedSlot } from './autosave.ts';
import { serializeDocument } from './document.ts';
import type { ChaosDocument } from './schema.ts';

/** What a tab knows when it starts: the link it was opened with, its own slot from before a reload, the slots. */
export interface OpeningInput {
  /** The document of a link that opened (a bad link counts as none). */
  readonly linked?: ChaosDocument;
  /** The slot this tab wrote before it was reloaded. */
  readonly tabSlot?: string;
  /** The page was reloaded (or came back through history): a link in it is this tab's own address. */
  readonly reloaded: boolean;
  /** Every slot, the most recently saved first. */
  readonly slots: readonly SavedSlot[];
  /** Slots another tab has open. */
  readonly held: ReadonlySet<string>;
}

/**
 * Which document a tab opens and which slot it writes. `reload`: this tab's own slot again; `resume`: the most
 * recent document, no other tab on it; `copy`: the most recent document while another tab works on it, in
 * a slot of its own (same lineage, so each tab is told of the other's changes); `link`: a link's document in
 * a new slot, the previous work left in its own; `new`: nothing saved yet.
 */
export interface OpeningChoice {
  readonly kind: 'reload' | 'resume' | 'copy' | 'link' | 'new';
  /** undefined: the default document */
  readonly doc?: ChaosDocument;
  readonly slot: string;
  readonly lineage: string;
  /** the slot already holds this document (nothing to write until an edit) */
  readonly stored: boolean;
  /** `link`: the most recent other work, kept in its slot */
  readonly previous?: SavedSlot;
  /** the most recent slot could not be read: its problems */
  readonly damaged?: SavedSlot & { readonly parsed: { ok: false; errors: string[] } };
}

const docOf = (slot: SavedSlot | undefined) => (slot?.parsed.ok ? slot.parsed.doc : undefined);

export function freshChoice(kind: 'new' | 'link', doc?: ChaosDocument): OpeningChoice {
  const slot = newSlotId();
  return { kind, doc, slot, lineage: slot, stored: false };
}

export function chooseOpening(input: OpeningInput): OpeningChoice {
  const first = input.slots[0];
  const damaged = first && !first.parsed.ok ? { ...first, parsed: first.parsed } : undefined;
  const own = input.slots.find((s) => s.id === input.tabSlot && s.parsed.ok);
  const ownDoc = docOf(own);
  const reload = (doc: ChaosDocument): OpeningChoice => ({
    kind: 'reload',
    doc,
    slot: own!.id,
    lineage: own!.lineage,
    stored: true,
  });
  if (input.linked) {
    // a reload carries the tab's own address, which can trail its last edit by a moment: the slot wins
    if (ownDoc && serializeDocument(ownDoc) === serializeDocument(input.linked)) return reload(input.linked);
    if (ownDoc && input.reloaded) return reload(ownDoc);
    const previous = input.slots.find((s) => s.parsed.ok);
    return { ...freshChoice('link', input.linked), previous };
  }
  if (ownDoc) return reload(ownDoc);
  const recent = input.slots.find((s) => s.parsed.ok);
  const recentDoc = docOf(recent);
  if (!recent || !recentDoc) return { ...freshChoice('new'), damaged };
  if (input.held.has(recent.id))
    return {
      kind: 'copy',
      doc: recentDoc,
      slot: newSlotId(),
      lineage: recent.lineage,
      stored: false,
      damaged,
    };
  return { kind: 'resume', doc: recentDoc, slot: recent.id, lineage: recent.lineage, stored: true, damaged };
}
