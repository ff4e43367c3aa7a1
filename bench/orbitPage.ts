import type { BenchMessage, LoadResult, OrbitTask, TaskResult } from './orbitTask.ts';

/**
 * Page of the browser half of `bench/orbit.ts`: forwards one message at a time to one module Worker, so
 * the Node side can read the browser's CPU time around each orbit.
 */
declare global {
  interface Window {
    loadOrbitGmp: () => Promise<LoadResult>;
    runOrbitTask: (task: OrbitTask) => Promise<TaskResult>;
  }
}

const worker = new Worker(new URL('./orbitBrowserWorker.ts', import.meta.url), { type: 'module' });

function send<T>(message: BenchMessage): Promise<T> {
  return new Promise((resolve, reject) => {
    worker.onmessage = (event: MessageEvent<T | { error: string }>) => {
      const data = event.data;
      if (typeof data === 'object' && data !== null && 'error' in data) reject(new Error(data.error));
      else resolve(data as T);
    };
    worker.postMessage(message);
  });
}

window.loadOrbitGmp = () => send<LoadResult>({ kind: 'load' });
window.runOrbitTask = (task) => send<TaskResult>({ kind: 'task', task });
