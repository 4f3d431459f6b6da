// Preset registry (in the spirit of rapier's testbed: each demo case registers itself by id).
// A preset is a complete set of control values; the controls module reads and writes exactly this shape.

const PI = Math.PI;

/** The boundary conditions of the paper's section 5. */
const paperBoundary = {
  start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [1, 2, 3], velocity: [1, 1, 1] },
  end: { rotation: [PI / 6, PI / 3, PI / 2], position: [8, 10, 12], angularVelocity: [2, 1, 1], velocity: [1, 5, 3] },
};

const registry = new Map();

/** Registers a preset; later registrations with the same id replace earlier ones. */
export function registerPreset(preset) {
  registry.set(preset.id, Object.freeze(preset));
}

export function presets() {
  return [...registry.values()];
}

export function preset(id) {
  return registry.get(id) ?? null;
}

export const defaultPresetId = 'paper-fig-3';

registerPreset({
  id: 'paper-fig-2',
  name: 'paper fig. 2: cube, minimum acceleration',
  note: 'Section 5: a = b = c = 2, m = 12, so G = 4I (the paper’s m/24). Relaxation (solid) and projection (translucent), as in figure 2.',
  values: {
    kind: 'minimum-acceleration',
    method: 'compare',
    bodyMode: 'box-paper',
    box: [2, 2, 2],
    mass: 12,
    inertia: [4, 4, 4],
    ...paperBoundary,
    samples: 201,
  },
});

registerPreset({
  id: 'paper-fig-3',
  name: 'paper fig. 3: slab, geodesic',
  note: 'Section 5: a = c = 2, b = 10, m = 12, so G = diag(52, 4, 52). The paper saw “no noticeable difference”; the readout gives the largest angle.',
  values: {
    kind: 'geodesic',
    method: 'compare',
    bodyMode: 'box-paper',
    box: [2, 10, 2],
    mass: 12,
    inertia: [52, 4, 52],
    ...paperBoundary,
    samples: 201,
  },
});

registerPreset({
  id: 'long-slab',
  name: 'long slab, geodesic',
  note: 'A 0.5 × 14 × 1 bar, G ≈ diag(197, 1.25, 196): so anisotropic that the projection strays far from the true geodesic, costs clearly more, and nears singular (see σmin).',
  values: {
    kind: 'geodesic',
    method: 'compare',
    bodyMode: 'box-physical',
    box: [0.5, 14, 1],
    mass: 12,
    inertia: [197, 1.25, 196.25],
    start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [0, 0, 0], velocity: [0, 0, 0] },
    end: { rotation: [1.2, 0.4, 2.1], position: [10, 6, 4], angularVelocity: [0, 0, 0], velocity: [0, 0, 0] },
    samples: 201,
  },
});

registerPreset({
  id: 'large-rotation',
  name: 'large rotation (2.9 rad), geodesic',
  note: 'A relative rotation of 2.9 rad, close to the half turn, on the paper’s slab: the projection drifts furthest from the true geodesic here.',
  values: {
    kind: 'geodesic',
    method: 'compare',
    bodyMode: 'box-paper',
    box: [2, 10, 2],
    mass: 12,
    inertia: [52, 4, 52],
    start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [0, 0, 0], velocity: [0, 0, 0] },
    end: { rotation: [1.5, 2.0, 1.5], position: [6, 8, 6], angularVelocity: [0, 0, 0], velocity: [0, 0, 0] },
    samples: 201,
  },
});

registerPreset({
  id: 'spinning-cube',
  name: 'spinning cube, minimum acceleration',
  note: 'A cube with strong boundary spins about z: the cheapest minimum-acceleration motion goes the long way round (branch readout), the projection the short way.',
  values: {
    kind: 'minimum-acceleration',
    method: 'compare',
    bodyMode: 'box-physical',
    box: [2, 2, 2],
    mass: 12,
    inertia: [8, 8, 8],
    start: { rotation: [0, 0, 0], position: [0, 0, 0], angularVelocity: [0, 0, 6], velocity: [2, 0, 0] },
    end: { rotation: [0, 0, 2.5], position: [6, 6, 0], angularVelocity: [0, 0, 6], velocity: [0, 2, 0] },
    samples: 201,
  },
});
