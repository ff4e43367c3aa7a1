import * as THREE from 'three';
import { RenderAborted, throwIfAborted } from '../../core/work.ts';
import type { ShaderPart } from '../../plugins/types.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import type { AccumulateOptions } from '../renderer.ts';
import { fitCanvas, passTarget, type PassHost } from './passes.ts';
import { sceneProgram } from './sceneProgram.ts';

/**
 * Progressive anti-aliasing for ray-marched scenes: the first sample is the pixel centre (the fast preview
 * while the camera moves), then jittered samples (R2 low-discrepancy sequence) are averaged on the GPU in
 * float targets, running mean mix(mean, sample, 1/(k+1)), and the mean is shown after each sample. Each
 * sample is its own draw and the loop waits for the GPU between samples, so a cancel (the view moved) takes
 * effect after at most one sample and never leaves queued work in front of the next preview.
 */

const VERTEX = `in vec2 position;
out vec2 v_uv;
void main() { v_uv = 0.5 * position + 0.5; gl_Position = vec4(position, 0.0, 1.0); }
`;

const BLEND = `precision highp float;
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_mean;
uniform sampler2D u_sample;
uniform float u_weight;
void main() {
  vec4 next = texture(u_sample, v_uv);
  // The first sample replaces the mean outright: a reused target may hold anything, and NaN·0 is NaN.
  fragColor = u_weight >= 1.0 ? next : mix(texture(u_mean, v_uv), next, u_weight);
}
`;

const COPY = `precision highp float;
in vec2 v_uv;
out vec4 fragColor;
uniform sampler2D u_image;
void main() { fragColor = vec4(texture(u_image, v_uv).rgb, 1.0); }
`;

/** Sub-pixel offset of sample k in (−0.5, 0.5)², sample 0 at the centre (Roberts' R2 sequence). */
export function sampleJitter(k: number): [number, number] {
  if (k === 0) return [0, 0];
  const g = 1.324717957244746; // the plastic number
  const x = (0.5 + k / g) % 1;
  const y = (0.5 + k / (g * g)) % 1;
  return [x - 0.5, y - 0.5];
}

/** The same scene with the ray marcher's sample offset replaced (same program, other uniform). */
export function jitteredScene(spec: SceneSpec, jitter: readonly [number, number]): SceneSpec {
  if (!spec.program) return spec;
  const withJitter = (parts: readonly ShaderPart[]) =>
    parts.map((part) =>
      'r_jitter' in part.uniforms ? { ...part, uniforms: { ...part.uniforms, r_jitter: [...jitter] } } : part,
    );
  return { ...spec, program: { color: withJitter(spec.program.color), raw: spec.program.raw } };
}

export class Accumulator {
  readonly #gl: PassHost;
  readonly #blend: THREE.RawShaderMaterial;
  readonly #copy: THREE.RawShaderMaterial;
  #targets: THREE.WebGLRenderTarget[] = [];

  constructor(gl: PassHost) {
    this.#gl = gl;
    const material = (fragmentShader: string, uniforms: Record<string, THREE.IUniform>) =>
      new THREE.RawShaderMaterial({
        glslVersion: THREE.GLSL3,
        vertexShader: VERTEX,
        fragmentShader,
        uniforms,
        depthTest: false,
        depthWrite: false,
      });
    this.#blend = material(BLEND, {
      u_mean: { value: null },
      u_sample: { value: null },
      u_weight: { value: 1 },
    });
    this.#copy = material(COPY, { u_image: { value: null } });
  }

  /** Renders `samples` jittered passes of the scene into the canvas, showing the running mean. */
  async render(spec: SceneSpec, opts: AccumulateOptions): Promise<number> {
    const [sample, meanA, meanB] = this.#ensureTargets(spec.width, spec.height);
    let mean = meanA!;
    let spare = meanB!;
    fitCanvas(this.#gl.three, spec.width, spec.height);
    for (let k = 0; k < opts.samples; k++) {
      throwIfAborted(opts.signal);
      this.#gl.drawScene(spec, sceneProgram(jitteredScene(spec, sampleJitter(k)), 'color'), sample!);
      this.#blend.uniforms.u_mean!.value = mean.texture;
      this.#blend.uniforms.u_sample!.value = sample!.texture;
      this.#blend.uniforms.u_weight!.value = 1 / (k + 1);
      this.#pass(this.#blend, spare, spec);
      [mean, spare] = [spare, mean];
      this.#copy.uniforms.u_image!.value = mean.texture;
      this.#pass(this.#copy, null, spec);
      await this.#gl.finish();
      if (this.#gl.contextLost) throw new RenderAborted();
      opts.onSample?.(k + 1);
    }
    return opts.samples;
  }

  #pass(material: THREE.RawShaderMaterial, target: THREE.WebGLRenderTarget | null, spec: SceneSpec): void {
    this.#gl.drawPass(material, target, { x: 0, y: 0, width: spec.width, height: spec.height });
  }

  #ensureTargets(width: number, height: number): THREE.WebGLRenderTarget[] {
    const current = this.#targets[0];
    if (!current || current.width !== width || current.height !== height) {
      for (const t of this.#targets) t.dispose();
      const make = () => passTarget(width, height, THREE.FloatType);
      this.#targets = [make(), make(), make()];
    }
    return this.#targets;
  }

  dispose(): void {
    for (const t of this.#targets) t.dispose();
    this.#blend.dispose();
    this.#copy.dispose();
  }
}
