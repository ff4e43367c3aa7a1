import { defaultDocument } from './document/document.ts';
import { documentScene } from './scene/sceneSpec.ts';

// Minimal bootstrap: render the default scene. The full app lives in src/ui.
async function boot(): Promise<void> {
  const root = document.getElementById('app')!;
  const canvas = document.createElement('canvas');
  canvas.style.cssText = 'position:fixed;inset:0;width:100%;height:100%';
  root.append(canvas);
  const { GLRenderer } = await import('./renderers/webgl2/glRenderer.ts');
  const renderer = new GLRenderer(canvas);
  const doc = defaultDocument();
  const width = Math.max(1, Math.round(window.innerWidth));
  const height = Math.max(1, Math.round(window.innerHeight));
  canvas.dataset.renderState = 'rendering';
  const stats = await renderer.renderToCanvas(documentScene(doc, 0, { width, height }));
  canvas.dataset.renderState = 'done';
  console.log('rendered', stats);
}
void boot();
