// The plotted series, computed from a motion's sample buffers (no DOM, no three.js: unit-tested under Node).

const TWO_PI = 2 * Math.PI;

/**
 * σ(t) on one continuous branch: the logarithm jumps by 2π along σ's direction when the angle passes π;
 * σ + 2πk·σ/‖σ‖ (k ∈ ℤ) is the same rotation, and we take the one nearest the previous sample.
 */
export function continuousSigma(rotationVectors) {
  const n = rotationVectors.length / 3;
  const out = [new Float64Array(n), new Float64Array(n), new Float64Array(n)];
  let prev = null;
  for (let k = 0; k < n; k++) {
    const s = [rotationVectors[3 * k], rotationVectors[3 * k + 1], rotationVectors[3 * k + 2]];
    const angle = Math.hypot(...s);
    let best = s;
    if (prev && angle > 1e-9) {
      let bestDistance = Infinity;
      for (let j = -2; j <= 2; j++) {
        const scale = (angle + j * TWO_PI) / angle;
        const c = s.map((v) => v * scale);
        const d = Math.hypot(c[0] - prev[0], c[1] - prev[1], c[2] - prev[2]);
        if (d < bestDistance) {
          bestDistance = d;
          best = c;
        }
      }
    }
    prev = best;
    for (let i = 0; i < 3; i++) out[i][k] = best[i];
  }
  return out;
}

export function omegaNorm(motion) {
  const w = motion.angularVelocities;
  const n = w.length / 3;
  const out = new Float64Array(n);
  for (let k = 0; k < n; k++) out[k] = Math.hypot(w[3 * k], w[3 * k + 1], w[3 * k + 2]);
  return out;
}

/** ωᵀGω + m‖ḋ‖² per sample (G diagonal in the body frame, ω in the body frame). */
export function energyDensity(motion, inertia, mass) {
  const w = motion.angularVelocities;
  const v = motion.velocities;
  const n = w.length / 3;
  const out = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const rot = inertia[0] * w[3 * k] ** 2 + inertia[1] * w[3 * k + 1] ** 2 + inertia[2] * w[3 * k + 2] ** 2;
    out[k] = rot + mass * (v[3 * k] ** 2 + v[3 * k + 1] ** 2 + v[3 * k + 2] ** 2);
  }
  return out;
}
