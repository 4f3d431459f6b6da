// Compare mode: how far apart two motions' rotations get. The angle between R₁ and R₂ is the angle of R₁ᵀR₂,
// computed from unit quaternions as 2·atan2(‖vec(q₁* q₂)‖, |scalar(q₁* q₂)|): accurate near 0, where acos of
// the dot product loses half the digits, and indifferent to the sign of either quaternion.
export function angleBetweenQuaternions(a, i, b, j) {
  const [x1, y1, z1, w1] = [a[i], a[i + 1], a[i + 2], a[i + 3]];
  const [x2, y2, z2, w2] = [b[j], b[j + 1], b[j + 2], b[j + 3]];
  // q = conj(q1) * q2
  const w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2;
  const x = w1 * x2 - x1 * w2 - y1 * z2 + z1 * y2;
  const y = w1 * y2 + x1 * z2 - y1 * w2 - z1 * x2;
  const z = w1 * z2 - x1 * y2 + y1 * x2 - z1 * w2;
  return 2 * Math.atan2(Math.hypot(x, y, z), Math.abs(w));
}

/** The largest rotation angle between two motions sampled at the same times, and where it occurs. */
export function largestAngle(first, second) {
  const n = Math.min(first.times.length, second.times.length);
  let max = 0;
  let at = 0;
  for (let k = 0; k < n; k++) {
    const angle = angleBetweenQuaternions(first.quaternions, 4 * k, second.quaternions, 4 * k);
    if (angle > max) {
      max = angle;
      at = first.times[k];
    }
  }
  return { angle: max, at };
}

/**
 * The times on which compare mode looks for the largest angle, whatever the samples drawn: at 2 samples the two
 * motions meet only at their ends, where they agree.
 */
export const COMPARE_SAMPLES = 201;

/**
 * The largest angle between the first two entries' motions ({ problem, motion }) on COMPARE_SAMPLES times: the
 * motions themselves when they have that many samples, else the same problems solved again with that many
 * (`solve` is the package's). When such a solve fails, the drawn samples, flagged `atSamples`.
 */
export function denseLargestAngle([first, second], solve) {
  const dense = (entry) =>
    entry.motion.times.length === COMPARE_SAMPLES ? entry.motion : solve({ ...entry.problem, samples: COMPARE_SAMPLES });
  try {
    return { ...largestAngle(dense(first), dense(second)), samples: COMPARE_SAMPLES, atSamples: false };
  } catch {
    return { ...largestAngle(first.motion, second.motion), samples: first.motion.times.length, atSamples: true };
  }
}
