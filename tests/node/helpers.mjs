// Shared fixtures of the package tests. These files run from a temporary project
// that installed the packed tarball (scripts/test-js.mjs copies them there), so
// `se3-motion` resolves to the installed package; SE3_MOTION_REPO points back at
// the repository for three.js, the examples and the native CLI.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

export const repo = process.env.SE3_MOTION_REPO;
if (!repo) throw new Error('SE3_MOTION_REPO is not set; run these tests through scripts/test-js.mjs');

/** three.js from the repository's node_modules (the package itself has no dependencies). */
export async function three() {
  return import(pathToFileURL(join(repo, 'node_modules', 'three', 'build', 'three.module.js')).href);
}

/** The native CLI built by `cargo build --release --bin se3-motion`. */
export const cli = process.env.SE3_MOTION_CLI ?? join(repo, 'target', 'release', 'se3-motion');

/** The paper's section-5 boundary conditions. */
export function paperBoundary() {
  return {
    start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [1, 2, 3], velocity: [1, 1, 1] },
    end: {
      rotation: [Math.PI / 6, Math.PI / 3, Math.PI / 2],
      position: [8, 10, 12],
      angularVelocity: [2, 1, 1],
      velocity: [1, 5, 3],
    },
  };
}

/** Fig. 2: the cube, G = 4I, m = 12 (the paper's m/24 convention), minimum acceleration. */
export function cubeProblem(extra = {}) {
  return { kind: 'minimum-acceleration', body: { inertia: [4, 4, 4], mass: 12 }, ...paperBoundary(), samples: 101, ...extra };
}

/** Fig. 3: the slab, G = diag(52, 4, 52), m = 12, geodesic. */
export function slabProblem(extra = {}) {
  return { kind: 'geodesic', body: { inertia: [52, 4, 52], mass: 12 }, ...paperBoundary(), samples: 101, ...extra };
}

/** Every method that applies to each paper case, as separate problems. */
export function paperProblems() {
  return [
    ['slab geodesic relaxation', slabProblem({ method: 'relaxation' })],
    ['slab geodesic projection', slabProblem({ method: 'projection' })],
    ['slab geodesic auto', slabProblem()],
    ['cube minimum-acceleration relaxation', cubeProblem({ method: 'relaxation' })],
    ['cube minimum-acceleration projection', cubeProblem({ method: 'projection' })],
    ['cube geodesic closed form', cubeProblem({ kind: 'geodesic', method: 'closed-form' })],
    ['slab minimum-acceleration projection', slabProblem({ kind: 'minimum-acceleration', method: 'projection' })],
  ];
}

/** The example problem files of the repository (written for the CLI), by name. */
export function exampleProblems() {
  return ['paper-fig2-cube.json', 'paper-fig3-slab.json']
    .map((name) => [name, join(repo, 'examples', name)])
    .filter(([, path]) => existsSync(path))
    .map(([name, path]) => [name, JSON.parse(readFileSync(path, 'utf8'))]);
}

export const arrayFields = ['times', 'poses', 'positions', 'quaternions', 'rotationVectors', 'angularVelocities', 'velocities'];
export const strides = { times: 1, poses: 16, positions: 3, quaternions: 4, rotationVectors: 3, angularVelocities: 3, velocities: 3 };

/** Deterministic PRNG (mulberry32), so that a failing fuzz case can be replayed. */
export function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
