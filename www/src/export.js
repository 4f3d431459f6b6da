// Export of the current motion: JSON in the result format (as the CLI prints it), CSV with one row per
// sample, the problem itself, and a glTF binary of the animated body (GLTFExporter + an AnimationClip whose
// keyframes are the solver's samples, so any glTF viewer replays the exact motion, in real time: one unit of
// the problem's time is one second).
import * as THREE from 'three';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import { colourOf } from './motion-view.js';

const ARRAY_FIELDS = ['times', 'poses', 'positions', 'quaternions', 'rotationVectors', 'angularVelocities', 'velocities'];

/** The result as plain JSON: typed arrays become arrays, every scalar field is kept. */
export function motionToJson(motion) {
  const out = {};
  for (const [key, value] of Object.entries(motion)) {
    out[key] = ArrayBuffer.isView(value) ? Array.from(value) : value;
  }
  for (const key of ARRAY_FIELDS) if (!(key in out)) out[key] = [];
  return JSON.stringify(out);
}

export const CSV_COLUMNS = [
  't',
  'px', 'py', 'pz',
  'qx', 'qy', 'qz', 'qw',
  'sigma_x', 'sigma_y', 'sigma_z',
  'omega_x', 'omega_y', 'omega_z',
  'vx', 'vy', 'vz',
];

/** One row per sample: time, position, quaternion [x,y,z,w], rotation vector, body angular velocity, velocity. */
export function motionToCsv(motion) {
  const n = motion.times.length;
  const lines = [CSV_COLUMNS.join(',')];
  const take = (array, stride, k) => Array.from(array.subarray(stride * k, stride * k + stride));
  for (let k = 0; k < n; k++) {
    lines.push(
      [
        motion.times[k],
        ...take(motion.positions, 3, k),
        ...take(motion.quaternions, 4, k),
        ...take(motion.rotationVectors, 3, k),
        ...take(motion.angularVelocities, 3, k),
        ...take(motion.velocities, 3, k),
      ].join(','),
    );
  }
  return `${lines.join('\n')}\n`;
}

/** The animated body as a .glb: a box a × b × c with the face square, animated by the samples. */
export function motionToGlb(motion, dims) {
  const scene = new THREE.Scene();
  const body = new THREE.Group();
  body.name = 'body';
  const box = new THREE.Mesh(
    new THREE.BoxGeometry(...dims),
    new THREE.MeshStandardMaterial({ color: colourOf(motion.method), roughness: 0.45, metalness: 0.05 }),
  );
  box.name = 'parallelepiped';
  const side = 0.32 * Math.min(dims[0], dims[1]);
  const square = new THREE.Mesh(new THREE.PlaneGeometry(side, side), new THREE.MeshStandardMaterial({ color: 0x15181d }));
  square.name = 'face-square';
  square.position.set(dims[0] * 0.22, dims[1] * 0.22, dims[2] / 2 + Math.max(...dims) * 0.002);
  body.add(box, square);
  // The demo is z-up, glTF 2.0 is y-up: a root node turns z into y (a pose's (x, y, z) is (x, z, −y) there),
  // so that viewers show the body standing as it does here. The animation stays on the body, in z-up terms.
  const root = new THREE.Group();
  root.name = 'z-up';
  root.rotation.x = -Math.PI / 2;
  root.add(body);
  scene.add(root);

  const n = motion.times.length;
  const times = Float32Array.from(motion.times);
  // glTF interpolates quaternions linearly (normalized): keep consecutive keys in one hemisphere.
  const quaternions = Float32Array.from(motion.quaternions);
  for (let k = 1; k < n; k++) {
    let dot = 0;
    for (let i = 0; i < 4; i++) dot += quaternions[4 * k + i] * quaternions[4 * k - 4 + i];
    if (dot < 0) for (let i = 0; i < 4; i++) quaternions[4 * k + i] *= -1;
  }
  const clip = new THREE.AnimationClip(`${motion.kind} (${motion.method})`, 1, [
    new THREE.VectorKeyframeTrack('body.position', times, Float32Array.from(motion.positions)),
    new THREE.QuaternionKeyframeTrack('body.quaternion', times, quaternions),
  ]);
  return new Promise((resolve, reject) => {
    new GLTFExporter().parse(scene, resolve, reject, { binary: true, animations: [clip] });
  });
}

export function download(name, data, type) {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const link = document.createElement('a');
  link.href = url;
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
