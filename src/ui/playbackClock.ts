/**
 * The playback clock: time in seconds, advanced by wall time while playing, stopping at the end. Pure (the
 * caller passes `now`), so the preview's timing is testable without a browser.
 */
export class PlaybackClock {
  #time = 0;
  #startedAt: number | undefined;
  #startTime = 0;

  constructor(public duration: number) {}

  get playing(): boolean {
    return this.#startedAt !== undefined;
  }

  /** Current time at `now` (milliseconds, same clock as `play`). */
  time(now: number): number {
    if (this.#startedAt === undefined) return this.#time;
    return Math.min(this.#startTime + (now - this.#startedAt) / 1000, this.duration);
  }

  /** Playing from the end starts over. */
  play(now: number): void {
    if (this.playing) return;
    if (this.#time >= this.duration) this.#time = 0;
    this.#startTime = this.#time;
    this.#startedAt = now;
  }

  pause(now: number): void {
    this.#time = this.time(now);
    this.#startedAt = undefined;
  }

  seek(t: number, now: number): void {
    this.#time = Math.min(Math.max(Number.isFinite(t) ? t : 0, 0), this.duration);
    if (this.#startedAt !== undefined) {
      this.#startTime = this.#time;
      this.#startedAt = now;
    }
  }

  /** Advances to `now`; stops (and says so) at the end. */
  tick(now: number): { time: number; ended: boolean } {
    const time = this.time(now);
    const ended = this.playing && time >= this.duration;
    if (ended) this.pause(now);
    return { time, ended };
  }
}
