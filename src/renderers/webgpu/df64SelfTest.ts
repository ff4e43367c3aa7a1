import {
  cdfAdd,
  cdfSqr,
  df64Add,
  df64Mul,
  splitDouble,
  type ComplexDf64,
  type Df64,
} from '../../precision/df64/arithmetic.ts';
import { assemble, type AssembledProgram } from '../../shaders/assemble.ts';
import { chunkLibraries } from '../../shaders/library.ts';
import { storedDf64Check, storeDf64Check, type Df64Check } from '../df64Check.ts';
import {
  adapterName,
  BUFFER_COPY_DST,
  BUFFER_COPY_SRC,
  BUFFER_MAP_READ,
  BUFFER_STORAGE,
  BUFFER_UNIFORM,
  MAP_READ,
  navigatorGpu,
  type GpuAdapter,
  type GpuComputePipeline,
  type GpuDevice,
} from './gpuTypes.ts';
import { packUniforms, uniformLayout } from './uniformLayout.ts';

/**
 * The df64 self-test of a WebGPU adapter: one tiny compute pass (`shaders/complex/df64SelfTest.wgsl`, the
 * renderer's own df64 chunk) runs two-sum, quick-two-sum, Dekker's two-product and square, the df64 add and
 * multiply and a chain of df64 steps z² + c on fixed cases, and the results are compared with their exact
 * values: the error terms of the transforms from exact double arithmetic, the df64 operations from the CPU
 * mirror (`precision/df64/arithmetic.ts`, one float32 rounding per operation). Equal means equal as numbers
 * (+0 and −0 alike, a sign of zero is no lost error term), bit for bit otherwise.
 */

/** The results of one case, in the shader's order: each operation and its float32 components. */
export const DF64_OPERATIONS = [
  ['twoSum', 2],
  ['twoProd', 2],
  ['twoSqr', 2],
  ['quickTwoSum', 2],
  ['df64Add', 2],
  ['df64Mul', 2],
  ['a df64 multiply-add chain (z² + c)', 4],
] as const;

/** Steps of the chain (`CHAIN_STEPS` in the shader). */
const CHAIN_STEPS = 24;

export interface Df64Case {
  /** float32 values, |a| ≥ |b| (quick-two-sum's condition) */
  readonly a: number;
  readonly b: number;
  /** df64 values; (x, y) is also the chain's c, a point whose orbit stays bounded for the chain's steps */
  readonly x: Df64;
  readonly y: Df64;
}

const f = Math.fround;

/** Inputs whose error terms are all nonzero: a compiler that folds them gives 0 and fails. */
export const DF64_CASES: readonly Df64Case[] = [
  [1 / 3, 1e-9, -0.7436438870371587, 0.131825904205312],
  [Math.PI, -Math.E * 2 ** -13, 0.2925755, -0.0149977],
  [-1.7822332509696361, 3.3e-8, -0.1011, 0.9563],
  [12345.678, -0.0001234, -1.7822332509696361, 1.1e-12],
  [Math.SQRT2, 0.7071067811865476 / 3, 0.25 + 1e-9, -3.7e-10],
].map(([a, b, x, y]) => ({ a: f(a!), b: f(b!), x: splitDouble(x!), y: splitDouble(y!) }));

/** A float32 value's pair (hi, lo) = (fround(v), v − hi) of an exact double `v` (|lo| is a float32). */
const exactPair = (v: number): Df64 => [f(v), v - f(v)];

/** The exact results of one case, as float32 values in the shader's order. */
export function df64Expected(c: Df64Case): number[] {
  const c2: ComplexDf64 = [c.x, c.y];
  let z = c2;
  for (let n = 0; n < CHAIN_STEPS; n++) z = cdfAdd(cdfSqr(z), c2);
  return [
    ...exactPair(c.a + c.b),
    ...exactPair(c.a * c.b),
    ...exactPair(c.a * c.a),
    ...exactPair(c.a + c.b),
    ...df64Add(c.x, c.y),
    ...df64Mul(c.x, c.y),
    ...z[0],
    ...z[1],
  ];
}

/** The cases as the shader reads them: two vec4f each. */
export function df64CaseData(cases: readonly Df64Case[] = DF64_CASES): Float32Array {
  return Float32Array.from(cases.flatMap((c) => [c.a, c.b, 0, 0, ...c.x, ...c.y]));
}

/** Compares the read-back results (four vec4f a case) with the exact ones; the first operation that differs fails. */
export function judgeDf64(results: Float32Array, cases: readonly Df64Case[] = DF64_CASES): Df64Check {
  const show = (v: readonly number[]) => `(${v.map((x) => x.toPrecision(9)).join(', ')})`;
  // operation by operation over all cases: the most basic transform that fails is named
  let at = 0;
  for (const [name, width] of DF64_OPERATIONS) {
    for (const [k, c] of cases.entries()) {
      const expected = df64Expected(c).slice(at, at + width);
      const got = [...results.subarray(16 * k + at, 16 * k + at + width)];
      if (got.some((v, i) => v !== expected[i]))
        return {
          passed: false,
          failed: name,
          detail: `case ${k + 1}: got ${show(got)}, expected ${show(expected)}`,
        };
    }
    at += width;
  }
  return { passed: true };
}

/** The self-test's compute module: the df64 chunk and the test's entry point, nothing else. */
export function df64SelfTestProgram(): AssembledProgram {
  return assemble(chunkLibraries.wgsl, {
    language: 'wgsl',
    parts: [{ chunks: ['complex/df64SelfTest'], uniforms: { d_one: 1 } }],
  });
}

/** Runs the self-test on a device (a few hundred floats: one dispatch, one read-back). */
export async function runDf64SelfTest(device: GpuDevice): Promise<Df64Check> {
  const program = df64SelfTestProgram();
  const layout = uniformLayout(program.uniformDecls ?? []);
  device.pushErrorScope('validation');
  let pipeline: GpuComputePipeline;
  try {
    const module = device.createShaderModule({ code: program.source });
    pipeline = await device.createComputePipelineAsync({
      layout: 'auto',
      compute: { module, entryPoint: 'selfTest' },
    });
  } catch (error) {
    await device.popErrorScope();
    throw error;
  }
  const data = df64CaseData();
  const resultBytes = DF64_CASES.length * 4 * 16;
  const uniforms = device.createBuffer({ size: layout.size, usage: BUFFER_UNIFORM | BUFFER_COPY_DST });
  const inputs = device.createBuffer({ size: data.byteLength, usage: BUFFER_STORAGE | BUFFER_COPY_DST });
  const outputs = device.createBuffer({ size: resultBytes, usage: BUFFER_STORAGE | BUFFER_COPY_SRC });
  const readback = device.createBuffer({ size: resultBytes, usage: BUFFER_MAP_READ | BUFFER_COPY_DST });
  try {
    // d_one is 1 at run time only: the compiler cannot fold the products with it
    device.queue.writeBuffer(
      uniforms,
      0,
      packUniforms(layout, { ...program.uniforms, u_imageSize: [1, 1], u_tileOrigin: [0, 0] }),
    );
    device.queue.writeBuffer(inputs, 0, data.buffer as ArrayBuffer);
    const group = device.createBindGroup({
      layout: pipeline.getBindGroupLayout(0),
      entries: [uniforms, inputs, outputs].map((buffer, binding) => ({ binding, resource: { buffer } })),
    });
    const encoder = device.createCommandEncoder();
    const pass = encoder.beginComputePass();
    pass.setPipeline(pipeline);
    pass.setBindGroup(0, group);
    pass.dispatchWorkgroups(DF64_CASES.length);
    pass.end();
    encoder.copyBufferToBuffer(outputs, 0, readback, 0, resultBytes);
    device.queue.submit([encoder.finish()]);
    const error = await device.popErrorScope();
    if (error) throw new Error(`df64 self-test: ${error.message}`);
    await readback.mapAsync(MAP_READ);
    const results = new Float32Array(readback.getMappedRange().slice(0));
    readback.unmap();
    return judgeDf64(results);
  } finally {
    for (const buffer of [uniforms, inputs, outputs, readback]) buffer.destroy();
  }
}

const running = new Map<string, Promise<Df64Check>>();

/**
 * The verdict on an adapter: kept (this page's or stored under its name), else the self-test run on
 * `device` (or a device of its own) and kept. Once an adapter, never again on a float32 frame.
 */
export function adapterDf64Check(adapter: GpuAdapter, device?: GpuDevice): Promise<Df64Check> {
  const key = adapterName(adapter);
  const kept = storedDf64Check(key);
  if (kept) return Promise.resolve(kept);
  let run = running.get(key);
  if (!run) {
    run = (async () => {
      const start = performance.now();
      const own = device ? undefined : await adapter.requestDevice();
      try {
        const check = await runDf64SelfTest(device ?? own!);
        performance.measure('chaos:df64-self-test', { start });
        storeDf64Check(key, check);
        return check;
      } finally {
        own?.destroy();
      }
    })().finally(() => running.delete(key));
    running.set(key, run);
  }
  return run;
}

/** The verdict on the adapter the WebGPU renderer would get; undefined where the browser offers none. */
export async function checkedDf64(): Promise<Df64Check | undefined> {
  const adapter = (await navigatorGpu()?.requestAdapter({ powerPreference: 'high-performance' })) ?? null;
  return adapter ? adapterDf64Check(adapter) : undefined;
}
