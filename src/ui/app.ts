import { Autosaver, autosaveSlot } from '../document/autosave.ts';
import { defaultDocument, parseDocument } from '../document/document.ts';
import type { ChaosDocument } from '../document/schema.ts';
import { decodeShareHash, hasSharedDocument } from '../document/shareUrl.ts';
import { DocumentStore } from '../document/store.ts';
import type { AppContext } from './appContext.ts';
import { el } from './dom.ts';
import { acceptDroppedFiles, filePicker, saveDocumentFile } from './files.ts';
import { Messages } from './messages.ts';
import { RenderView } from './renderView.ts';
import { KeyframeSelection } from './selection.ts';
import { shareLink, syncShareHash } from './shareSync.ts';
import { installShortcuts } from './shortcuts.ts';
import { statusBar } from './statusBar.ts';
import { toolbar } from './toolbar.ts';

/** The scripting and testing surface (issue 3): the document as JSON, replacing it, and render completion. */
export interface ChaosApi {
  getDocument(): ChaosDocument;
  /** Validates and opens a document (not an undo step); throws with the problems when it is invalid. */
  setDocument(doc: unknown): void;
  whenRendered(): Promise<{ ms: number }>;
  /** Resolves when the autosave holds the current document. */
  flushAutosave(): Promise<void>;
}

declare global {
  interface Window {
    chaos?: ChaosApi;
  }
}

/** Autosave normally answers in milliseconds; a stuck IndexedDB must not keep the first frame waiting. */
const AUTOSAVE_WAIT_MS = 1500;

interface Opening {
  readonly doc: ChaosDocument;
  /** the link in the address bar failed to open: leave it there until the first edit */
  readonly badLink: boolean;
}

async function openingDocument(
  messages: Messages,
  autosave: ReturnType<typeof autosaveSlot>,
): Promise<Opening> {
  let badLink = false;
  if (hasSharedDocument(location.hash)) {
    const parsed = decodeShareHash(location.hash);
    if (parsed.ok) return { doc: parsed.doc, badLink };
    badLink = true;
    messages.show(
      'error',
      'This link could not be opened; your autosaved work is shown instead.',
      parsed.errors,
    );
  }
  try {
    const saved = await Promise.race([
      autosave.load(),
      new Promise<undefined>((resolve) => setTimeout(() => resolve(undefined), AUTOSAVE_WAIT_MS)),
    ]);
    if (saved?.ok) return { doc: saved.doc, badLink };
    if (saved) messages.show('error', 'The autosaved document could not be restored.', saved.errors);
  } catch (error) {
    console.warn('autosave unavailable', error);
  }
  return { doc: defaultDocument(), badLink };
}

export async function startApp(root: HTMLElement): Promise<AppContext> {
  root.classList.add('app');
  // start fetching three.js while the autosave is read; the view asks for the same module
  void import('../renderers/webgl2/glRenderer.ts').catch(() => undefined);
  const messages = new Messages();
  const slot = autosaveSlot();
  const opening = await openingDocument(messages, slot);
  const store = new DocumentStore(opening.doc);
  const selection = new KeyframeSelection(store);
  const autosaver = new Autosaver(slot);

  const viewHost = el('div', {
    class: 'view',
    'data-role': 'view',
    tabindex: 0,
    'aria-label': 'Fractal view',
  });
  root.append(viewHost);
  const view = new RenderView(viewHost, store, selection);
  view.request('preview'); // the first frame comes fast, then refines

  window.chaos = {
    getDocument: () => structuredClone(store.document),
    setDocument(doc) {
      const parsed = parseDocument(doc);
      if (!parsed.ok) throw new Error(`invalid document: ${parsed.errors.join('; ')}`);
      store.load(parsed.doc, 'script');
    },
    whenRendered: () => view.whenRendered(),
    flushAutosave: () => autosaver.flush(),
  };

  store.subscribe(({ doc }) => autosaver.schedule(doc));
  const flush = () => void autosaver.flush();
  window.addEventListener('pagehide', flush);
  document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && flush());
  syncShareHash(store, messages, { keepHash: opening.badLink });

  const picker = filePicker(store, messages);
  const save = () => saveDocumentFile(store);
  const panel = el('aside', { class: 'panel', 'data-role': 'panel', 'aria-label': 'Parameters' });
  const copyLink = async () => {
    const link = shareLink(store);
    try {
      await navigator.clipboard.writeText(link);
      messages.show('info', 'Link copied.');
    } catch {
      // clipboard permission denied (or no secure context): offer the link to copy by hand
      const box = messages.show('info', 'Copy this link:');
      const field = el('input', { class: 'message-link', readonly: true, value: link });
      box.append(field);
      field.select();
    }
  };
  const timelineHost = el('section', {
    class: 'timeline',
    'data-role': 'timeline',
    'aria-label': 'Keyframes',
  });
  const dock = el('div', { class: 'dock' }, [timelineHost, statusBar(view)]);
  root.append(
    toolbar(store, {
      copyLink: () => void copyLink(),
      save,
      open: picker.open,
      togglePanel: () => root.classList.toggle('panel-collapsed'),
    }),
    panel,
    dock,
    messages.element,
    picker.element,
  );
  installShortcuts(store, { save, open: picker.open });
  acceptDroppedFiles(document.body, store, messages);

  const ctx: AppContext = {
    store,
    selection,
    view,
    messages,
    slot: (name) => root.querySelector<HTMLElement>(`[data-slot="${CSS.escape(name)}"]`) ?? undefined,
  };

  // Everything below the first frame loads in parallel with it, in its own chunks.
  const [{ mountPanel }, { mountTimeline }, { mountNavigation }] = await Promise.all([
    import('./panels/panel.ts'),
    import('./timeline.ts'),
    import('./navigation/navigation.ts'),
  ]);
  mountPanel(ctx, panel);
  mountTimeline(ctx, timelineHost);
  mountNavigation(ctx, viewHost);
  const playbackSlot = ctx.slot('playback');
  if (playbackSlot) {
    void import('./playback.ts').then(({ mountPlayback }) =>
      mountPlayback(playbackSlot, {
        store,
        showFrame: (keyframe, size) => view.showFrame(keyframe, size),
        release: () => void view.showFrame(undefined),
      }),
    );
  }
  root.dataset.ready = 'true';
  return ctx;
}
