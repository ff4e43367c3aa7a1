/**
 * What the scene spec needs to know of the machine to choose where deep-zoom deltas run. Recorded by the GL
 * renderer when it starts (not by the first frame, which draws only shallow scenes and must not wait on a GL
 * query); until then the GPU is taken as hardware, and views that would ask wait for the renderer first.
 * Light on purpose: every scene spec reads it.
 */
export interface DeviceProfile {
  /** WebGL2 runs on the CPU (SwiftShader, llvmpipe): its shader cores are the CPU's, a few times over */
  readonly softwareGl: boolean;
  /** the GL renderer string, for reports */
  readonly renderer: string;
}

const SOFTWARE = /swiftshader|llvmpipe|softpipe|software|basic render/i;

let current: DeviceProfile = { softwareGl: false, renderer: 'unknown' };
let recorded = false;

/** The renderer's name (unmasked where the browser allows) and whether it is a software rasterizer. */
export function glDeviceProfile(gl: WebGL2RenderingContext): DeviceProfile {
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER) ?? '');
  return { softwareGl: SOFTWARE.test(name), renderer: name };
}

export function recordDevice(gl: WebGL2RenderingContext): void {
  if (recorded || gl.isContextLost()) return;
  current = glDeviceProfile(gl);
  recorded = true;
}

export function deviceProfile(): DeviceProfile {
  return current;
}

export function deviceRecorded(): boolean {
  return recorded;
}
