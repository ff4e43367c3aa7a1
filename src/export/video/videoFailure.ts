import { describeRenderFailure } from '../../renderers/failure.ts';

/**
 * What a user reads when a video export fails: which stage failed, at which frame, and what to do. As for a
 * still render (`renderers/failure.ts`), the exception's own text (an encoder's log, a driver's message) is
 * for the console only. Export code wraps its failures by stage so the message can say which it was.
 */

/** A stage of a video export failed; `cause` keeps the original error for the console. */
export class VideoFailure extends Error {
  override name = 'VideoFailure';
  constructor(
    readonly stage: 'render' | 'encode',
    /** 0-based frame the stage was at */
    readonly frame: number,
    readonly size: { readonly width: number; readonly height: number },
    override readonly cause: unknown,
  ) {
    super(`${stage} of frame ${frame} failed`);
  }
}

/** The chosen encoder cannot make this video; its message is written for the user. */
export class EncoderChoiceError extends Error {
  override name = 'EncoderChoiceError';
}

const UNKNOWN =
  'The video export failed for a reason the app does not recognise. The document is unchanged; export ' +
  'again, and if it fails again, reload the page.';

/** The user's message for a failed export (not a cancelled one). */
export function describeVideoFailure(error: unknown): string {
  if (error instanceof EncoderChoiceError) return error.message;
  if (!(error instanceof VideoFailure)) return UNKNOWN;
  const at = `frame ${error.frame + 1}`;
  if (error.stage === 'render')
    return `The video export stopped at ${at}. ${describeRenderFailure(error.cause, error.size)}`;
  return (
    `The video export stopped at ${at}: the encoder failed (it may have run out of memory). The document ` +
    'is unchanged; choose a smaller size, fewer frames or another encoder, and export again.'
  );
}
