import type { AppContext } from '../appContext.ts';
import type { Navigator, NavigatorContext, NavigatorFactory } from './types.ts';
import { createPlaneNavigator } from './planeNavigator.ts';

/** Which navigator drives a render method: a camera for ray marching, the 2D plane for the rest. */
async function factoryFor(method: string): Promise<NavigatorFactory> {
  if (method === 'rayMarch') return (await import('./cameraNavigator.ts')).createCameraNavigator;
  return createPlaneNavigator;
}

/** Attaches the navigator of the shown keyframe's render method and swaps it when the method changes. */
export function mountNavigation(app: AppContext, element: HTMLElement): () => void {
  const ctx: NavigatorContext = {
    element,
    store: app.store,
    keyframeIndex: () => app.selection.index,
    viewSize: () => ({ width: element.clientWidth, height: element.clientHeight }),
    framing: () => app.layout.framing,
    moving: () => app.view.setMoving(true),
    settled: () => app.view.setMoving(false),
  };
  let current: { method: string; navigator?: Navigator } | undefined;
  let generation = 0;
  const update = () => {
    const method = app.store.document.keyframes[app.selection.index]!.render.method;
    if (current?.method === method) return;
    current?.navigator?.detach();
    const slot: { method: string; navigator?: Navigator } = { method };
    current = slot;
    const mine = ++generation;
    void factoryFor(method).then(
      (factory) => {
        if (mine === generation) slot.navigator = factory(ctx);
      },
      (error) => app.messages.show('error', `Navigation for ${method} failed to load.`, [String(error)]),
    );
  };
  const unsubscribe = [app.store.subscribe(update), app.selection.subscribe(update)];
  update();
  return () => {
    for (const off of unsubscribe) off();
    current?.navigator?.detach();
  };
}
