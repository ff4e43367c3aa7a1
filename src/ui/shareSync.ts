import { decodeShareHash, encodeShareHash, hasSharedDocument } from '../document/shareUrl.ts';
import type { DocumentStore } from '../document/store.ts';
import type { Messages } from './messages.ts';

/**
 * Keeps the URL hash equal to the open document (replaceState: editing does not fill the back button), and
 * opens a document pasted into the address bar. A bad link leaves the open document alone.
 */
const WRITE_INTERVAL_MS = 150;

export function syncShareHash(
  store: DocumentStore,
  messages: Messages,
  opts: { keepHash: boolean; firstWriteAfter?: Promise<unknown> },
): () => void {
  let written = location.hash;
  let scheduled = false;
  const write = () => {
    scheduled = false;
    written = encodeShareHash(store.document);
    if (location.hash !== written) history.replaceState(history.state, '', written);
  };
  // A link that failed to open stays in the address bar until the first edit, so it can be inspected. The
  // address bar changes once the first frame is up: encoding the document and the browser's redraw of its
  // toolbar are work the first frame does not need (on a software GPU that redraw shares the GPU process).
  if (!opts.keepHash) {
    if (opts.firstWriteAfter) void opts.firstWriteAfter.then(() => scheduled || write());
    else write();
  }
  const unsubscribe = store.subscribe(() => {
    if (scheduled) return;
    scheduled = true;
    // at most one write per 150 ms, however many changes a gesture sends (replaceState costs ~5 ms)
    setTimeout(write, WRITE_INTERVAL_MS);
  });
  const onHashChange = () => {
    if (location.hash === written || !hasSharedDocument(location.hash)) return;
    const parsed = decodeShareHash(location.hash);
    if (!parsed.ok) {
      messages.show('error', 'This link could not be opened; your document is unchanged.', parsed.errors);
      return;
    }
    written = location.hash;
    store.load(parsed.doc, 'link');
  };
  window.addEventListener('hashchange', onHashChange);
  return () => {
    unsubscribe();
    window.removeEventListener('hashchange', onHashChange);
  };
}

/** The share link of the open document. */
export function shareLink(store: DocumentStore): string {
  const url = new URL(location.href);
  url.hash = encodeShareHash(store.document);
  return url.toString();
}
