import { fractals } from '../registry/registry.ts';
import type { AutosaveSession, RecentEntry } from './autosaveSession.ts';
import { el } from './dom.ts';
import { icon } from './toolbar.ts';
import './recentDocuments.css';

const REFRESH_MS = 400;
const time = new Intl.DateTimeFormat(undefined, { dateStyle: 'medium', timeStyle: 'medium' });

/** One line of the list: what the document is, when it was saved, and who has it open. */
function describe(entry: RecentEntry): { title: string; detail: string } {
  const saved = `saved ${time.format(entry.slot.savedAt)}`;
  const parsed = entry.slot.parsed;
  if (!parsed.ok)
    return { title: 'A document that cannot be read', detail: `${saved} · ${parsed.errors[0] ?? ''}` };
  const first = parsed.doc.keyframes[0]!;
  const n = parsed.doc.keyframes.length;
  const where = entry.thisTab ? ' · open in this tab' : entry.otherTab ? ' · open in another tab' : '';
  return {
    title: `${fractals.get(first.fractal.type)?.label ?? first.fractal.type}, ${n} keyframe${n === 1 ? '' : 's'}`,
    detail: saved + where,
  };
}

/**
 * The Recent button and its list: every autosaved document, the most recent first; choosing one opens it in
 * this tab (the open one stays saved where it is).
 */
export function recentDocuments(session: AutosaveSession): { button: HTMLElement; panel: HTMLElement } {
  const button = el('button', {
    type: 'button',
    'data-action': 'recent',
    title: 'Recent documents',
    'aria-label': 'Recent documents',
    'aria-expanded': 'false',
    'aria-controls': 'recent-documents',
  });
  button.append(icon('recent'));
  const list = el('ul', { class: 'recent-list' });
  const panel = el(
    'section',
    {
      id: 'recent-documents',
      class: 'recent-documents',
      'data-role': 'recent-documents',
      role: 'dialog',
      'aria-label': 'Recent documents',
      hidden: true,
    },
    [el('h2', { text: 'Recent documents' }), list],
  );

  const render = async () => {
    let entries: RecentEntry[];
    try {
      entries = await session.recent();
    } catch (error) {
      list.replaceChildren(
        el('li', {
          class: 'recent-empty',
          text: `Recent documents cannot be read: ${(error as Error).message}`,
        }),
      );
      return;
    }
    if (!entries.length) {
      list.replaceChildren(
        el('li', { class: 'recent-empty', text: 'Nothing saved yet: your work is saved here as you edit.' }),
      );
      return;
    }
    list.replaceChildren(
      ...entries.map((entry) => {
        const { title, detail } = describe(entry);
        const open = el(
          'button',
          {
            type: 'button',
            class: 'recent-open',
            'data-slot': entry.slot.id,
            'aria-current': entry.thisTab ? 'true' : false,
            disabled: entry.thisTab || !entry.slot.parsed.ok,
          },
          [
            el('span', { class: 'recent-title', text: title }),
            el('span', { class: 'recent-detail', text: detail }),
          ],
        );
        open.addEventListener('click', () => {
          show(false);
          void session.open(entry.slot.id);
        });
        return el('li', {}, [open]);
      }),
    );
  };
  const show = (open: boolean) => {
    panel.hidden = !open;
    button.setAttribute('aria-expanded', String(open));
    // keyboard users land on the first document they can open
    if (open) void render().then(() => list.querySelector<HTMLButtonElement>('button:enabled')?.focus());
  };
  button.addEventListener('click', () => show(panel.hidden));
  panel.addEventListener('keydown', (event) => {
    if (event.key !== 'Escape') return;
    show(false);
    button.focus();
  });
  document.addEventListener('pointerdown', (event) => {
    const target = event.target as Node;
    if (!panel.hidden && !panel.contains(target) && !button.contains(target)) show(false);
  });
  // another tab saving as it drags: the open list follows, a few times a second at most
  let refresh: ReturnType<typeof setTimeout> | undefined;
  session.onOthersSaved(() => {
    if (panel.hidden || refresh !== undefined) return;
    refresh = setTimeout(() => {
      refresh = undefined;
      if (!panel.hidden) void render();
    }, REFRESH_MS);
  });
  return { button, panel };
}
