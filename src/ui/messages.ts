import { el } from './dom.ts';

/** `notice`: news the user should not miss (where their work went); it stays until dismissed, like an error. */
export type MessageKind = 'error' | 'info' | 'notice';

/**
 * The message area: problems with a link or a file, confirmations like "link copied". Errors stay until
 * dismissed (they explain why a document did not open); notes fade on their own.
 */
export class Messages {
  readonly element = el('div', { class: 'messages', 'aria-live': 'polite' });

  show(kind: MessageKind, title: string, lines: readonly string[] = []): HTMLElement {
    const close = el('button', {
      class: 'message-close',
      type: 'button',
      'aria-label': 'Dismiss',
      text: '×',
    });
    const box = el(
      'div',
      { class: 'message', 'data-kind': kind, role: kind === 'error' ? 'alert' : 'status' },
      [
        el('strong', { text: title }),
        ...(lines.length
          ? [
              el(
                'ul',
                {},
                lines.slice(0, 8).map((line) => el('li', { text: line })),
              ),
            ]
          : []),
        close,
      ],
    );
    close.addEventListener('click', () => box.remove());
    this.element.append(box);
    if (kind === 'info') setTimeout(() => box.remove(), 4000);
    return box;
  }
}
