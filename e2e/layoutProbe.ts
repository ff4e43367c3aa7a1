import type { Page } from '@playwright/test';

/**
 * Measurements of the app's layout as a person sees it, from the DOM: how much of the screen shows the
 * fractal, which controls overlap, which text spills out of its box, and where the set lies.
 */
export interface Box {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** Share of a 6-px grid of screen points whose topmost element is the view's canvas. */
export function visibleShare(page: Page): Promise<number> {
  return page.evaluate(() => {
    const canvas = document.querySelector('.view-canvas:not([hidden])');
    let hits = 0;
    let all = 0;
    for (let y = 3; y < innerHeight; y += 6)
      for (let x = 3; x < innerWidth; x += 6) {
        all++;
        if (document.elementFromPoint(x, y) === canvas) hits++;
      }
    return hits / all;
  });
}

export interface Control {
  name: string;
  box: Box;
}

/** Visible controls, each clipped to the scrolling boxes around it (a scrolled-away field is not there). */
export function visibleControls(page: Page): Promise<Control[]> {
  return page.evaluate(() => {
    const out: { name: string; box: { x: number; y: number; width: number; height: number } }[] = [];
    for (const node of document.querySelectorAll<HTMLElement>('button, input, select, textarea, progress')) {
      if (!node.checkVisibility({ checkOpacity: true, checkVisibilityCSS: true })) continue;
      let r = node.getBoundingClientRect();
      let left = r.left;
      let top = r.top;
      let right = r.right;
      let bottom = r.bottom;
      for (let p = node.parentElement; p; p = p.parentElement) {
        if (getComputedStyle(p).overflow === 'visible') continue;
        r = p.getBoundingClientRect();
        left = Math.max(left, r.left);
        top = Math.max(top, r.top);
        right = Math.min(right, r.right);
        bottom = Math.min(bottom, r.bottom);
      }
      left = Math.max(left, 0);
      top = Math.max(top, 0);
      right = Math.min(right, innerWidth);
      bottom = Math.min(bottom, innerHeight);
      if (right - left < 1 || bottom - top < 1) continue;
      const name =
        node.getAttribute('aria-label') ?? node.dataset.action ?? node.id ?? node.textContent ?? node.tagName;
      out.push({ name, box: { x: left, y: top, width: right - left, height: bottom - top } });
    }
    return out;
  });
}

/** Pairs of controls whose visible boxes overlap by more than a hairline. */
export function overlaps(controls: readonly Control[]): string[] {
  const out: string[] = [];
  for (let i = 0; i < controls.length; i++)
    for (let j = i + 1; j < controls.length; j++) {
      const a = controls[i]!.box;
      const b = controls[j]!.box;
      const w = Math.min(a.x + a.width, b.x + b.width) - Math.max(a.x, b.x);
      const h = Math.min(a.y + a.height, b.y + b.height) - Math.max(a.y, b.y);
      if (w > 0.5 && h > 0.5) out.push(`${controls[i]!.name} × ${controls[j]!.name}`);
    }
  return out;
}

/** Visible elements whose own text spills out of their box (clipped text with an ellipsis stays inside). */
export function overflowingText(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const out: string[] = [];
    for (const node of document.querySelectorAll<HTMLElement>('body *')) {
      if (!node.checkVisibility({ checkVisibilityCSS: true })) continue;
      const text = [...node.childNodes].some((c) => c.nodeType === Node.TEXT_NODE && c.textContent!.trim());
      if (!text) continue;
      const style = getComputedStyle(node);
      if (style.display === 'inline' || style.overflow !== 'visible') continue;
      if (node.scrollWidth > node.clientWidth + 1 || node.scrollHeight > node.clientHeight + 1)
        out.push(
          `${node.tagName.toLowerCase()}.${node.className}: "${node.textContent!.trim().slice(0, 40)}"`,
        );
    }
    return out;
  });
}

/** The free area by the panels' boxes: the canvas less a panel or timeline that spans a side of it. */
export function freeArea(page: Page): Promise<Box> {
  return page.evaluate(() => {
    const left = 0;
    let top = 0;
    let right = innerWidth;
    let bottom = innerHeight;
    for (const selector of ['.panel', '.timeline']) {
      const node = document.querySelector<HTMLElement>(selector);
      if (!node?.checkVisibility()) continue;
      const r = node.getBoundingClientRect();
      if (r.height > innerHeight / 2 && r.right > innerWidth - 20) right = Math.min(right, r.left);
      else if (r.width > innerWidth / 2 && r.bottom > innerHeight - 20) bottom = Math.min(bottom, r.top);
      else if (r.width > innerWidth / 2 && r.top < innerHeight / 3) top = Math.max(top, r.bottom);
    }
    return { x: left, y: top, width: right - left, height: bottom - top };
  });
}

/** Bounding box, in CSS pixels, of the set's interior (pure black pixels) on the canvas. */
export function interiorBox(page: Page): Promise<Box | undefined> {
  return page.evaluate(() => {
    const source = document.querySelector<HTMLCanvasElement>('.view-canvas:not([hidden])')!;
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d')!;
    ctx.drawImage(source, 0, 0);
    const { data, width, height } = ctx.getImageData(0, 0, copy.width, copy.height);
    let x0 = Infinity;
    let y0 = Infinity;
    let x1 = -Infinity;
    let y1 = -Infinity;
    for (let y = 0; y < height; y++)
      for (let x = 0; x < width; x++) {
        const i = (y * width + x) * 4;
        if (data[i] === 0 && data[i + 1] === 0 && data[i + 2] === 0) {
          x0 = Math.min(x0, x);
          y0 = Math.min(y0, y);
          x1 = Math.max(x1, x);
          y1 = Math.max(y1, y);
        }
      }
    if (x0 > x1) return undefined;
    const rect = source.getBoundingClientRect();
    const sx = rect.width / width;
    const sy = rect.height / height;
    return {
      x: rect.left + x0 * sx,
      y: rect.top + y0 * sy,
      width: (x1 + 1 - x0) * sx,
      height: (y1 + 1 - y0) * sy,
    };
  });
}
