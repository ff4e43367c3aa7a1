import { describeBackward, describeCorrected } from './deepStats.ts';
import { el } from './dom.ts';
import { describeLimit } from '../scene/iterationLimit.ts';
import { paced } from './paced.ts';
import type { RenderStatus, RenderView } from './renderView.ts';

const PRECISION_LABELS: Record<string, string> = {
  f32: 'float32',
  df64: 'df64 (float-float, ~48 bits)',
  perturbation: 'perturbation (deep zoom)',
  'perturbation-f64': 'perturbation, double deltas (deep zoom, CPU)',
};

/**
 * Least time between two moves of the progress bar. Each is a frame of the whole page, which a software GPU
 * composites on the cores the render's workers use.
 */
export const PROGRESS_MS = 500;

/** Sets a node's text only when it differs: a new text node, even of the same text, is a frame to draw. */
function setText(node: Node, text: string): void {
  if (node.textContent !== text) node.textContent = text;
}

/** Render progress, the last render time, the precision and backend in use and the scene's notices. */
export function statusBar(view: RenderView): HTMLElement {
  const state = el('span', { class: 'status-state', 'data-field': 'state' });
  const progress = el('progress', { class: 'status-progress', max: 1, value: 0 });
  const time = el('span', { 'data-field': 'time' });
  const precision = el('span', { 'data-field': 'precision' });
  const backend = el('span', { 'data-field': 'backend' });
  const size = el('span', { 'data-field': 'size' });
  const limit = el('span', { 'data-field': 'limit' });
  // error indicators of the shown perturbation frame
  const corrected = el('span', { 'data-field': 'corrected' });
  const backward = el('span', { 'data-field': 'backward' });
  const notices = el('ul', { class: 'status-notices', 'data-field': 'notices' });
  const bar = el('footer', { class: 'status-bar', role: 'status' }, [
    state,
    progress,
    time,
    precision,
    backend,
    limit,
    corrected,
    backward,
    size,
    notices,
  ]);
  let shownNotices = '';
  const moves = paced((value: number) => {
    if (progress.value !== value) progress.value = value;
  }, PROGRESS_MS);
  view.onStatus((s: RenderStatus) => {
    // the stats of the finished frame of the spec shown (a new frame clears them)
    setText(corrected, s.deep ? describeCorrected(s.deep) : '');
    setText(backward, s.deep ? describeBackward(s.deep) : '');
    const [done, total] = s.progress;
    setText(
      state,
      s.state === 'error'
        ? 'error'
        : s.state === 'done'
          ? 'done'
          : s.choosingLimit
            ? 'choosing iterations'
            : s.quality === 'preview'
              ? 'preview'
              : s.samples
                ? `anti-aliasing ${s.samples[0]}/${s.samples[1]}`
                : s.passes
                  ? `rendering pass ${s.passes[0]}/${s.passes[1]}`
                  : 'rendering',
    );
    // a render's start and end show at once, the moves between them paced
    const value = s.state === 'done' ? 1 : total ? done / total : 0;
    if (bar.dataset.state === s.state) moves.set(value);
    else {
      bar.dataset.state = s.state;
      moves.now(value);
    }
    const hidden = s.state !== 'rendering';
    if (progress.hidden !== hidden) progress.hidden = hidden;
    setText(time, s.lastMs === undefined ? '' : `${s.lastMs.toFixed(0)} ms`);
    setText(precision, s.spec ? `precision: ${PRECISION_LABELS[s.spec.precision] ?? s.spec.precision}` : '');
    setText(backend, s.backend ? `backend: ${s.backend}` : '');
    // why auto drew with it, on the field itself: a line more would take the view's room
    if (!s.backendReason) backend.removeAttribute('title');
    else if (backend.title !== s.backendReason) backend.title = s.backendReason;
    setText(size, s.spec ? `${s.spec.width}×${s.spec.height}` : '');
    setText(limit, s.spec?.limit ? describeLimit(s.spec.limit) : '');
    const lines = [...(s.error ? [s.error] : []), ...(s.spec?.notices ?? [])];
    const key = lines.join('\n');
    if (key !== shownNotices) {
      shownNotices = key;
      notices.replaceChildren(...lines.map((line) => el('li', { text: line })));
    }
  });
  return bar;
}
