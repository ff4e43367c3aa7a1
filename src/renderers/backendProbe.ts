import { storedMeasure, storeMeasure } from './backendMeasure.ts';
import type { BackendMeasure } from './dispatch.ts';
import { isSoftwareGpu } from './softwareGpu.ts';
import { glDeviceProfile } from './webgl2/device.ts';
import {
  adapterName,
  BUFFER_COPY_DST,
  BUFFER_MAP_READ,
  MAP_READ,
  navigatorGpu,
  TEXTURE_COPY_SRC,
  TEXTURE_RENDER_ATTACHMENT,
  type GpuDevice,
} from './webgpu/gpuTypes.ts';

/**
 * What `auto` measures, once per device: one small escape-time probe (z² + c over the whole set) drawn and
 * read back by each backend's own API, written here so that measuring loads neither renderer. The times
 * are kept under the device's names (`backendMeasure.ts`), and measured again when those change.
 */
const WIDTH = 256;
const HEIGHT = 160;
const ITERATIONS = 400;
/** draws timed after a first one (compilation, warm-up); the fastest counts */
const TIMED = 3;

const WGSL = `
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
  let p = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
  return vec4f(p * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn fs(@builtin(position) frag: vec4f) -> @location(0) vec4f {
  let c = vec2f(frag.x / ${WIDTH}.0 * 3.0 - 2.25, frag.y / ${HEIGHT}.0 * 2.4 - 1.2);
  var z = vec2f(0.0);
  var n = 0u;
  for (; n < ${ITERATIONS}u && dot(z, z) < 4.0; n++) { z = vec2f(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c; }
  return vec4f(f32(n) / ${ITERATIONS}.0, 0.0, 0.0, 1.0);
}`;

const GLSL_VERTEX = `#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}`;
const GLSL_FRAGMENT = `#version 300 es
precision highp float;
out vec4 color;
void main() {
  vec2 c = vec2(gl_FragCoord.x / ${WIDTH}.0 * 3.0 - 2.25, gl_FragCoord.y / ${HEIGHT}.0 * 2.4 - 1.2);
  vec2 z = vec2(0.0);
  int n = 0;
  for (; n < ${ITERATIONS} && dot(z, z) < 4.0; n++) z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
  color = vec4(float(n) / ${ITERATIONS}.0, 0.0, 0.0, 1.0);
}`;

async function fastest(draw: () => Promise<void>): Promise<number> {
  await draw();
  let best = Infinity;
  for (let k = 0; k < TIMED; k++) {
    const start = performance.now();
    await draw();
    best = Math.min(best, performance.now() - start);
  }
  return best;
}

/** The WebGL2 side: its renderer's name and a draw of the probe read back. */
function webgl2Probe(): { name: string; time: () => Promise<number>; release: () => void } {
  const gl = new OffscreenCanvas(WIDTH, HEIGHT).getContext('webgl2');
  if (!gl) throw new Error('auto: WebGL2 is unavailable');
  const shader = (type: number, source: string) => {
    const s = gl.createShader(type)!;
    gl.shaderSource(s, source);
    gl.compileShader(s);
    return s;
  };
  const program = gl.createProgram();
  gl.attachShader(program, shader(gl.VERTEX_SHADER, GLSL_VERTEX));
  gl.attachShader(program, shader(gl.FRAGMENT_SHADER, GLSL_FRAGMENT));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS))
    throw new Error(`auto: the WebGL2 probe did not link: ${gl.getProgramInfoLog(program)}`);
  const pixels = new Uint8Array(WIDTH * HEIGHT * 4);
  const time = () =>
    fastest(() => {
      gl.useProgram(program);
      gl.viewport(0, 0, WIDTH, HEIGHT);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.readPixels(0, 0, WIDTH, HEIGHT, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return Promise.resolve();
    });
  const release = () => gl.getExtension('WEBGL_lose_context')?.loseContext();
  return { name: glDeviceProfile(gl).renderer, time, release };
}

/** The probe drawn into a texture by WebGPU and read back. */
async function webgpuTime(device: GpuDevice): Promise<number> {
  const module = device.createShaderModule({ code: WGSL });
  const pipeline = await device.createRenderPipelineAsync({
    layout: 'auto',
    vertex: { module, entryPoint: 'vs' },
    fragment: { module, entryPoint: 'fs', targets: [{ format: 'rgba8unorm' }] },
    primitive: { topology: 'triangle-list' },
  });
  const texture = device.createTexture({
    size: [WIDTH, HEIGHT],
    format: 'rgba8unorm',
    usage: TEXTURE_RENDER_ATTACHMENT | TEXTURE_COPY_SRC,
  });
  const readback = device.createBuffer({
    size: WIDTH * HEIGHT * 4,
    usage: BUFFER_MAP_READ | BUFFER_COPY_DST,
  });
  try {
    return await fastest(async () => {
      const encoder = device.createCommandEncoder();
      const pass = encoder.beginRenderPass({
        colorAttachments: [{ view: texture.createView(), loadOp: 'clear', storeOp: 'store' }],
      });
      pass.setPipeline(pipeline);
      pass.draw(3);
      pass.end();
      // 256 pixels of 4 bytes: rows already 256-byte aligned
      encoder.copyTextureToBuffer(
        { texture },
        { buffer: readback, bytesPerRow: WIDTH * 4, rowsPerImage: HEIGHT },
        [WIDTH, HEIGHT],
      );
      device.queue.submit([encoder.finish()]);
      await readback.mapAsync(MAP_READ);
      readback.unmap();
    });
  } finally {
    texture.destroy();
    readback.destroy();
  }
}

/**
 * This device's measurement: the stored one while the device's names are those it was measured on, else
 * both backends timed now (WebGPU not at all where the browser offers no adapter, neither on a software
 * rasterizer).
 */
async function measure(): Promise<BackendMeasure> {
  const gl = webgl2Probe();
  try {
    const adapter = (await navigatorGpu()?.requestAdapter({ powerPreference: 'high-performance' })) ?? null;
    const key = `${gl.name} | ${adapter ? adapterName(adapter) : 'no WebGPU adapter'}`;
    const known = storedMeasure(key);
    if (known) return known;
    // without an adapter WebGL2 draws whatever the device is, and the reason says so
    if (adapter !== null && (isSoftwareGpu(gl.name) || isSoftwareGpu(adapterName(adapter)))) {
      storeMeasure(key, { software: true });
      return { software: true };
    }
    const webgl2Ms = await gl.time();
    let webgpuMs: number | undefined;
    if (adapter) {
      const device = await adapter.requestDevice();
      try {
        webgpuMs = await webgpuTime(device);
      } finally {
        device.destroy();
      }
    }
    const measured = { software: false, webgl2Ms, webgpuMs } as const;
    storeMeasure(key, measured);
    return measured;
  } finally {
    gl.release();
  }
}

let measured: Promise<BackendMeasure> | undefined;

/** The device's measurement, taken once a page (a failed one is tried again at the next call). */
export function measureBackends(): Promise<BackendMeasure> {
  measured ??= measure().catch((error: unknown) => {
    measured = undefined;
    throw error;
  });
  return measured;
}
