/// <reference lib="webworker" />
import type { LinkReply, LinkRequest } from '../renderers/webgl2/linkAhead.ts';

/**
 * Links a program's shaders on a context of its own and waits for the link: the wait blocks this worker,
 * not the page. The GPU process keeps linked programs by their sources, so the page's own link of the same
 * sources, sent before or after, is done (or found) by the time this one answers.
 */
const scope = self as unknown as DedicatedWorkerGlobalScope;
let gl: WebGL2RenderingContext | null | undefined;

function link(request: LinkRequest): boolean {
  gl ??= new OffscreenCanvas(1, 1).getContext('webgl2');
  const context = gl;
  if (!context) return false;
  const program = context.createProgram();
  const sources: readonly (readonly [GLenum, string])[] = [
    [context.VERTEX_SHADER, request.vertex],
    [context.FRAGMENT_SHADER, request.fragment],
  ];
  const shaders = sources.map(([type, source]) => {
    const shader = context.createShader(type);
    if (!shader) return undefined;
    context.shaderSource(shader, source);
    context.compileShader(shader);
    context.attachShader(program, shader);
    return shader;
  });
  for (const [index, name] of request.attributes) context.bindAttribLocation(program, index, name);
  context.linkProgram(program);
  const linked = context.getProgramParameter(program, context.LINK_STATUS) === true;
  for (const shader of shaders) if (shader) context.deleteShader(shader);
  context.deleteProgram(program);
  return linked;
}

scope.onmessage = (event: MessageEvent<LinkRequest>) => {
  const request = event.data;
  let linked = false;
  try {
    linked = link(request);
  } catch {
    // the page's own link reports what is wrong
  }
  scope.postMessage({ id: request.id, linked } satisfies LinkReply);
};
