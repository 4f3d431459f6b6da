// Principal inertia of a solid box and its inverse, for the panel's readout and for drawing a body given by its
// inertia. (The solver receives the body itself; these only display and draw it.)

/** G of an a × b × c box of mass m: m/divisor·(b² + c², a² + c², a² + b²); divisor 12 is physical, 24 the paper's §5. */
export function boxInertia([a, b, c], mass, divisor = 12) {
  const k = mass / divisor;
  return [k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b)];
}

/**
 * The physical box (m/12) with inertia G and mass m: a² = 6(Gyy + Gzz − Gxx)/m and so on. Null when G breaks the
 * triangle inequality (no rigid body has it) or the numbers are not positive.
 */
export function equivalentBox([gx, gy, gz], mass) {
  if (![gx, gy, gz, mass].every((v) => Number.isFinite(v) && v > 0)) return null;
  const squares = [gy + gz - gx, gx + gz - gy, gx + gy - gz].map((s) => (6 * s) / mass);
  if (squares.some((s) => s < 0)) return null;
  // A flat body (one side 0) is still drawable: give it a sliver of thickness.
  const largest = Math.sqrt(Math.max(...squares));
  return squares.map((s) => Math.max(Math.sqrt(s), largest * 0.01));
}
