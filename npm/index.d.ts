// Types of the se3-motion npm package. Equation numbers refer to Belta & Kumar,
// "On the Computation of Rigid Body Motion".

/** Any typed array of numbers; read element by element, like a plain array. */
export type NumberArray =
  | Float64Array
  | Float32Array
  | Int32Array
  | Uint32Array
  | Int16Array
  | Uint16Array
  | Int8Array
  | Uint8Array
  | Uint8ClampedArray;
/** A three.js `Vector3` (or any object with `isVector3: true`), read as [x, y, z]. */
export interface Vector3Like {
  readonly isVector3: true;
  readonly x: number;
  readonly y: number;
  readonly z: number;
}
/** A three.js `Quaternion` (or any object with `isQuaternion: true`), read as [x, y, z, w]. */
export interface QuaternionLike {
  readonly isQuaternion: true;
  readonly x: number;
  readonly y: number;
  readonly z: number;
  readonly w: number;
}
/**
 * Three numbers: a plain array (a tuple or any `number[]`), a typed array, or a three.js
 * `Vector3`; the length is checked at run time, so that computed arrays need no cast.
 */
export type Vector3 = readonly [number, number, number] | readonly number[] | NumberArray | Vector3Like;
/** A quaternion [x, y, z, w]: four numbers, as {@link Vector3}, or a three.js `Quaternion`. */
export type Quaternion =
  | readonly [number, number, number, number]
  | readonly number[]
  | NumberArray
  | QuaternionLike;
/** An optional field may also be given as `null` or `undefined`: both mean absent. */
type Absent = null | undefined;

/** The functional minimized: kinetic energy (11), or covariant acceleration (19). */
export type Kind = 'geodesic' | 'minimum-acceleration';
/**
 * The method asked for; `auto` (the default) picks the best one that applies. Where
 * its relaxation does not converge (fast boundary spins) and no `branch` is given,
 * it returns the cheapest motion found: the other way round's relaxation or the
 * projection (`Motion.method` and `Motion.branch` say which).
 */
export type MethodOption = 'auto' | 'closed-form' | 'projection' | 'relaxation';
/** The method actually used. */
export type Method = Exclude<MethodOption, 'auto'>;
/** Which way round the rotation turns from start to end. */
export type Branch = 'short' | 'long';
/** Stable codes of {@link Se3MotionError}. */
export type ErrorCode = 'invalid-input' | 'unsupported' | 'not-converged' | 'not-initialized';

/**
 * The rigid body: its principal inertia [Gxx, Gyy, Gzz] and mass, or a solid box
 * a × b × c and its mass (physical moments m(b² + c²)/12, …).
 */
export type Body =
  | { inertia: Vector3; mass: number; box?: Absent }
  | { box: Vector3; mass: number; inertia?: Absent };

/** One end of the motion. The rotation is a rotation vector σ (R = exp(σ̂)) or a quaternion, not both. */
export type Endpoint = (
  | { rotation: Vector3; quaternion?: Absent }
  | { quaternion: Quaternion; rotation?: Absent }
) & {
  /** d, the centroid in the fixed frame. */
  position: Vector3;
  /** ω in the body frame; required for minimum acceleration; for geodesics validated but unused. */
  angularVelocity?: Vector3 | Absent;
  /** ḋ in the fixed frame; required for minimum acceleration; for geodesics validated but unused. */
  velocity?: Vector3 | Absent;
};

/** A problem, in the same JSON format as the native CLI's. Unknown fields are rejected. */
export interface Problem {
  kind: Kind;
  method?: MethodOption | Absent;
  body: Body;
  start: Endpoint;
  end: Endpoint;
  /** Output samples at t_k = k/(samples − 1); an integer, 2 ≤ samples ≤ 100,000; default 101. */
  samples?: number | Absent;
  /** Relaxation: number of mesh points; default: chosen to meet 1e-6 rad at every sample. */
  mesh?: number | Absent;
  /** Relaxation: Newton tolerance on the collocation residual. */
  tolerance?: number | Absent;
  /**
   * Relaxation: the most Newton iterations of each Newton solve (each mesh, branch and
   * continuation step; a continuation step takes at most 12); default 50.
   */
  maxIterations?: number | Absent;
  /**
   * Relaxation: eq. (7) exactly (the default), or the paper's truncated series (25),
   * only to reproduce the paper's figures.
   */
  kinematics?: 'exact' | 'truncated-series' | Absent;
  /**
   * The way round from R(0) to R(1): only that homotopy class. Absent: the cheaper of the two
   * (relaxation, closed form; for G = αI the short one), the short one (projection). The
   * projection does not turn the long way.
   */
  branch?: Branch | Absent;
}

/** The scalar fields of a result (all that {@link solveInto} returns). */
export interface MotionSummary {
  kind: Kind;
  method: Method;
  samples: number;
  /** The minimized functional: E (11) for geodesics, L_a (19) for minimum acceleration. */
  energy: number;
  /** Newton iterations in total over the relaxation's Newton solves (meshes, branches, continuation steps); 0 otherwise. */
  iterations: number;
  /** Final max-norm collocation residual (relaxation); 0 otherwise. */
  residual: number;
  /** Mesh points used (relaxation only). */
  mesh?: number;
  /** The branch of the logarithm followed (closed form and relaxation). */
  branch?: Branch;
  /**
   * Projection only: how far the projection stayed from a pose where its rotation
   * is not unique, the least λmin(tr(P)I − P), P = RᵀM(t)W, over the samples (and
   * between two samples where the pose jumped). It is σ₂ + σ₃ of M(t)W where
   * det M(t)W > 0 and σ₂ − σ₃ where det < 0; at the ends, the sum of W's two smaller
   * entries. Near 0 the body turns fast (|ω| grows as its inverse); at 0 R(t) jumps.
   */
  singularityMargin?: number;
}

/**
 * A solved motion. Every array is sample-major; sample k of `poses` is `poses.subarray(16 * k, 16 * k + 16)`.
 * Each array is a copy with its own (never shared) `ArrayBuffer`: `Float64Array<ArrayBuffer>`, which
 * TypeScript before 5.7 spells `Float64Array` (the package's `types@<5.7` declarations).
 */
export interface Motion extends MotionSummary {
  /** t_k = k/(samples − 1). */
  times: Float64Array<ArrayBuffer>;
  /** 16 per sample: the 4×4 pose, column-major (`new THREE.Matrix4().fromArray(poses, 16 * k)`). */
  poses: Float64Array<ArrayBuffer>;
  /** 3 per sample: d(t_k). */
  positions: Float64Array<ArrayBuffer>;
  /** 4 per sample: R(t_k) as [x, y, z, w], sign-continuous along the motion. */
  quaternions: Float64Array<ArrayBuffer>;
  /** 3 per sample: exponential coordinates σ(t_k), continuous along the motion. */
  rotationVectors: Float64Array<ArrayBuffer>;
  /** 3 per sample: ω(t_k) in the body frame. */
  angularVelocities: Float64Array<ArrayBuffer>;
  /** 3 per sample: ḋ(t_k) in the fixed frame. */
  velocities: Float64Array<ArrayBuffer>;
}

/** What {@link Se3MotionError}'s constructor takes besides the message. */
export interface Se3MotionErrorOptions {
  field: string;
  code: ErrorCode;
  iterations?: number;
  residual?: number;
  /** The underlying error (a failed `init`'s load error). */
  cause?: unknown;
}

/** Every error the package throws. `message` is `field: reason`, as the CLI prints it. */
export class Se3MotionError extends Error {
  constructor(message: string, options: Se3MotionErrorOptions);
  readonly name: 'Se3MotionError';
  /**
   * Where the problem is: the dotted path of the offending field, e.g. `end.rotation` or
   * `body.inertia[2]`; `problem` when the problem itself is not an object or cannot be read;
   * for {@link solveInto}, the buffer's name (`poses`, `times`, …) or `buffers`; `init` when
   * the module is not loaded.
   */
  readonly field: string;
  readonly code: ErrorCode;
  /** `not-converged` only: Newton iterations performed. */
  readonly iterations?: number;
  /** `not-converged` only: the final residual. */
  readonly residual?: number;
}

/** Solves a problem. Throws {@link Se3MotionError} on bad input or when the solver cannot converge. */
export function solve(problem: Problem): Motion;

/**
 * Caller-owned buffers for {@link solveInto}: any of a motion's arrays, each a `Float64Array`
 * of length stride · samples (the strides of {@link Motion}: `times` 1, `poses` 16,
 * `quaternions` 4, the others 3). `null` or `undefined` means not wanted; any other key is an error.
 */
export interface MotionBuffers {
  times?: Float64Array | null;
  poses?: Float64Array | null;
  positions?: Float64Array | null;
  quaternions?: Float64Array | null;
  rotationVectors?: Float64Array | null;
  angularVelocities?: Float64Array | null;
  velocities?: Float64Array | null;
}

/**
 * Solves a problem and writes only the poses into `poses` (length 16 · samples),
 * without allocating result arrays; returns the scalar fields.
 */
export function solveInto(problem: Problem, poses: Float64Array): MotionSummary;
/**
 * Solves a problem and writes the arrays asked for into the caller's buffers (an object
 * literal, see {@link MotionBuffers}), without allocating result arrays; returns the scalar
 * fields. Every buffer is checked, after the problem, before any is written.
 */
export function solveInto(problem: Problem, buffers: MotionBuffers): MotionSummary;

/** The instance type of the global constructor `K` where the environment's types declare it, else `never`. */
type GlobalInstance<K extends string> = typeof globalThis extends { [P in K]: { prototype: infer T } } ? T : never;
/** `WebAssembly.Module` where the environment's types declare it (DOM or Node types), else `never`. */
// `object &`: Module's interface has no members, so on its own it would admit any value.
type WasmModule = typeof globalThis extends { WebAssembly: { Module: { prototype: infer T } } } ? object & T : never;

/**
 * What {@link init} accepts: the .wasm's URL (a string or a `URL`), a `Request`, a `Response`
 * or a promise of one, its bytes, or a compiled `WebAssembly.Module`. Typed without the DOM
 * library, so that the package's types check in Node-only projects too.
 */
export type InitInput =
  | string
  | GlobalInstance<'URL'>
  | GlobalInstance<'Request'>
  | GlobalInstance<'Response'>
  | PromiseLike<GlobalInstance<'Response'>>
  | ArrayBuffer
  | ArrayBufferView
  | WasmModule;

/**
 * Loads the WebAssembly module. Required once in browsers before {@link solve}; idempotent
 * (every call returns the same promise). `input` optionally says where the .wasm is (see
 * {@link InitInput}). In Node the module loads at import and `init` is a no-op, unless the
 * import could not find the .wasm (se3-motion bundled into another file): then
 * `init(input)` loads it, also from a file path.
 */
export function init(input?: InitInput): Promise<void>;
