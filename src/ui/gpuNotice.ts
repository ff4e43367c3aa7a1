import { el } from './dom.ts';
import type { Messages } from './messages.ts';
import type { RenderView } from './renderView.ts';

/**
 * While the view's GPU context stays lost: an error message that says so and offers a retry on a new
 * context. It goes away once the context is back, on its own or by the retry.
 */
export function mountGpuNotice(view: RenderView, messages: Messages): void {
  let box: HTMLElement | undefined;
  view.onStatus((status) => {
    if (status.gpuLost && !box) {
      box = messages.show('error', 'The GPU stopped drawing this view.', [
        'The graphics context was lost and has not come back. Your document is unchanged.',
      ]);
      box.dataset.role = 'gpu-lost';
      const retry = el('button', { type: 'button', class: 'message-action', text: 'Retry' });
      retry.addEventListener('click', () => view.retryGpu());
      box.append(retry);
    } else if (!status.gpuLost && box) {
      box.remove();
      box = undefined;
    }
  });
}
