// From the panel's parameters to the problem format of the package (issue 2: camelCase JSON).
import { equivalentBox } from './inertia.js';

/** The problem object for `solve()`, with the given method ("compare" is two problems, one per method). */
export function buildProblem(params, method) {
  const { kind, bodyMode, box, mass, inertia, start, end, samples, branch } = params;
  let body;
  if (bodyMode === 'box-physical') body = { box: [...box], mass };
  else if (bodyMode === 'box-paper') {
    // The paper's section 5 writes G with m/24: the same motion as the physical box, energies halved.
    const k = mass / 24;
    const [a, b, c] = box;
    body = { inertia: [k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b)], mass };
  } else body = { inertia: [...inertia], mass };
  // A geodesic is fixed by its end poses; only minimum acceleration takes boundary velocities.
  const endpoint = (e) =>
    kind === 'geodesic'
      ? { rotation: [...e.rotation], position: [...e.position] }
      : { rotation: [...e.rotation], position: [...e.position], angularVelocity: [...e.angularVelocity], velocity: [...e.velocity] };
  const problem = { kind, method, body, start: endpoint(start), end: endpoint(end), samples };
  // "cheaper" is the default: the field left out.
  if (branch === 'short' || branch === 'long') problem.branch = branch;
  return problem;
}

/** The box to draw: the one given, or in the advanced mode the physical box with the given inertia. */
export function drawnBox(params) {
  if (params.bodyMode !== 'inertia') return params.box;
  return equivalentBox(params.inertia, params.mass);
}
