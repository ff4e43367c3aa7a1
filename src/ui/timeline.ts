import { addKeyframe, deleteKeyframe, duplicateKeyframe, moveKeyframe } from '../document/commands.ts';
import { DocumentError } from '../document/errors.ts';
import { describeRenderFailure } from '../renderers/failure.ts';
import { MAX_KEYFRAMES } from '../schema/limits.ts';
import type { Keyframe } from '../document/schema.ts';
import { resolveLimit } from '../scene/resolveLimit.ts';
import { awaitsDevice, keyframeScene } from '../scene/sceneSpec.ts';
import type { AppContext } from './appContext.ts';
import { el } from './dom.ts';

const THUMB_WIDTH = 96;
const THUMB_HEIGHT = 54;

/**
 * The keyframe strip: select, add, duplicate, delete and reorder keyframes (buttons, or drag a thumbnail).
 * Thumbnails are drawn small by the same renderers when the main view is idle, and only again when their
 * keyframe changes. The empty `data-slot="playback"` is filled by the playback feature.
 */
export function mountTimeline(app: AppContext, host: HTMLElement): void {
  const { store, selection } = app;
  const strip = el('ol', { class: 'keyframes', 'aria-label': 'Keyframes' });
  const button = (action: string, text: string, title: string, run: () => void) => {
    const b = el('button', { type: 'button', 'data-action': action, title, 'aria-label': title, text });
    b.addEventListener('click', () => {
      try {
        run();
      } catch (error) {
        // a refused edit names its field; anything else is a defect, its text for the console
        if (!(error instanceof DocumentError)) console.error(`${title} failed`, error);
        const problems =
          error instanceof DocumentError ? error.problems : ['The keyframes are unchanged; reload the page.'];
        app.messages.show('error', `${title} failed.`, [...problems]);
      }
    });
    return b;
  };
  const add = button('add-keyframe', '+ Add', 'Add keyframe', () => {
    const at = store.document.keyframes.length;
    store.dispatch(addKeyframe(at, structuredClone(store.document.keyframes[selection.index])));
    selection.set(at);
  });
  const duplicate = button('duplicate-keyframe', 'Duplicate', 'Duplicate keyframe', () => {
    store.dispatch(duplicateKeyframe(selection.index));
    selection.set(selection.index + 1);
  });
  const remove = button('delete-keyframe', 'Delete', 'Delete keyframe', () =>
    store.dispatch(deleteKeyframe(selection.index)),
  );
  const earlier = button('move-earlier', '◀', 'Move keyframe earlier', () =>
    move(selection.index, selection.index - 1),
  );
  const later = button('move-later', '▶', 'Move keyframe later', () =>
    move(selection.index, selection.index + 1),
  );
  const move = (from: number, to: number) => {
    if (to < 0 || to >= store.document.keyframes.length) return;
    store.dispatch(moveKeyframe(from, to));
    selection.set(to);
  };
  host.replaceChildren(
    el('div', { 'data-slot': 'playback', class: 'playback-slot' }),
    strip,
    el('div', { class: 'keyframe-actions' }, [add, duplicate, remove, earlier, later]),
  );

  // Thumbnails by keyframe content: an unchanged keyframe keeps its picture when others change, and equal
  // keyframes share one rendering (each list item copies it into its own canvas).
  const thumbnails = new Map<string, { source: HTMLCanvasElement; ready: Promise<void> }>();
  const thumbnail = (keyframe: Keyframe, key: string): HTMLCanvasElement => {
    let entry = thumbnails.get(key);
    if (!entry) {
      const source = el('canvas', { width: THUMB_WIDTH, height: THUMB_HEIGHT });
      entry = {
        source,
        ready: drawThumbnail(app, keyframe, key, source, () => thumbnails.get(key)?.source === source),
      };
      thumbnails.set(key, entry);
    }
    const shown = el('canvas', { width: THUMB_WIDTH, height: THUMB_HEIGHT, class: 'thumbnail' });
    const { source, ready } = entry;
    ready.then(
      () => shown.getContext('2d')?.drawImage(source, 0, 0),
      (error: unknown) => {
        console.error('thumbnail failed', error);
        shown.title = `No thumbnail: ${describeRenderFailure(error, { width: THUMB_WIDTH, height: THUMB_HEIGHT })}`;
      },
    );
    return shown;
  };

  // Shown thumbnail canvases by keyframe content, reused across rebuilds: an edit creates canvases only for
  // the keyframes it changed (a long timeline would otherwise redraw hundreds of them per change), and a
  // selection alone touches no element but the pressed states.
  let shownCanvases = new Map<string, HTMLCanvasElement[]>();
  let shownKeyframes: readonly Keyframe[] | undefined;
  const picks: HTMLElement[] = [];

  const render = () => {
    const keyframes = store.document.keyframes;
    if (keyframes !== shownKeyframes) {
      shownKeyframes = keyframes;
      const next = new Map<string, HTMLCanvasElement[]>();
      picks.length = 0;
      strip.replaceChildren(
        ...keyframes.map((keyframe, i) => {
          const key = JSON.stringify(keyframe);
          const canvas = shownCanvases.get(key)?.shift() ?? thumbnail(keyframe, key);
          next.set(key, [...(next.get(key) ?? []), canvas]);
          const item = el('li', { class: 'keyframe', draggable: 'true', 'data-index': i });
          const pick = el('button', { type: 'button', 'aria-label': `Keyframe ${i + 1}` }, [
            canvas,
            el('span', { text: String(i + 1) }),
          ]);
          picks.push(pick);
          pick.addEventListener('click', () => selection.set(i));
          item.append(pick);
          item.addEventListener('dragstart', (e) =>
            e.dataTransfer?.setData('text/x-chaos-keyframe', String(i)),
          );
          item.addEventListener('dragover', (e) => {
            if ([...(e.dataTransfer?.types ?? [])].includes('text/x-chaos-keyframe')) e.preventDefault();
          });
          item.addEventListener('drop', (e) => {
            const from = Number(e.dataTransfer?.getData('text/x-chaos-keyframe'));
            if (!Number.isInteger(from)) return;
            e.preventDefault();
            e.stopPropagation();
            move(from, i);
          });
          return item;
        }),
      );
      shownCanvases = next;
      for (const key of thumbnails.keys()) if (!next.has(key)) thumbnails.delete(key);
    }
    picks.forEach((pick, i) => pick.setAttribute('aria-pressed', String(i === selection.index)));
    remove.disabled = keyframes.length <= 1;
    add.disabled = duplicate.disabled = keyframes.length >= MAX_KEYFRAMES;
    earlier.disabled = selection.index === 0;
    later.disabled = selection.index >= keyframes.length - 1;
  };
  let scheduled = false;
  // a drag sends many changes: rebuild the strip once they pause for a frame
  const schedule = () => {
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(() => {
      scheduled = false;
      render();
    });
  };
  store.subscribe(schedule);
  selection.subscribe(schedule);
  render();
}

/**
 * Renders a keyframe into a thumbnail canvas with the renderer its method uses, once the view is idle. A
 * deep keyframe's thumbnail is its finished frame instead (`thumbnailFromFrame`): a perturbation render of
 * its own would cost about as much as the frame, and would displace the frame's reference orbit.
 */
async function drawThumbnail(
  app: AppContext,
  keyframe: Keyframe,
  key: string,
  canvas: HTMLCanvasElement,
  wanted: () => boolean,
): Promise<void> {
  const deep = await app.view.whenIdle(async (renderers) => {
    if (!wanted()) return false; // the keyframe changed again before its turn came
    const size = { width: THUMB_WIDTH, height: THUMB_HEIGHT };
    let spec = keyframeScene(keyframe, size, renderers.device());
    if (spec.deep) return true;
    const limit = await resolveLimit(keyframe, size);
    if (!wanted()) return false;
    if (limit) spec = keyframeScene(keyframe, size, renderers.device(), undefined, limit);
    const renderer = await renderers.rendererFor(spec);
    if (awaitsDevice(spec)) spec = keyframeScene(keyframe, size, renderer.device, undefined, limit);
    if (renderer.contextLost) return false;
    const { pixels } = await renderer.renderPixels(spec);
    if (!pixels) return false;
    const ctx = canvas.getContext('2d');
    ctx?.putImageData(new ImageData(Uint8ClampedArray.from(pixels), spec.width, spec.height), 0, 0);
    return false;
  });
  if (deep) await thumbnailFromFrame(app, key, canvas, wanted);
}

/**
 * Copies the main view's frame of the keyframe `key` into `canvas`, downscaled, once one is finished on
 * screen: a window of the thumbnail's shape around the free area's center (where the view draws the
 * document's center). Settles without drawing once the keyframe is not wanted.
 */
function thumbnailFromFrame(
  app: AppContext,
  key: string,
  canvas: HTMLCanvasElement,
  wanted: () => boolean,
): Promise<void> {
  return new Promise((resolve) => {
    let settled = false;
    // the listener runs once at once, before `onStatus` returns its unsubscribe
    const listening: { stop?: () => void } = {};
    const settle = (): void => {
      settled = true;
      listening.stop?.();
      resolve();
    };
    listening.stop = app.view.onStatus((status) => {
      if (settled) return;
      if (!wanted()) return settle();
      if (status.state !== 'done' || JSON.stringify(app.view.shownKeyframe()) !== key) return;
      const frame = app.view.canvas;
      const ratio = frame.width / Math.max(1, frame.clientWidth);
      const { x, y } = app.layout.framing.offset;
      // the largest window of the thumbnail's shape the canvas holds, at the keyframe's center where it fits
      const width = Math.min(frame.width, (frame.height * THUMB_WIDTH) / THUMB_HEIGHT);
      const height = (width * THUMB_HEIGHT) / THUMB_WIDTH;
      const left = Math.min(Math.max(frame.width / 2 + x * ratio - width / 2, 0), frame.width - width);
      const top = Math.min(Math.max(frame.height / 2 + y * ratio - height / 2, 0), frame.height - height);
      canvas.getContext('2d')?.drawImage(frame, left, top, width, height, 0, 0, THUMB_WIDTH, THUMB_HEIGHT);
      settle();
    });
    if (settled) listening.stop();
  });
}
