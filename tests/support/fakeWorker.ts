/**
 * The part of a Worker stand-in that the orbit client and the row pool tests share: handlers the code under
 * test sets, a reply posted back a few milliseconds later unless the worker was terminated by then, and the
 * instances each subclass records (it declares its own `static override instances`).
 */
export abstract class FakeWorker {
  static instances: FakeWorker[] = [];
  onmessage: ((event: { data: unknown }) => void) | null = null;
  onerror: ((event: { message: string }) => void) | null = null;
  terminated = false;
  constructor() {
    (new.target as unknown as { instances: FakeWorker[] }).instances.push(this);
  }
  abstract postMessage(message: unknown): void;
  terminate(): void {
    this.terminated = true;
  }
  /** Replies with `data()` after `ms` unless terminated by then; no reply where it gives undefined. */
  protected replyLater(ms: number, data: () => unknown): void {
    setTimeout(() => {
      if (this.terminated) return;
      const reply = data();
      if (reply !== undefined) this.onmessage?.({ data: reply });
    }, ms);
  }
}
