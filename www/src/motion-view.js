// Draws solved motions: the moving body (one per method in compare mode, the second translucent as in the
// paper's figures 2 and 3), start and end ghosts, the centroid's path, and a strip of frames like figure 4.
import * as THREE from 'three';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { BodyView } from './body-mesh.js';

/** One colour per method, used by the bodies, the plots and the legend. */
export const METHOD_COLOURS = {
  relaxation: 0xf29e4c,
  projection: 0x4cc3ff,
  'closed-form': 0x7bd88f,
};
export const colourOf = (method) => METHOD_COLOURS[method] ?? 0xf29e4c;
export const cssColourOf = (method) => `#${colourOf(method).toString(16).padStart(6, '0')}`;

const solidStyle = (method) => ({ color: colourOf(method), opacity: 1, star: true });
const translucentStyle = (method) => ({ color: colourOf(method), opacity: 0.34, edges: colourOf(method), star: true, shadow: false });
const ghostStyle = { color: 0xdfe6ef, opacity: 0.13, edges: 0xb8c4d4, square: 0x9aa7b8, star: false, shadow: false };

const q0 = new THREE.Quaternion();
const q1 = new THREE.Quaternion();
const p0 = new THREE.Vector3();
const p1 = new THREE.Vector3();
const unitScale = new THREE.Vector3(1, 1, 1);

/** The pose at time t in [0, 1], between the motion's samples (slerp/lerp between neighbours, for display). */
export function poseAt(motion, t, target = new THREE.Matrix4()) {
  const n = motion.times.length;
  const u = Math.min(Math.max(t, 0), 1) * (n - 1);
  const k = Math.min(Math.floor(u), n - 2);
  const f = u - k;
  const q = motion.quaternions;
  const d = motion.positions;
  q0.set(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
  q1.set(q[4 * k + 4], q[4 * k + 5], q[4 * k + 6], q[4 * k + 7]);
  q0.slerp(q1, f); // three's slerp takes the short arc, so a sign flip between samples is harmless
  p0.set(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
  p1.set(d[3 * k + 3], d[3 * k + 4], d[3 * k + 5]);
  p0.lerp(p1, f);
  return target.compose(p0, q0, unitScale);
}

export function createMotionView(stage) {
  const root = new THREE.Group();
  stage.world.add(root);

  const ghosts = [new BodyView(ghostStyle), new BodyView(ghostStyle)];
  ghosts.forEach((g) => root.add(g.group));

  let bodies = []; // one per drawn motion
  let strip = []; // snapshots
  let motions = [];
  let dims = [1, 1, 1];
  let stripFrames = 0;
  let time = 0;

  const pathMaterial = new LineMaterial({ linewidth: 2.5, vertexColors: true, transparent: true, opacity: 0.95, worldUnits: false });
  const path = new Line2(new LineGeometry(), pathMaterial);
  path.visible = false;
  root.add(path);
  stage.onResize((w, h) => pathMaterial.resolution.set(w, h));

  const matrix = new THREE.Matrix4();

  function rebuildBodies() {
    bodies.forEach((b) => {
      root.remove(b.group);
      b.dispose();
    });
    bodies = motions.map((m, i) => new BodyView(i === 0 ? solidStyle(m.method) : translucentStyle(m.method)));
    bodies.forEach((b) => {
      b.setSize(dims);
      root.add(b.group);
    });
  }

  function rebuildStrip() {
    strip.forEach((b) => {
      root.remove(b.group);
      b.dispose();
    });
    strip = [];
    if (stripFrames < 2) return;
    motions.forEach((m, i) => {
      for (let j = 0; j < stripFrames; j++) {
        const style = i === 0 ? { ...solidStyle(m.method), star: true } : translucentStyle(m.method);
        const view = new BodyView(style);
        view.motionIndex = i;
        view.time = j / (stripFrames - 1);
        view.setSize(dims);
        strip.push(view);
        root.add(view.group);
      }
    });
  }

  function updatePath() {
    const primary = motions[0];
    if (!primary) {
      path.visible = false;
      return;
    }
    const n = primary.times.length;
    // Relative to the first sample: single precision would round positions near 1e15 to 1e8.
    const [x0, y0, z0] = primary.positions;
    const positions = new Float32Array(3 * n);
    const colours = new Float32Array(3 * n);
    const from = new THREE.Color(0x8ab4ff);
    const to = new THREE.Color(0xff8a8a);
    const c = new THREE.Color();
    for (let k = 0; k < n; k++) {
      positions[3 * k] = primary.positions[3 * k] - x0;
      positions[3 * k + 1] = primary.positions[3 * k + 1] - y0;
      positions[3 * k + 2] = primary.positions[3 * k + 2] - z0;
      c.lerpColors(from, to, k / (n - 1));
      colours.set([c.r, c.g, c.b], 3 * k);
    }
    // LineGeometry keeps its buffer sizes: a new one when the sample count changes.
    path.geometry.dispose();
    path.geometry = new LineGeometry();
    path.geometry.setPositions(positions);
    path.geometry.setColors(colours);
    path.computeLineDistances();
    path.position.set(x0, y0, z0);
    path.visible = true;
  }

  function place() {
    bodies.forEach((b, i) => b.setMatrix(poseAt(motions[i], time, matrix)));
    strip.forEach((s) => s.setMatrix(poseAt(motions[s.motionIndex], s.time, matrix)));
    stage.invalidate();
  }

  return {
    /** Draws these motions (first solid, others translucent); the last good ones stay until replaced. */
    setMotions(next, nextDims) {
      const methodsChanged = next.length !== motions.length || next.some((m, i) => m.method !== motions[i].method);
      const dimsChanged = nextDims.some((v, i) => v !== dims[i]);
      motions = next;
      dims = [...nextDims];
      if (methodsChanged) {
        rebuildBodies();
        rebuildStrip();
      } else if (dimsChanged) {
        bodies.forEach((b) => b.setSize(dims));
        strip.forEach((b) => b.setSize(dims));
      }
      ghosts.forEach((g) => g.setSize(dims));
      ghosts[0].setMatrix(poseAt(motions[0], 0, matrix));
      ghosts[1].setMatrix(poseAt(motions[0], 1, matrix));
      updatePath();
      place();
    },
    setTime(t) {
      time = t;
      place();
    },
    setStrip(frames) {
      stripFrames = frames;
      rebuildStrip();
      place();
    },
    /** World bounding box of everything the motion sweeps (path plus the body's reach). */
    bounds() {
      const box = new THREE.Box3();
      const reach = Math.hypot(...dims) / 2;
      for (const m of motions) {
        for (let k = 0; k < m.positions.length; k += 3) {
          box.expandByPoint(p0.set(m.positions[k], m.positions[k + 1], m.positions[k + 2]));
        }
      }
      if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
      // Not widened to the world origin: a motion far from it would shrink to a dot.
      return box.expandByScalar(Math.max(reach, 0.5));
    },
    /**
     * Where each drawn body is on the screen at each of `times`: for every motion, the page rectangles
     * ({ left, top, right, bottom } in CSS pixels) bounding the projected corners of its box.
     */
    screenBoxes(times) {
      root.updateWorldMatrix(true, false);
      stage.camera.updateMatrixWorld();
      const canvas = stage.renderer.domElement.getBoundingClientRect();
      const corner = new THREE.Vector3();
      return motions.map((m) =>
        times.map((t) => {
          poseAt(m, t, matrix).premultiply(root.matrixWorld);
          const rect = { left: Infinity, top: Infinity, right: -Infinity, bottom: -Infinity };
          for (let i = 0; i < 8; i++) {
            corner.set(((i & 1) - 0.5) * dims[0], (((i >> 1) & 1) - 0.5) * dims[1], (((i >> 2) & 1) - 0.5) * dims[2]);
            corner.applyMatrix4(matrix).project(stage.camera);
            const x = canvas.left + ((corner.x + 1) / 2) * canvas.width;
            const y = canvas.top + ((1 - corner.y) / 2) * canvas.height;
            rect.left = Math.min(rect.left, x);
            rect.right = Math.max(rect.right, x);
            rect.top = Math.min(rect.top, y);
            rect.bottom = Math.max(rect.bottom, y);
          }
          return rect;
        }),
      );
    },
    /** The box dimensions drawn, for the glTF export. */
    get dims() {
      return dims;
    },
  };
}
