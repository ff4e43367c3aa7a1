import { autosaveStore } from '../document/autosave.ts';
import type { OpeningChoice } from '../document/opening.ts';
import { defaultDocument, parseDocument } from '../document/document.ts';
import { setView } from '../document/commands.ts';
import type { ChaosDocument } from '../document/schema.ts';
import { decodeShareHash, hasSharedDocument } from '../document/shareUrl.ts';
import { DocumentStore } from '../document/store.ts';
import { renderMethods } from '../registry/registry.ts';
import type { RendererId } from '../plugins/types.ts';
import type { AppContext } from './appContext.ts';
import { AutosaveSession, chooseAtStart, hasTabSlot } from './autosaveSession.ts';
import { el } from './dom.ts';
import { acceptDroppedFiles, filePicker, saveDocumentFile } from './files.ts';
import { fittedView } from './framing.ts';
import { Layout } from './layout.ts';
import { mountGpuNotice } from './gpuNotice.ts';
import { Messages } from './messages.ts';
import { planeViewOf } from './navigation/viewMath.ts';
import { registerOffline } from './offline.ts';
import { recentDocuments } from './recentDocuments.ts';
import { RenderView } from './renderView.ts';
import { KeyframeSelection } from './selection.ts';
import { shareLink, syncShareHash } from './shareSync.ts';
import { installShortcuts } from './shortcuts.ts';
import { statusBar } from './statusBar.ts';
import { tabLocks } from './tabLocks.ts';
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
/** The controls wait for the first full frame, but no longer than this for a slow (deep or 3D) scene. */
const PANELS_WAIT_MS = 1500;

interface Opening {
  readonly doc: ChaosDocument;
  /** the link in the address bar failed to open: leave it there until the first edit */
  readonly badLink: boolean;
}

/** The document in the address bar, decoded synchronously: it decides what to load before anything waits. */
function linkedDocument(messages: Messages): { readonly doc?: ChaosDocument; readonly badLink: boolean } {
  if (!hasSharedDocument(location.hash)) return { badLink: false };
  const parsed = decodeShareHash(location.hash);
  if (parsed.ok) return { doc: parsed.doc, badLink: false };
  messages.show(
    'error',
    'This link could not be opened; your autosaved work is shown instead.',
    parsed.errors,
  );
  return { badLink: true };
}

/** The start's choice, or undefined when the autosave does not answer in time (it is taken up later). */
function inTime(choosing: Promise<OpeningChoice>): Promise<OpeningChoice | undefined> {
  return Promise.race([
    choosing,
    new Promise<undefined>((resolve) => setTimeout(() => resolve(undefined), AUTOSAVE_WAIT_MS)),
  ]);
}

/** A reload (or a return through history) carries the tab's own address, not a link someone sent. */
function reloaded(): boolean {
  const entry = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming | undefined;
  return entry?.type === 'reload' || entry?.type === 'back_forward';
}

function sessionStore(): Storage | undefined {
  try {
    return sessionStorage;
  } catch {
    return undefined; // storage disabled
  }
}

/**
 * Which renderer the autosaved document's first keyframe uses, written to localStorage whenever the autosave
 * is: unlike IndexedDB it is read synchronously, so at start three.js is fetched only for a WebGL2 document
 * (a saved drawing loads none), and with no hint — nothing was ever autosaved here — the default scene opens
 * without waiting for IndexedDB. Only a hint: a wrong or missing value costs a prefetch, never work.
 */
const RENDERER_HINT_KEY = 'chaos:opening-renderer';

function rendererOf(doc: ChaosDocument): RendererId | undefined {
  return renderMethods.get(doc.keyframes[0]!.render.method)?.renderer;
}

function readRendererHint(): string | null {
  try {
    return localStorage.getItem(RENDERER_HINT_KEY);
  } catch {
    return null; // storage disabled: the autosave is still read, in the background
  }
}

let writtenHint: string | null = null;
function writeRendererHint(renderer: RendererId | undefined): void {
  if (!renderer || renderer === writtenHint) return;
  writtenHint = renderer;
  try {
    localStorage.setItem(RENDERER_HINT_KEY, renderer);
  } catch {
    // storage full or disabled: the hint only speeds up the next start
  }
}

/**
 * Starts fetching the first-frame module, which draws a WebGL2 scene's first picture without three.js; the
 * view asks for the same module when it draws. three.js loads once that picture is up, so neither its
 * download nor its evaluation competes with the first frame.
 */
function prefetchWebgl(): void {
  void import('../renderers/webgl2/firstFrame.ts').catch(() => undefined);
}

/** The default document, its view widened where the free area is narrower than the document's frame. */
function framedDefault(layout: Layout): ChaosDocument {
  const doc = defaultDocument();
  const view = planeViewOf(doc.keyframes[0]!.render);
  if (!view) return doc;
  const fitted = fittedView(view, layout.framing.free, doc.settings.width / doc.settings.height);
  return fitted === view ? doc : setView(0, fitted).apply(doc);
}

export async function startApp(root: HTMLElement): Promise<AppContext> {
  root.classList.add('app');
  performance.mark('chaos:app-start');
  const messages = new Messages();
  const autosave = autosaveStore();
  const locks = tabLocks();
  const tabStorage = sessionStore();
  // A drawing loads no three.js (issue 5): fetch it early only for a document that renders with WebGL2 —
  // the linked one when the URL carries one, else the autosaved one as the hint says (no hint: the default).
  const linked = linkedDocument(messages);
  const hint = (writtenHint = readRendererHint());
  if (linked.doc ? rendererOf(linked.doc) === 'webgl2' : (hint ?? 'webgl2') === 'webgl2') prefetchWebgl();
  const choosing = chooseAtStart(
    { autosave, locks, tabStorage },
    { linked: linked.doc, reloaded: reloaded() },
  );
  // A link opens at once, unless this tab was reloaded (its own address: its autosave is newer). With no hint
  // the autosave is still read, in the background, and opens if nothing else did meanwhile.
  const wait = linked.doc ? reloaded() && hasTabSlot(tabStorage) : hint !== null;
  const chosen = wait ? await inTime(choosing) : undefined;
  const viewHost = el('div', {
    class: 'view',
    'data-role': 'view',
    tabindex: 0,
    'aria-label': 'Fractal view',
  });
  root.append(viewHost);
  // the layout state is on the page before the first frame, so that frame is framed as every later one
  const layout = new Layout(root, viewHost);
  const opening: Opening = {
    doc: chosen?.doc ?? linked.doc ?? framedDefault(layout),
    badLink: linked.badLink,
  };
  performance.mark('chaos:document-open');
  const store = new DocumentStore(opening.doc);
  layout.follow(store);
  const session = new AutosaveSession({
    store,
    messages,
    autosave,
    locks,
    tabStorage,
    channel: typeof BroadcastChannel === 'function' ? new BroadcastChannel('chaos:documents') : undefined,
  });
  void choosing.then((choice) => session.adopt(choice, opening.doc));
  const selection = new KeyframeSelection(store);

  const view = new RenderView(viewHost, store, selection);
  view.setFraming(layout.framing);
  layout.onFraming((framing) => view.setFraming(framing));
  mountGpuNotice(view, messages);
  view.request('full'); // compile and context creation dominate the first frame: a preview first would only add a draw
  // the frame starts (its scene, and the loads of its modules, renderer and workers) before the page's
  // controls below are built, which then overlap those loads instead of delaying them
  await Promise.resolve();
  // the controls join the page once it is on screen (or after a while, for a slow scene): they would compete with it
  const firstFrame = Promise.race([
    view.whenRendered().catch(() => undefined),
    new Promise<void>((resolve) => setTimeout(resolve, PANELS_WAIT_MS)),
  ]);

  window.chaos = {
    getDocument: () => structuredClone(store.document),
    setDocument(doc) {
      const parsed = parseDocument(doc);
      if (!parsed.ok) throw new Error(`invalid document: ${parsed.errors.join('; ')}`);
      store.load(parsed.doc, 'script');
    },
    whenRendered: () => view.whenRendered(),
    flushAutosave: () => session.flush(),
  };

  store.subscribe(({ doc }) => writeRendererHint(rendererOf(doc)));
  const flush = () => void session.flush();
  window.addEventListener('pagehide', flush);
  document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && flush());
  syncShareHash(store, messages, { keepHash: opening.badLink, firstWriteAfter: firstFrame });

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
  const bar = toolbar(store, {
    copyLink: () => void copyLink(),
    save,
    open: picker.open,
    togglePanel: () => layout.togglePanel(),
    toggleTimeline: () => layout.toggleTimeline(),
  });
  const recent = recentDocuments(session);
  // with the other document buttons, before the view's own (timeline, panel)
  bar.querySelector('[data-action="open"]')?.after(recent.button);
  root.append(messages.element, recent.panel, picker.element);
  // The toolbar and the dock join the page with the first frame: on a software GPU drawing the page's
  // controls for the first time (each kind of shape a shader to compile) competes with the first frame.
  void firstFrame.then(() => messages.element.before(bar, dock));
  installShortcuts(store, { save, open: picker.open });
  acceptDroppedFiles(document.body, store, messages);

  const ctx: AppContext = {
    store,
    selection,
    view,
    messages,
    layout,
    slot: (name) => root.querySelector<HTMLElement>(`[data-slot="${CSS.escape(name)}"]`) ?? undefined,
  };

  // Everything below the first frame loads in parallel with it, in its own chunks. Navigation works at once;
  // the panel and the timeline are built when the first frame is done.
  const chunks = Promise.all([import('./panels/panel.ts'), import('./timeline.ts')]);
  const { mountNavigation } = await import('./navigation/navigation.ts');
  mountNavigation(ctx, viewHost);
  const [[{ mountPanel }, { mountTimeline }]] = await Promise.all([chunks, firstFrame]);
  // The panel joins the page with its contents once the first frame is done, so building it does not take
  // the main thread from the first frame's tiles.
  bar.after(panel);
  mountPanel(ctx, panel);
  mountTimeline(ctx, timelineHost);
  layout.reflect();
  performance.mark('chaos:panels-mounted');
  const playbackSlot = ctx.slot('playback');
  if (playbackSlot) {
    void import('./playback.ts').then(({ mountPlayback }) =>
      mountPlayback(playbackSlot, {
        store,
        showFrame: (keyframe, size, { frame }) => view.showFrame(keyframe, size, frame),
        release: () => void view.showFrame(undefined),
      }),
    );
    void import('./videoExport.ts').then(({ mountVideoExport }) =>
      mountVideoExport(playbackSlot, {
        store,
        failed: (message) => messages.show('error', 'The video export failed.', [message]),
      }),
    );
  }
  registerOffline();
  root.dataset.ready = 'true';
  return ctx;
}
