import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { defaultDocument } from '../../src/document/document.ts';
import { decodeShareHash } from '../../src/document/shareUrl.ts';
import { DocumentStore } from '../../src/document/store.ts';
import type { Messages } from '../../src/ui/messages.ts';
import { syncShareHash } from '../../src/ui/shareSync.ts';

/** The address bar as `syncShareHash` sees it: the hash, replaceState and hashchange listeners. */
function addressBar() {
  const bar = { hash: '', writes: 0 };
  vi.stubGlobal('location', bar);
  vi.stubGlobal('history', {
    state: null,
    replaceState: (_state: unknown, _title: string, url: string) => {
      bar.hash = url;
      bar.writes++;
    },
  });
  vi.stubGlobal('window', { addEventListener: () => undefined, removeEventListener: () => undefined });
  return bar;
}

const messages = { show: () => undefined } as unknown as Messages;

/**
 * The default document opened with its hash synced, the address bar holding `hash` (`keepHash`: a link that
 * failed to open); `show` stands for its first frame coming up.
 */
function openDefault({ keepHash = false, hash = '' } = {}) {
  const bar = addressBar();
  bar.hash = hash;
  const store = new DocumentStore(defaultDocument());
  let shown!: () => void;
  const firstFrame = new Promise<void>((resolve) => (shown = resolve));
  syncShareHash(store, messages, { keepHash, firstWriteAfter: firstFrame });
  const show = async () => {
    shown();
    await firstFrame;
    await Promise.resolve();
  };
  return { bar, store, show };
}

describe('the share hash', () => {
  beforeEach(() => vi.useFakeTimers());
  afterEach(() => {
    vi.useRealTimers();
    vi.unstubAllGlobals();
  });

  it('is written once the first frame is up, then follows the document', async () => {
    const { bar, store, show } = openDefault();
    await Promise.resolve();
    expect(bar.writes).toBe(0);
    await show();
    expect(bar.writes).toBe(1);
    const opened = decodeShareHash(bar.hash);
    expect(opened.ok && opened.doc).toEqual(store.document);
  });

  it('an edit before the first frame is written by its own write, not twice', async () => {
    const { bar, store, show } = openDefault();
    const edited = structuredClone(store.document);
    Object.assign(edited.keyframes[0]!.fractal, { iterations: 77 });
    store.load(edited, 'script');
    await show();
    expect(bar.writes).toBe(0);
    vi.advanceTimersByTime(200);
    expect(bar.writes).toBe(1);
    const opened = decodeShareHash(bar.hash);
    expect(opened.ok && opened.doc.keyframes[0]!.fractal).toMatchObject({ iterations: 77 });
  });

  it('a link that failed to open stays until the first edit', async () => {
    const { bar, show } = openDefault({ keepHash: true, hash: '#doc=broken' });
    await show();
    vi.advanceTimersByTime(200);
    expect(bar.hash).toBe('#doc=broken');
  });
});
