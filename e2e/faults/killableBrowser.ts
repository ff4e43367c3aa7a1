import { chromium, type Browser, type BrowserContext } from '@playwright/test';
import { spawn, type ChildProcess } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../../cli/browser.ts';

/**
 * A Chromium with a profile on disk that a test can kill like a crash or a power cut: the whole process
 * group gets SIGKILL, so nothing (no unload handler, no storage flush at exit) runs. Relaunching with the
 * same profile is the next start of the browser.
 */
export interface KillableBrowser {
  readonly browser: Browser;
  /** The profile's default context: its pages share the profile's storage. */
  readonly context: BrowserContext;
  kill(): Promise<void>;
}

export function newProfile(): { dir: string; remove(): void } {
  const dir = mkdtempSync(join(tmpdir(), 'chaos-profile-'));
  return { dir, remove: () => rmSync(dir, { recursive: true, force: true }) };
}

function devtoolsEndpoint(child: ChildProcess): Promise<string> {
  return new Promise((resolve, reject) => {
    let text = '';
    const timer = setTimeout(() => reject(new Error(`chromium did not start: ${text}`)), 30_000);
    child.stderr!.on('data', (chunk: Buffer) => {
      text += chunk.toString();
      const match = /DevTools listening on (ws:\/\/\S+)/.exec(text);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]!);
      }
    });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`chromium exited (${code}) before it listened: ${text}`));
    });
  });
}

export async function launchKillable(profileDir: string): Promise<KillableBrowser> {
  const child = spawn(
    CHROMIUM_PATH,
    [
      ...CHROMIUM_ARGS,
      '--headless=new',
      `--user-data-dir=${profileDir}`,
      '--remote-debugging-port=0',
      '--no-default-browser-check',
      '--disable-session-crashed-bubble',
      // what a browser does at start that the app does not need: each one costs a start on a busy machine
      '--disable-extensions',
      '--disable-component-extensions-with-background-pages',
      '--disable-default-apps',
      '--no-service-autorun',
      '--password-store=basic',
      '--disable-features=Translate,OptimizationHints,MediaRouter',
      'about:blank',
    ],
    // its own process group, so one signal reaches the renderers, the GPU and the storage processes too
    { detached: true, stdio: ['ignore', 'ignore', 'pipe'] },
  );
  const endpoint = await devtoolsEndpoint(child);
  const browser = await chromium.connectOverCDP(endpoint);
  const context = browser.contexts()[0]!;
  const exited = new Promise<void>((resolve) => child.once('exit', () => resolve()));
  return {
    browser,
    context,
    async kill() {
      try {
        process.kill(-child.pid!, 'SIGKILL');
      } catch {
        // already gone
      }
      await exited;
      child.stderr!.destroy();
    },
  };
}
