/**
 * The baseline the app is measured against: a minimal, hand-written single-shader Mandelbrot in raw WebGL2,
 * one draw, escape-time loop and a simple color — what a tutorial would write.
 */
const VERTEX = `#version 300 es
in vec2 p;
void main() { gl_Position = vec4(p, 0.0, 1.0); }`;

const FRAGMENT = `#version 300 es
precision highp float;
uniform vec2 center;
uniform float pixel;
uniform vec2 size;
uniform int maxIter;
out vec4 color;
void main() {
  vec2 c = center + (gl_FragCoord.xy - 0.5 * size) * pixel;
  vec2 z = vec2(0.0);
  int n = 0;
  for (; n < maxIter; n++) {
    z = vec2(z.x * z.x - z.y * z.y, 2.0 * z.x * z.y) + c;
    if (dot(z, z) > 4.0) break;
  }
  float t = n == maxIter ? 0.0 : float(n) / float(maxIter);
  color = vec4(sqrt(t), t, 0.5 * t, 1.0);
}`;

export class MinimalMandelbrot {
  readonly #gl: WebGL2RenderingContext;
  readonly #program: WebGLProgram;

  constructor(readonly canvas: HTMLCanvasElement) {
    const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
    if (!gl) throw new Error('no WebGL2');
    this.#gl = gl;
    const program = gl.createProgram()!;
    for (const [type, source] of [
      [gl.VERTEX_SHADER, VERTEX],
      [gl.FRAGMENT_SHADER, FRAGMENT],
    ] as const) {
      const shader = gl.createShader(type)!;
      gl.shaderSource(shader, source);
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS))
        throw new Error(gl.getShaderInfoLog(shader) ?? 'compile');
      gl.attachShader(program, shader);
    }
    gl.bindAttribLocation(program, 0, 'p');
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS))
      throw new Error(gl.getProgramInfoLog(program) ?? 'link');
    this.#program = program;
    const buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 3, -1, -1, 3]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
  }

  /** One full-resolution draw; returns milliseconds until the GPU finished it. */
  render(width: number, height: number, center: [number, number], scale: number, maxIter: number): number {
    const gl = this.#gl;
    this.canvas.width = width;
    this.canvas.height = height;
    gl.viewport(0, 0, width, height);
    gl.useProgram(this.#program);
    gl.uniform2f(gl.getUniformLocation(this.#program, 'center'), center[0], center[1]);
    gl.uniform1f(gl.getUniformLocation(this.#program, 'pixel'), scale / height);
    gl.uniform2f(gl.getUniformLocation(this.#program, 'size'), width, height);
    gl.uniform1i(gl.getUniformLocation(this.#program, 'maxIter'), maxIter);
    const start = performance.now();
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    return performance.now() - start;
  }
}
