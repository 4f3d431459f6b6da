/**
 * Every error se3-motion throws. `message` is `field: reason`, as the CLI prints it.
 * `field` is the dotted path in the problem (e.g. `end.rotation`), `code` one of
 * `invalid-input`, `unsupported`, `not-converged`, `not-initialized`; a
 * `not-converged` error also has `iterations` and `residual`.
 */
export class Se3MotionError extends Error {
  constructor(message, { field, code, iterations, residual } = {}) {
    super(message);
    this.name = 'Se3MotionError';
    this.field = field;
    this.code = code;
    if (iterations !== undefined) this.iterations = iterations;
    if (residual !== undefined) this.residual = residual;
  }
}
