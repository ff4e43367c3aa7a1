/**
 * The part of the WebGPU API this backend uses, typed here: TypeScript's DOM library does not declare it
 * yet. Names follow the specification; usage flags are its numeric constants.
 */
export const BUFFER_MAP_READ = 0x1;
export const BUFFER_COPY_SRC = 0x4;
export const BUFFER_COPY_DST = 0x8;
export const BUFFER_UNIFORM = 0x40;
export const BUFFER_STORAGE = 0x80;
export const TEXTURE_COPY_SRC = 0x1;
export const TEXTURE_RENDER_ATTACHMENT = 0x10;
export const MAP_READ = 0x1;

export interface GpuCompilationMessage {
  readonly type: 'error' | 'warning' | 'info';
  readonly message: string;
  readonly lineNum: number;
  readonly linePos: number;
}
export interface GpuShaderModule {
  getCompilationInfo(): Promise<{ readonly messages: readonly GpuCompilationMessage[] }>;
}
export interface GpuBindGroupLayout {
  readonly label: string;
}
export interface GpuRenderPipeline {
  getBindGroupLayout(index: number): GpuBindGroupLayout;
}
export interface GpuComputePipeline {
  getBindGroupLayout(index: number): GpuBindGroupLayout;
}
export interface GpuComputePass {
  setPipeline(pipeline: GpuComputePipeline): void;
  setBindGroup(index: number, group: GpuBindGroup): void;
  dispatchWorkgroups(x: number, y?: number, z?: number): void;
  end(): void;
}
export interface GpuBuffer {
  readonly size: number;
  mapAsync(mode: number): Promise<void>;
  getMappedRange(): ArrayBuffer;
  unmap(): void;
  destroy(): void;
}
export interface GpuTextureView {
  readonly label: string;
}
export interface GpuTexture {
  createView(): GpuTextureView;
  destroy(): void;
}
export interface GpuBindGroup {
  readonly label: string;
}
export interface GpuRenderPass {
  setPipeline(pipeline: GpuRenderPipeline): void;
  setBindGroup(index: number, group: GpuBindGroup): void;
  setViewport(x: number, y: number, width: number, height: number, minDepth: number, maxDepth: number): void;
  setScissorRect(x: number, y: number, width: number, height: number): void;
  draw(vertices: number): void;
  end(): void;
}
export interface GpuCommandBuffer {
  readonly label: string;
}
export interface GpuCommandEncoder {
  beginRenderPass(descriptor: {
    colorAttachments: {
      view: GpuTextureView;
      loadOp: 'clear' | 'load';
      storeOp: 'store';
      clearValue?: { r: number; g: number; b: number; a: number };
    }[];
  }): GpuRenderPass;
  beginComputePass(): GpuComputePass;
  copyBufferToBuffer(
    source: GpuBuffer,
    sourceOffset: number,
    destination: GpuBuffer,
    destinationOffset: number,
    size: number,
  ): void;
  copyTextureToBuffer(
    source: { texture: GpuTexture },
    destination: { buffer: GpuBuffer; bytesPerRow: number; rowsPerImage: number },
    size: [number, number],
  ): void;
  finish(): GpuCommandBuffer;
}
export interface GpuQueue {
  writeBuffer(buffer: GpuBuffer, offset: number, data: ArrayBuffer): void;
  submit(buffers: GpuCommandBuffer[]): void;
  onSubmittedWorkDone(): Promise<void>;
}
export type GpuTextureFormat = 'rgba8unorm' | 'rgba32float';
export interface GpuDeviceLostInfo {
  readonly reason: string;
  readonly message: string;
}
export interface GpuErrorLike {
  readonly message: string;
}
export interface GpuDevice extends EventTarget {
  readonly queue: GpuQueue;
  readonly lost: Promise<GpuDeviceLostInfo>;
  readonly limits: {
    readonly maxTextureDimension2D: number;
    readonly maxStorageBufferBindingSize: number;
    readonly maxStorageBuffersPerShaderStage: number;
  };
  createShaderModule(descriptor: { code: string }): GpuShaderModule;
  createRenderPipelineAsync(descriptor: {
    layout: 'auto';
    vertex: { module: GpuShaderModule; entryPoint: string };
    fragment: { module: GpuShaderModule; entryPoint: string; targets: { format: GpuTextureFormat }[] };
    primitive: { topology: 'triangle-list' };
  }): Promise<GpuRenderPipeline>;
  createComputePipelineAsync(descriptor: {
    layout: 'auto';
    compute: { module: GpuShaderModule; entryPoint: string };
  }): Promise<GpuComputePipeline>;
  createBuffer(descriptor: { size: number; usage: number }): GpuBuffer;
  createTexture(descriptor: { size: [number, number]; format: GpuTextureFormat; usage: number }): GpuTexture;
  createBindGroup(descriptor: {
    layout: GpuBindGroupLayout;
    entries: { binding: number; resource: { buffer: GpuBuffer } }[];
  }): GpuBindGroup;
  createCommandEncoder(): GpuCommandEncoder;
  pushErrorScope(filter: 'validation' | 'out-of-memory' | 'internal'): void;
  popErrorScope(): Promise<GpuErrorLike | null>;
  destroy(): void;
}
export interface GpuAdapter {
  readonly info?: { readonly vendor: string; readonly architecture: string; readonly description: string };
  readonly limits: { readonly maxTextureDimension2D: number };
  requestDevice(descriptor?: { requiredLimits?: Record<string, number> }): Promise<GpuDevice>;
}
export interface Gpu {
  requestAdapter(options?: {
    powerPreference?: 'high-performance' | 'low-power';
  }): Promise<GpuAdapter | null>;
}

/** The browser's WebGPU entry point, or undefined where it offers none. */
export function navigatorGpu(): Gpu | undefined {
  const nav = globalThis.navigator as (Navigator & { gpu?: Gpu }) | undefined;
  return nav?.gpu;
}

/** An adapter's name (vendor, architecture, description): what its kept measurements are stored under. */
export function adapterName(adapter: GpuAdapter): string {
  const info = adapter.info;
  return info
    ? [info.vendor, info.architecture, info.description].filter(Boolean).join(' ')
    : 'WebGPU adapter';
}
