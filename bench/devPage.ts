import { chromium, type Browser, type Page } from '@playwright/test';
import { createServer, type InlineConfig } from 'vite';
import { chromiumLaunchOptions } from '../cli/browser.ts';

export interface DevPageOptions {
  /** the bench page, relative to the repository root (`bench/gpu.html`) */
  readonly page: string;
  /** the global function the page defines once its modules have loaded */
  readonly ready: string;
  readonly port: number;
  /** more Vite settings (pre-bundled dependencies, worker format, …) */
  readonly vite?: InlineConfig;
}

/**
 * Serves the repository with Vite's dev server, opens a bench page in headless Chromium, waits for the page
 * to be ready and runs `run`; closes both after. The page is pre-bundled up front (`optimizeDeps.entries`),
 * so the dev server never reloads it mid-run.
 */
export async function withDevPage<T>(
  options: DevPageOptions,
  run: (page: Page, browser: Browser) => Promise<T>,
): Promise<T> {
  const vite = options.vite ?? {};
  const server = await createServer({
    ...vite,
    server: { host: '127.0.0.1', port: options.port, strictPort: false, hmr: false, watch: null },
    optimizeDeps: { ...vite.optimizeDeps, entries: [options.page] },
    logLevel: 'error',
  });
  await server.listen();
  const url = server.resolvedUrls!.local[0]!;
  const browser = await chromium.launch(chromiumLaunchOptions());
  try {
    const page = await browser.newPage();
    await page.goto(`${url}${options.page}`);
    await page.waitForFunction(
      (name) => typeof (window as unknown as Record<string, unknown>)[name] === 'function',
      options.ready,
      { timeout: 60_000 },
    );
    return await run(page, browser);
  } finally {
    await browser.close();
    await server.close();
  }
}
