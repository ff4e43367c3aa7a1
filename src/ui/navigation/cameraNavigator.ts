import * as THREE from 'three';
import { FlyControls } from 'three/examples/jsm/controls/FlyControls.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { setParam } from '../../document/commands.ts';
import { rayMarchSchema, type Camera } from '../../renderMethods/rayMarch.ts';
import type { Navigator, NavigatorContext, NavigatorFactory } from './types.ts';

/**
 * Camera navigation for ray-marched scenes, with three.js's controls doing the camera math: OrbitControls
 * (drag to orbit, right-drag or two fingers to pan, wheel or pinch to dolly) and, toggled with `V`,
 * FlyControls (WASD to move, R/F up and down, Q/E roll, drag to look; Shift slows down). Every move is a
 * `set render.camera` command on the store, coalesced per gesture so one drag is one undo step, and an
 * outside change of the camera (undo, a loaded URL) moves the controls back to the document.
 */
export type CameraMode = 'orbit' | 'fly';

export interface CameraNavigator extends Navigator {
  readonly mode: CameraMode;
  setMode(mode: CameraMode): void;
}

/** Pause after which a new wheel tick or key press starts a new undo step. */
const GESTURE_GAP_MS = 400;

function documentCamera(ctx: NavigatorContext): Camera | undefined {
  const render = ctx.store.document.keyframes[ctx.keyframeIndex()]?.render;
  if (!render || render.method !== 'rayMarch') return undefined;
  return rayMarchSchema.parse(render).camera;
}

const round = (v: number): number => Math.round(v * 1e9) / 1e9;
const tuple = (v: THREE.Vector3): [number, number, number] => [round(v.x), round(v.y), round(v.z)];

export const createCameraNavigator: NavigatorFactory = (ctx) => createNavigator(ctx);

export function createNavigator(ctx: NavigatorContext): CameraNavigator {
  const camera = new THREE.PerspectiveCamera();
  const target = new THREE.Vector3();
  let orbit: OrbitControls;
  const orbitUp = new THREE.Vector3();
  const fly = new FlyControls(camera, ctx.element);
  fly.dragToLook = true;
  fly.disconnect();
  let mode: CameraMode = 'orbit';
  let gesture = 0;
  let lastMove = -Infinity;
  let active = false;
  let syncing = false;
  let frame = 0;
  let settleTimer: ReturnType<typeof setTimeout> | undefined;
  let flyClock = performance.now();
  const origin = {};

  /** Puts the three.js camera where the document says. */
  const sync = (): void => {
    const c = documentCamera(ctx);
    if (!c) return;
    syncing = true;
    camera.position.set(...c.position);
    camera.up.set(...c.up).normalize();
    target.set(...c.target);
    camera.lookAt(target);
    const size = ctx.viewSize();
    camera.fov = c.fov;
    camera.aspect = size.width / Math.max(1, size.height);
    camera.updateProjectionMatrix();
    // OrbitControls takes its orbit axis from camera.up when it is made: a new up needs new controls.
    if (!camera.up.equals(orbitUp)) {
      detachOrbit();
      orbit = makeOrbit();
    }
    orbit.target.copy(target);
    // update() reports a change; it is the document's own camera, not a move to commit.
    orbit.update();
    syncing = false;
  };

  /** Writes the three.js camera back into the document as one step of the current gesture. */
  const commit = (): void => {
    const c = documentCamera(ctx);
    if (!c || syncing) return;
    const now = performance.now();
    if (!active && now - lastMove > GESTURE_GAP_MS) gesture++;
    lastMove = now;
    const forward = new THREE.Vector3();
    camera.getWorldDirection(forward);
    let aim: THREE.Vector3;
    let up: THREE.Vector3;
    if (mode === 'orbit') {
      aim = orbit.target.clone();
      up = camera.up.clone();
    } else {
      // Flying keeps the focus distance and takes the camera's own (possibly rolled) up vector.
      const distance = Math.max(1e-6, target.distanceTo(camera.position) || 1);
      aim = camera.position.clone().addScaledVector(forward, distance);
      up = new THREE.Vector3(0, 1, 0).applyQuaternion(camera.quaternion);
      target.copy(aim);
    }
    const next: Camera = { position: tuple(camera.position), target: tuple(aim), up: tuple(up), fov: c.fov };
    try {
      ctx.store.dispatch(setParam(ctx.keyframeIndex(), 'render', 'camera', next), {
        history: 'coalesce',
        coalesceKey: `camera:${gesture}`,
        origin,
      });
    } catch {
      // A degenerate camera (target on the position, up along the view) is not a valid document: skip it.
      sync();
    }
    ctx.moving();
    clearTimeout(settleTimer);
    settleTimer = setTimeout(() => {
      if (!active) ctx.settled();
    }, 150);
  };

  const onStart = (): void => {
    if (performance.now() - lastMove > GESTURE_GAP_MS) gesture++;
    active = true;
    ctx.moving();
  };
  const onEnd = (): void => {
    active = false;
    lastMove = performance.now();
    clearTimeout(settleTimer);
    settleTimer = setTimeout(() => ctx.settled(), 150);
  };
  function makeOrbit(): OrbitControls {
    const controls = new OrbitControls(camera, ctx.element);
    orbitUp.copy(camera.up);
    controls.enabled = mode === 'orbit';
    controls.addEventListener('start', onStart);
    controls.addEventListener('change', commit);
    controls.addEventListener('end', onEnd);
    return controls;
  }
  function detachOrbit(): void {
    orbit.removeEventListener('start', onStart);
    orbit.removeEventListener('change', commit);
    orbit.removeEventListener('end', onEnd);
    orbit.dispose();
  }
  orbit = makeOrbit();

  // FlyControls moves the camera in update(); run it every frame while flying, commit when it moved.
  const flyFrame = (now: number): void => {
    const before = camera.matrixWorld.clone();
    const distance = Math.max(1e-3, target.distanceTo(camera.position));
    fly.movementSpeed = distance * 0.6;
    fly.rollSpeed = 0.8;
    fly.update(Math.min(0.1, (now - flyClock) / 1000));
    flyClock = now;
    camera.updateMatrixWorld();
    if (!camera.matrixWorld.equals(before)) commit();
    frame = requestAnimationFrame(flyFrame);
  };

  const setMode = (next: CameraMode): void => {
    if (next === mode) return;
    mode = next;
    ctx.element.dataset.cameraMode = mode;
    if (mode === 'fly') {
      orbit.enabled = false;
      fly.connect(ctx.element);
      flyClock = performance.now();
      frame = requestAnimationFrame(flyFrame);
    } else {
      cancelAnimationFrame(frame);
      fly.disconnect();
      orbit.enabled = true;
      sync();
    }
  };

  const onKey = (event: KeyboardEvent): void => {
    if (event.target instanceof HTMLInputElement || event.target instanceof HTMLTextAreaElement) return;
    if (event.key === 'v' || event.key === 'V') setMode(mode === 'orbit' ? 'fly' : 'orbit');
  };
  window.addEventListener('keydown', onKey);

  const unsubscribe = ctx.store.subscribe((change) => {
    if (change.origin !== origin) sync();
  });

  ctx.element.dataset.cameraMode = mode;
  ctx.element.style.touchAction = 'none';
  sync();

  return {
    get mode() {
      return mode;
    },
    setMode,
    detach() {
      cancelAnimationFrame(frame);
      clearTimeout(settleTimer);
      window.removeEventListener('keydown', onKey);
      unsubscribe();
      detachOrbit();
      fly.dispose();
      delete ctx.element.dataset.cameraMode;
    },
  };
}
