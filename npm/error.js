/**
 * Every error se3-motion throws. `message` is `field: reason`, as the CLI prints it.
 * `field` is the dotted path in the problem (e.g. `end.rotation`), `code` one of
 * `invalid-input`, `unsupported`, `not-converged`, `not-initialized`; a
 * `not-converged` error also has `iterations` and `residual`, and a failed
 * `init` has the underlying error as `cause`.
 */
export class Se3MotionError extends Error {
  constructor(message, { field, code, iterations, residual, cause } = {}) {
    super(message, cause === undefined ? undefined : { cause });
    this.field = field;
    this.code = code;
    if (iterations !== undefined) this.iterations = iterations;
    if (residual !== undefined) this.residual = residual;
  }
}

// On the prototype, as Error's own `name` is: an error's own enumerable keys are its data.
Object.defineProperty(Se3MotionError.prototype, 'name', { value: 'Se3MotionError', writable: true, configurable: true });

/** Where an `init` input points, for the message of a failed load. */
function origin(input) {
  if (typeof input === 'string') return input;
  if (input instanceof URL) return input.href;
  if (typeof Request !== 'undefined' && input instanceof Request) return input.url;
  if (typeof Response !== 'undefined' && input instanceof Response) return `a Response from ${input.url || 'an unknown URL'} (status ${input.status})`;
  return 'the given source';
}

/** The error of a load of the wasm from `source` that failed with `error` (kept as `cause`). */
export function loadFailure(source, error, advice = '') {
  const reason = error instanceof Error ? error.message : String(error);
  return new Se3MotionError(`init: could not load the WebAssembly module from ${origin(source)}: ${reason}${advice}`, {
    field: 'init',
    code: 'not-initialized',
    cause: error,
  });
}
