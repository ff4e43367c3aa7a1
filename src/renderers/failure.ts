/**
 * What a user reads when a render fails: what failed, in words, and what to do about it. A renderer's own
 * exception text (a driver's compile log, a worker's stack, a browser's API message) is for the console;
 * it names internals and suggests nothing, so it never reaches the status bar or the command line's result.
 */

/** The size of the picture being rendered, when known: the advice for a failed allocation names it. */
export interface FailureContext {
  readonly width?: number;
  readonly height?: number;
}

interface FailureKind {
  readonly matches: (error: unknown, text: string) => boolean;
  readonly message: (context: FailureContext, text: string) => string;
}

const sizeOf = ({ width, height }: FailureContext): string =>
  width !== undefined && height !== undefined ? ` of ${width}×${height}` : '';

/** Checked in order; the first that matches words the failure. */
const KINDS: readonly FailureKind[] = [
  {
    matches: (error, text) =>
      (error instanceof Error && error.name === 'ContextLostError') ||
      /context was lost|context lost/i.test(text),
    message: () =>
      'The render stopped: the GPU context was lost during the render (the GPU was reset or the browser ' +
      'took it away). Nothing was changed or written; render again once the GPU is back.',
  },
  {
    // the backend the document forces is missing: the error's own words are written for the user already
    matches: (error) => error instanceof Error && error.name === 'WebGPUUnavailableError',
    message: () =>
      'The render failed: this browser offers no WebGPU adapter, and the document asks for the webgpu ' +
      'backend. Choose the backend auto or webgl2 in the Render tab (--backend auto on the command line).',
  },
  {
    // the document's backend refused for this view (`chooseBackend`): the refusal names the way out
    matches: (error) => error instanceof Error && error.name === 'BackendChoiceError',
    message: (_, text) => `The render failed: ${text.replace(/^BackendChoiceError: /, '')}.`,
  },
  {
    // the adapter failed the df64 self-test: the error says which operation, in the user's words already
    matches: (error) => error instanceof Error && error.name === 'WebGPUDf64Error',
    message: (_, text) =>
      `The render failed: the document asks for the webgpu backend, and ${text.replace(/^WebGPUDf64Error: /, '')}.`,
  },
  {
    matches: (error) => error instanceof Error && error.name === 'WebGPUValidationError',
    message: () =>
      "The render failed: the GPU rejected the scene's WebGPU program. Choose the backend webgl2 in the " +
      'Render tab, or another render method or coloring.',
  },
  {
    matches: (_, text) => /shader failed to compile|failed to link|does not link/i.test(text),
    message: () =>
      "The render failed: this GPU could not compile the scene's shader. Lower the iterations or the " +
      'ray-march steps, or choose another render method; another browser or GPU may compile it.',
  },
  {
    matches: (error, text) =>
      (error instanceof Error && error.name === 'ShaderAssemblyError') ||
      /does not render on the GPU/i.test(text),
    message: () =>
      'The render failed: this combination of fractal, render method and coloring cannot be drawn on the ' +
      'GPU. Choose another render method or coloring.',
  },
  {
    matches: (error, text) =>
      error instanceof RangeError ||
      /allocation failed|out of memory|invalid (typed )?array length|could not get a 2d context|size of the \w+ is zero/i.test(
        text,
      ),
    message: (context) =>
      `The render failed: there was not enough memory for a picture${sizeOf(context)}. ` +
      'Choose a smaller size, or close other tabs and render again.',
  },
  {
    matches: (_, text) => /worker/i.test(text),
    message: () =>
      'The deep-zoom render failed: one of its background workers stopped (it may have run out of memory). ' +
      'Render again; if it fails again, lower the iterations or reload the page.',
  },
];

const UNKNOWN =
  'The render failed for a reason the app does not recognise. Nothing was changed or written; render ' +
  'again, and if it fails again, reload the page or change the view.';

/** The user's message for a failed render; the error's own text is left to the console. */
export function describeRenderFailure(error: unknown, context: FailureContext = {}): string {
  const text = error instanceof Error ? `${error.name}: ${error.message}` : String(error);
  return (KINDS.find((kind) => kind.matches(error, text)) ?? { message: () => UNKNOWN }).message(
    context,
    text,
  );
}
