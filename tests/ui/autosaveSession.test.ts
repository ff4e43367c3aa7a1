import { describe, expect, it } from 'vitest';
import {
  MAX_SLOTS,
  readSlot,
  slotRecord,
  type AutosaveStore,
  type SlotRecord,
} from '../../src/document/autosave.ts';
import { setParam } from '../../src/document/commands.ts';
import { defaultDocument } from '../../src/document/document.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';
import { DocumentStore } from '../../src/document/store.ts';
import {
  AutosaveSession,
  chooseAtStart,
  type TabChannel,
  type TabStorage,
} from '../../src/ui/autosaveSession.ts';
import type { Messages } from '../../src/ui/messages.ts';
import type { TabLocks } from '../../src/ui/tabLocks.ts';

function withIterations(n: number): ChaosDocument {
  const doc = defaultDocument();
  const first = doc.keyframes[0]!;
  return { ...doc, keyframes: [{ ...first, fractal: { ...first.fractal, iterations: n } }] };
}

/** One browser profile: its IndexedDB, its locks and its broadcast channel, shared by the tabs. */
function profile() {
  const records = new Map<string, SlotRecord>();
  let tick = 0;
  const disk: AutosaveStore = {
    async list() {
      return [...records.values()].map(readSlot).sort((a, b) => b.savedAt - a.savedAt);
    },
    async save(record) {
      records.set(record.id, { ...record, savedAt: ++tick });
    },
    async remove(id) {
      records.delete(id);
    },
  };
  const owners = new Map<string, object>();
  const channels = new Set<TabChannel>();
  const iterationsIn = (id: string) =>
    JSON.parse(records.get(id)!.text).keyframes[0].fractal.iterations as number;

  /** A tab of this profile, started the way the app starts one. */
  async function tab(opts: { linked?: ChaosDocument; storage?: Map<string, string> } = {}) {
    const me = {};
    const locks: TabLocks = {
      async held() {
        return new Set(owners.keys());
      },
      async claim(slot) {
        const owner = owners.get(slot);
        if (owner && owner !== me) return false;
        owners.set(slot, me);
        return true;
      },
      release(slot) {
        if (owners.get(slot) === me) owners.delete(slot);
      },
    };
    const channel: TabChannel = {
      postMessage(message) {
        for (const other of channels)
          if (other !== channel) other.onmessage?.({ data: structuredClone(message) } as MessageEvent);
      },
      onmessage: null,
    };
    channels.add(channel);
    const kept = opts.storage ?? new Map<string, string>();
    const tabStorage: TabStorage = {
      getItem: (k) => kept.get(k) ?? null,
      setItem: (k, v) => void kept.set(k, v),
    };
    const shown: { kind: string; title: string }[] = [];
    const messages = {
      show: (kind: string, title: string) => shown.push({ kind, title }),
    } as unknown as Messages;
    const choice = await chooseAtStart(
      { autosave: disk, locks, tabStorage },
      { linked: opts.linked, reloaded: false },
    );
    const opened = choice.doc ?? defaultDocument();
    const store = new DocumentStore(opened);
    const session = new AutosaveSession({ store, messages, autosave: disk, locks, tabStorage, channel });
    await session.adopt(choice, opened);
    const edit = async (n: number) => {
      store.dispatch(setParam(0, 'fractal', 'iterations', n));
      await session.flush();
    };
    const close = () => {
      channels.delete(channel);
      for (const [slot, owner] of owners) if (owner === me) owners.delete(slot);
    };
    return { store, session, shown, edit, close, kept };
  }
  return { records, disk, tab, iterationsIn, owners };
}

const titles = (shown: { kind: string; title: string }[], kind: string) =>
  shown.filter((m) => m.kind === kind).map((m) => m.title);

describe('autosave across tabs', () => {
  it("keeps each tab's edits of one document in its own slot, and tells each tab of the other", async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(111);
    const b = await p.tab();
    expect(b.store.document.keyframes[0]!.fractal.iterations).toBe(111);
    expect(b.session.slot).not.toBe(a.session.slot);
    expect(titles(b.shown, 'info')).toEqual([
      'This document is open in another tab too; this tab keeps its own copy.',
    ]);

    await b.edit(222);
    await a.edit(333);
    await b.edit(224); // told once per other tab, not at every save
    expect(p.iterationsIn(a.session.slot!)).toBe(333);
    expect(p.iterationsIn(b.session.slot!)).toBe(224);
    expect(titles(a.shown, 'notice')).toEqual(['This document was changed in another tab.']);
    expect(titles(b.shown, 'notice')).toEqual(['This document was changed in another tab.']);
  });

  it('is not told of a tab working on another document', async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(5);
    const b = await p.tab({ linked: withIterations(6) });
    await b.edit(7);
    await a.edit(8);
    expect(titles(a.shown, 'notice')).toEqual([]);
    expect(titles(b.shown, 'notice')).toEqual(['Your previous document is kept under Recent documents.']);
  });

  it('a link opened in the tab starts a new slot; the work before it stays where it was', async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(123);
    const before = a.session.slot!;
    a.store.load(withIterations(40), 'link');
    await a.session.flush();
    await a.edit(41);
    expect(a.session.slot).not.toBe(before);
    expect(p.iterationsIn(before)).toBe(123);
    expect(p.iterationsIn(a.session.slot!)).toBe(41);
    expect(titles(a.shown, 'notice')).toEqual(['Your previous document is kept under Recent documents.']);
  });

  it('a reloaded tab goes back to its own slot, not the most recent one', async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(10);
    const b = await p.tab({ linked: withIterations(20) });
    await b.edit(21);
    const slot = a.session.slot;
    a.close();
    const again = await p.tab({ storage: a.kept });
    expect(again.session.slot).toBe(slot);
    expect(again.store.document.keyframes[0]!.fractal.iterations).toBe(10);
  });

  it('reopens a recent document, as a copy when another tab has it open', async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(1);
    const b = await p.tab({ linked: withIterations(2) });
    await b.edit(3);
    const aSlot = a.session.slot!;
    const entries = await b.session.recent();
    expect(entries.map((e) => [e.thisTab, e.otherTab])).toEqual([
      [true, false],
      [false, true],
    ]);
    await b.session.open(aSlot);
    expect(b.store.document.keyframes[0]!.fractal.iterations).toBe(1);
    expect(b.session.slot).not.toBe(aSlot);
    expect(titles(b.shown, 'info')).toEqual([
      'This document is open in another tab; this tab works on a copy of it.',
    ]);

    a.close();
    const bLink = (await b.session.recent()).find((e) => !e.thisTab && e.slot.id !== aSlot)!;
    await b.session.open(aSlot); // now free: taken over, not copied
    expect(b.session.slot).toBe(aSlot);
    await b.edit(4);
    expect(p.iterationsIn(aSlot)).toBe(4);
    expect(p.iterationsIn(bLink.slot.id)).toBe(3);
  });

  it('an edit made before the saved document arrived is not written over it', async () => {
    const p = profile();
    const a = await p.tab();
    await a.edit(50);
    a.close();
    const store = new DocumentStore(defaultDocument());
    const shown: string[] = [];
    const locks: TabLocks = {
      held: async () => new Set(),
      claim: async () => true,
      release: () => undefined,
    };
    const session = new AutosaveSession({
      store,
      messages: { show: (_k: string, t: string) => shown.push(t) } as unknown as Messages,
      autosave: p.disk,
      locks,
    });
    store.dispatch(setParam(0, 'fractal', 'iterations', 60)); // the user was quicker than the disk
    const choice = await chooseAtStart({ autosave: p.disk, locks }, { reloaded: false });
    await session.adopt(choice, defaultDocument());
    await session.flush();
    expect(store.document.keyframes[0]!.fractal.iterations).toBe(60);
    expect(p.iterationsIn(a.session.slot!)).toBe(50);
    expect(p.iterationsIn(session.slot!)).toBe(60);
  });

  it(`keeps the ${MAX_SLOTS} most recent documents, dropping the oldest none has open`, async () => {
    const p = profile();
    for (let i = 0; i < MAX_SLOTS + 2; i++)
      await p.disk.save(slotRecord(`old${i}`, `old${i}`, withIterations(i + 1)));
    p.owners.set('old0', {}); // the oldest, open in a tab: kept
    const t = await p.tab({ linked: withIterations(99) });
    await t.session.flush();
    await new Promise((resolve) => setTimeout(resolve, 0));
    const ids = [...p.records.keys()];
    expect(ids).toHaveLength(MAX_SLOTS);
    expect(ids).toContain('old0');
    expect(ids).toContain(t.session.slot);
    expect(ids).not.toContain('old1');
    expect(ids).not.toContain('old2');
  });
});
