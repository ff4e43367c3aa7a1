/**
 * Which autosave slots a tab has open, with the Web Locks API: a tab holds one lock per slot it writes, and
 * the browser lets go of it when the tab closes or crashes, so no slot is claimed forever by a dead tab.
 */
export interface TabLocks {
  /** Slots some tab (this one included) holds now. */
  held(): Promise<Set<string>>;
  /** Takes the slot's lock; false when another tab holds it (after waiting up to `waitMs` for it). */
  claim(slot: string, waitMs?: number): Promise<boolean>;
  release(slot: string): void;
}

const PREFIX = 'chaos:slot:';

export function tabLocks(locks: LockManager | undefined = globalThis.navigator?.locks): TabLocks {
  const releases = new Map<string, () => void>();
  if (!locks) {
    // without Web Locks (an old browser) tabs cannot see each other: each one keeps to its own slots
    return { held: async () => new Set(), claim: async () => true, release: () => undefined };
  }
  return {
    async held() {
      const { held = [] } = await locks.query();
      return new Set(
        held.flatMap((lock) => (lock.name?.startsWith(PREFIX) ? [lock.name.slice(PREFIX.length)] : [])),
      );
    },
    claim(slot, waitMs = 0) {
      if (releases.has(slot)) return Promise.resolve(true);
      return new Promise<boolean>((resolve) => {
        const options: LockOptions =
          waitMs > 0 ? { signal: AbortSignal.timeout(waitMs) } : { ifAvailable: true };
        locks
          .request(PREFIX + slot, options, (lock) => {
            if (!lock) return resolve(false);
            resolve(true);
            return new Promise<void>((release) => releases.set(slot, release));
          })
          .catch(() => resolve(false)); // the wait ran out
      });
    },
    release(slot) {
      releases.get(slot)?.();
      releases.delete(slot);
    },
  };
}
