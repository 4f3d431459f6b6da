// The control panel: built from a schema, read into a parameter object, and able to show a message beside any
// field. Numbers are typed as text (so that any input, even "abc", reaches validation and gets a message), and
// every number field can be scrubbed by dragging it sideways, so that each change re-solves while dragging.
import { presets } from './presets.js';
import { boxInertia, equivalentBox } from './inertia.js';

const KINDS = [
  ['geodesic', 'geodesic (min. energy)'],
  ['minimum-acceleration', 'minimum acceleration'],
];
const METHODS = [
  ['compare', 'compare relax. + proj.'],
  ['relaxation', 'relaxation (§4.1)'],
  ['projection', 'projection (§4.2)'],
  ['closed-form', 'closed form (G = αI or two equal moments)'],
  ['auto', 'auto'],
];
// The problem's `branch`: absent (the cheaper way round), or one way only (the projection
// turns the short way only).
const BRANCHES = [
  ['cheaper', 'the cheaper'],
  ['short', 'short'],
  ['long', 'long (not the projection)'],
];
const BODY_MODES = [
  ['box-physical', 'box, m/12 (physical)'],
  ['box-paper', 'box, m/24 (paper §5)'],
  ['inertia', 'inertia G (advanced)'],
];

const VECTORS = [
  ['rotation', 'rotation σ', 'rad', 0.01],
  ['position', 'position d', '', 0.05],
  ['angularVelocity', 'ang. velocity ω (body)', 'rad/s', 0.05],
  ['velocity', 'velocity ḋ', '', 0.05],
];

/** Beyond this many samples the panel says that edits get slow (each one re-solves and redraws every sample). */
const SLOW_SAMPLES = 10000;

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** Parses one number field; NaN for anything that is not a plain decimal number. */
export function parseNumber(text) {
  const trimmed = String(text).trim();
  return NUMBER.test(trimmed) ? Number(trimmed) : NaN;
}

function format(value) {
  if (!Number.isFinite(value)) return String(value);
  const rounded = Math.abs(value) >= 1000 ? value.toFixed(1) : Number(value.toPrecision(6)).toString();
  return rounded;
}

function el(tag, attrs = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') node.className = value;
    else if (key === 'text') node.textContent = value;
    else node.setAttribute(key, value === true ? '' : value);
  }
  for (const child of [].concat(children)) if (child) node.append(child);
  return node;
}

/**
 * Makes a text number input scrubbable: drag sideways to change it by `step` per pixel (Shift: ×10, Alt: ×0.1);
 * a click or tap without a drag focuses it for typing. Arrow keys step it too. Each change fires an `input`
 * event. On touch, style.css gives the field `touch-action: pan-y`: a vertical swipe scrolls the panel (the
 * browser then cancels the pointer, which must not focus the field and pop up the keyboard), a sideways one
 * reaches here and scrubs.
 */
function scrubbable(input, step) {
  let start = null;
  input.addEventListener('pointerdown', (event) => {
    if (document.activeElement === input || event.button !== 0) return;
    event.preventDefault();
    start = { x: event.clientX, value: parseNumber(input.value), moved: false, id: event.pointerId };
    input.setPointerCapture(event.pointerId);
  });
  input.addEventListener('pointermove', (event) => {
    if (!start || event.pointerId !== start.id) return;
    const dx = event.clientX - start.x;
    if (!start.moved && Math.abs(dx) < 3) return;
    start.moved = true;
    if (!Number.isFinite(start.value)) return;
    const scale = event.shiftKey ? 10 : event.altKey ? 0.1 : 1;
    setAndFire(input, start.value + dx * step * scale);
  });
  const end = (event, cancelled) => {
    if (!start || event.pointerId !== start.id) return;
    const moved = start.moved;
    start = null;
    if (moved) input.dispatchEvent(new Event('change', { bubbles: true }));
    else if (!cancelled) {
      input.focus();
      input.select();
    }
  };
  input.addEventListener('pointerup', (event) => end(event, false));
  input.addEventListener('pointercancel', (event) => end(event, true));
  input.addEventListener('keydown', (event) => {
    if (event.key !== 'ArrowUp' && event.key !== 'ArrowDown') return;
    const value = parseNumber(input.value);
    if (!Number.isFinite(value)) return;
    event.preventDefault();
    const scale = event.shiftKey ? 10 : event.altKey ? 0.1 : 1;
    // An integer field steps by whole numbers: Alt's tenth would be rounded away.
    const by = input.dataset.integer !== undefined ? Math.max(1, Math.round(step * scale)) : step * scale;
    setAndFire(input, value + (event.key === 'ArrowUp' ? 1 : -1) * by);
  });
}

function setAndFire(input, value) {
  if (input.dataset.integer !== undefined) input.value = String(Math.round(value));
  else {
    // One decimal more than the step, for Alt's tenth of it.
    const decimals = Math.max(0, -Math.floor(Math.log10(parseFloat(input.dataset.step) || 1)) + 1);
    input.value = String(Number(value.toFixed(Math.min(decimals, 6))));
  }
  input.dispatchEvent(new Event('input', { bubbles: true }));
}

/**
 * Builds the panel into `form`. `onChange()` is called on every edit (including every slider step while dragging),
 * `onPreset(id)` when a preset is chosen, `onAction(name)` for the buttons (export-json, export-csv, ...).
 */
export function createControls(form, { onChange, onPreset, onAction }) {
  const inputs = new Map(); // id -> input element
  const messages = new Map(); // id -> message element
  const groupOf = new Map(); // id -> field path in the problem format

  function message(id) {
    const node = el('div', { class: 'field-message', id: `${id}-message`, 'data-testid': `message-${id}`, role: 'alert' });
    messages.set(id, node);
    return node;
  }

  function select(id, label, options, path) {
    const input = el(
      'select',
      { id, name: id, 'data-testid': id },
      options.map(([value, text]) => el('option', { value, text })),
    );
    inputs.set(id, input);
    groupOf.set(id, path);
    return el('div', { class: 'field' }, [el('label', { for: id, text: label }), input, message(id)]);
  }

  function numberInput(id, path, step, aria, describedBy = `${id}-message`, integer = false) {
    const input = el('input', {
      id,
      name: id,
      type: 'text',
      inputmode: 'decimal',
      spellcheck: 'false',
      class: 'num',
      'data-testid': id,
      'data-step': String(step),
      'data-integer': integer ? '' : undefined,
      'aria-label': aria,
      'aria-describedby': describedBy,
    });
    scrubbable(input, step);
    inputs.set(id, input);
    groupOf.set(id, path);
    return input;
  }

  /** A scalar with a slider and a text box kept in step. */
  function scalar(id, label, path, { min, max, step, unit = '', integer = false }) {
    const text = numberInput(id, path, step, label, `${id}-message`, integer);
    const slider = el('input', { type: 'range', min, max, step, id: `${id}-slider`, 'aria-label': `${label} slider`, 'data-testid': `${id}-slider` });
    slider.addEventListener('input', () => {
      text.value = slider.value;
      text.dispatchEvent(new Event('input', { bubbles: true }));
    });
    text.addEventListener('input', () => {
      const value = parseNumber(text.value);
      if (Number.isFinite(value)) slider.value = String(value);
    });
    text.syncSlider = () => {
      const value = parseNumber(text.value);
      if (Number.isFinite(value)) slider.value = String(value);
    };
    return el('div', { class: 'field scalar' }, [
      el('label', { for: id, text: label }),
      el('div', { class: 'scalar-row' }, [slider, text, unit ? el('span', { class: 'unit', text: unit }) : null]),
      message(id),
    ]);
  }

  function vector(prefix, key, label, unit, step) {
    const id = `${prefix}-${key}`;
    const path = `${prefix}.${key}`;
    const parts = ['x', 'y', 'z'].map((axis, i) => numberInput(`${id}-${i}`, path, step, `${prefix} ${label} ${axis}`, `${id}-message`));
    // One message per vector: the library reports errors per vector (e.g. "end.rotation: ...").
    for (let i = 0; i < 3; i++) messages.set(`${id}-${i}`, null);
    const msg = message(id);
    groupOf.set(id, path);
    return el('div', { class: 'field vector' }, [
      el('label', { for: `${id}-0`, text: unit ? `${label} [${unit}]` : label }),
      el('div', { class: 'vector-row' }, parts),
      msg,
    ]);
  }

  // --- layout -----------------------------------------------------------------------------------------------
  const presetSelect = el(
    'select',
    { id: 'preset', 'data-testid': 'preset' },
    [el('option', { value: '', text: 'custom' }), ...presets().map((p) => el('option', { value: p.id, text: p.name }))],
  );
  const presetNote = el('p', { class: 'note', id: 'preset-note' });
  presetSelect.addEventListener('change', () => presetSelect.value && onPreset(presetSelect.value));

  const inertiaReadout = el('output', { id: 'inertia-readout', 'data-testid': 'inertia-readout', class: 'derived' });

  const boxFields = el('div', { class: 'box-fields' }, [
    scalar('box-a', 'a (along x)', 'body.box', { min: 0.1, max: 16, step: 0.05 }),
    scalar('box-b', 'b (along y)', 'body.box', { min: 0.1, max: 16, step: 0.05 }),
    scalar('box-c', 'c (along z)', 'body.box', { min: 0.1, max: 16, step: 0.05 }),
  ]);
  const inertiaFields = el('div', { class: 'inertia-fields' }, [
    scalar('inertia-x', 'Gxx', 'body.inertia', { min: 0.1, max: 400, step: 0.1 }),
    scalar('inertia-y', 'Gyy', 'body.inertia', { min: 0.1, max: 400, step: 0.1 }),
    scalar('inertia-z', 'Gzz', 'body.inertia', { min: 0.1, max: 400, step: 0.1 }),
  ]);

  const samplesNote = el('p', {
    class: 'note',
    id: 'samples-note',
    'data-testid': 'samples-note',
    hidden: true,
    text: `Above ${SLOW_SAMPLES.toLocaleString('en')} samples every edit re-solves and redraws them all: edits and drags get slow.`,
  });
  const syncSamplesNote = () => {
    samplesNote.hidden = !(num('samples') > SLOW_SAMPLES);
  };

  const endpoint = (prefix, title) =>
    el('fieldset', { class: 'endpoint' }, [
      el('legend', { text: title }),
      ...VECTORS.map(([key, label, unit, step]) => vector(prefix, key, label, unit, step)),
    ]);

  const button = (name, text, title) => {
    const node = el('button', { type: 'button', 'data-action': name, 'data-testid': `action-${name}`, title, text });
    node.addEventListener('click', () => onAction(name));
    return node;
  };

  const exportButtons = [
    button('export-json', 'JSON', 'the result format, as the CLI prints it'),
    button('export-csv', 'CSV', 'one row per sample'),
    button('export-gltf', 'glTF', 'the animated body (.glb, GLTFExporter + AnimationClip), y-up as glTF wants'),
    button('export-problem', 'problem', 'the problem JSON, for the CLI or solve()'),
  ];
  const exportNote = el('p', { class: 'note', id: 'export-note', 'data-testid': 'export-note' });

  form.append(
    el('fieldset', {}, [
      el('legend', { text: 'Preset' }),
      el('div', { class: 'field' }, [el('label', { for: 'preset', text: 'case' }), presetSelect]),
      presetNote,
    ]),
    el('fieldset', {}, [
      el('legend', { text: 'Motion' }),
      select('kind', 'kind', KINDS, 'kind'),
      select('method', 'method', METHODS, 'method'),
      select('branch', 'way round', BRANCHES, 'branch'),
      scalar('samples', 'samples', 'samples', { min: 2, max: 2001, step: 1, integer: true }),
      samplesNote,
    ]),
    el('fieldset', {}, [
      el('legend', { text: 'Body' }),
      select('body-mode', 'model', BODY_MODES, 'body'),
      boxFields,
      inertiaFields,
      scalar('mass', 'mass m', 'body.mass', { min: 0.1, max: 100, step: 0.1 }),
      el('div', { class: 'field' }, [el('label', { for: 'inertia-readout', text: 'G' }), inertiaReadout]),
    ]),
    endpoint('start', 'Start, t = 0'),
    endpoint('end', 'End, t = 1'),
    el('fieldset', {}, [
      el('legend', { text: 'Export the current motion' }),
      el('div', { class: 'buttons' }, exportButtons),
      exportNote,
    ]),
  );


  const bodyMode = inputs.get('body-mode');
  function syncBodyMode() {
    const direct = bodyMode.value === 'inertia';
    boxFields.hidden = direct;
    inertiaFields.hidden = !direct;
  }

  /** Writes a value; numbers show rounded but keep their exact value until the text is edited. */
  function setValue(id, value) {
    const input = inputs.get(id);
    if (typeof value === 'number') {
      input.value = format(value);
      input.dataset.exact = String(value);
      input.dataset.shown = input.value;
    } else input.value = value;
    input.syncSlider?.();
  }

  // Switching to the advanced mode starts from the inertia the box had, so the body is the same until edited.
  let previousMode = bodyMode.value;
  function switchBodyMode() {
    if (bodyMode.value === 'inertia' && previousMode !== 'inertia') {
      const box = ['a', 'b', 'c'].map((a) => num(`box-${a}`));
      const g = boxInertia(box, num('mass'), previousMode === 'box-paper' ? 24 : 12);
      if (g.every(Number.isFinite)) {
        g.forEach((v, i) => setValue(`inertia-${'xyz'[i]}`, v));
      }
    }
    previousMode = bodyMode.value;
    syncBodyMode();
  }

  // A geodesic is fixed by its end poses: the boundary velocities are minimum acceleration's alone, so their
  // fields are disabled (and neither checked nor sent) for a geodesic.
  const VELOCITY_KEYS = ['angularVelocity', 'velocity'];
  function syncKind() {
    const geodesic = inputs.get('kind').value === 'geodesic';
    for (const prefix of ['start', 'end']) {
      for (const key of VELOCITY_KEYS) {
        for (let i = 0; i < 3; i++) {
          const input = inputs.get(`${prefix}-${key}-${i}`);
          input.disabled = geodesic;
          input.title = geodesic ? 'used by minimum-acceleration motions only: a geodesic is fixed by its end poses' : '';
        }
      }
    }
  }

  form.addEventListener('input', (event) => {
    if (event.target === presetSelect) return;
    if (event.target === bodyMode) switchBodyMode();
    if (event.target === inputs.get('kind')) syncKind();
    if (event.target === inputs.get('samples')) syncSamplesNote();
    presetSelect.value = '';
    presetNote.textContent = '';
    onChange();
  });
  form.addEventListener('submit', (event) => event.preventDefault());

  // --- reading ------------------------------------------------------------------------------------------------
  // A preset's exact value (e.g. π/6) is kept while its field shows the rounded text; typing replaces it.
  const num = (id) => {
    const input = inputs.get(id);
    if (input.dataset.exact !== undefined && input.value === input.dataset.shown) return Number(input.dataset.exact);
    return parseNumber(input.value);
  };
  const vec = (id) => [0, 1, 2].map((i) => num(`${id}-${i}`));

  /** Field ids whose text is not a number, with a message. */
  function syntaxErrors(params) {
    const errors = [];
    const check = (ids, messageId, label) => {
      const bad = ids.filter((id) => !Number.isFinite(num(id)));
      if (bad.length) {
        const shown = bad.map((id) => JSON.stringify(inputs.get(id).value.trim())).join(', ');
        errors.push({ id: messageId, inputs: bad, message: `${label}: expected a finite number, got ${shown}` });
      }
    };
    if (params.bodyMode === 'inertia') for (const a of ['x', 'y', 'z']) check([`inertia-${a}`], `inertia-${a}`, 'body.inertia');
    else for (const a of ['a', 'b', 'c']) check([`box-${a}`], `box-${a}`, 'body.box');
    if (params.bodyMode === 'box-paper' && errors.length === 0 && !params.box.every((v) => v > 0)) {
      // In the paper's convention the panel computes G itself from the box and the mass, so the package never
      // sees them as such: check them here, with the package's wording.
      const index = params.box.findIndex((v) => !(v > 0));
      const bad = `box-${'abc'[index]}`;
      errors.push({ id: bad, inputs: [bad], message: `body.box[${index}]: must be positive, got ${params.box[index]}` });
    }
    check(['mass'], 'mass', 'body.mass');
    if (params.bodyMode === 'box-paper' && errors.length === 0 && !(params.mass > 0)) {
      errors.push({ id: 'mass', message: `body.mass: must be positive, got ${params.mass}` });
    }
    check(['samples'], 'samples', 'samples');
    for (const prefix of ['start', 'end']) {
      for (const [key] of VECTORS) {
        if (params.kind === 'geodesic' && VELOCITY_KEYS.includes(key)) continue;
        const id = `${prefix}-${key}`;
        check([0, 1, 2].map((i) => `${id}-${i}`), id, `${prefix}.${key}`);
      }
    }
    return errors;
  }

  /** The panel as a parameter object (the preset shape), plus any syntax errors. */
  function read() {
    const params = {
      kind: inputs.get('kind').value,
      method: inputs.get('method').value,
      branch: inputs.get('branch').value,
      bodyMode: bodyMode.value,
      box: ['a', 'b', 'c'].map((a) => num(`box-${a}`)),
      mass: num('mass'),
      inertia: ['x', 'y', 'z'].map((a) => num(`inertia-${a}`)),
      start: Object.fromEntries(VECTORS.map(([key]) => [key, vec(`start-${key}`)])),
      end: Object.fromEntries(VECTORS.map(([key]) => [key, vec(`end-${key}`)])),
      samples: num('samples'),
    };
    return { params, errors: syntaxErrors(params) };
  }

  function write(values) {
    const set = setValue;
    set('kind', values.kind);
    set('method', values.method);
    set('branch', values.branch ?? 'cheaper');
    set('body-mode', values.bodyMode);
    values.box.forEach((v, i) => set(`box-${'abc'[i]}`, v));
    values.inertia.forEach((v, i) => set(`inertia-${'xyz'[i]}`, v));
    set('mass', values.mass);
    set('samples', values.samples);
    for (const prefix of ['start', 'end']) {
      for (const [key] of VECTORS) values[prefix][key].forEach((v, i) => set(`${prefix}-${key}-${i}`, v));
    }
    previousMode = bodyMode.value;
    syncBodyMode();
    syncKind();
    syncSamplesNote();
  }

  function selectPreset(p) {
    presetSelect.value = p ? p.id : '';
    presetNote.textContent = p ? p.note : '';
    if (p) write(p.values);
  }

  // --- messages -----------------------------------------------------------------------------------------------
  function clearErrors() {
    for (const [id, node] of messages) if (node) node.textContent = '';
    for (const input of inputs.values()) {
      input.removeAttribute('aria-invalid');
    }
  }

  /** Shows `[{ id, inputs, message }]` beside the fields. */
  function showErrors(errors) {
    clearErrors();
    for (const error of errors) {
      const node = messages.get(error.id);
      if (node) node.textContent = error.message;
      for (const id of error.inputs ?? [error.id]) inputs.get(id)?.setAttribute('aria-invalid', 'true');
    }
  }

  /**
   * Maps a library error's field path (e.g. "end.rotation", "body.inertia", "samples") onto the panel:
   * the fields that produced it, given how the problem was built from `params`.
   */
  function errorFor(field, text, params) {
    const path = String(field ?? '');
    // A component index, as in "end.rotation[0]" or "body.box[1]", marks just that input.
    const index = Number(path.match(/\[(\d)\]/)?.[1] ?? NaN);
    const pick = (ids) => (index >= 0 && index < ids.length ? [ids[index]] : ids);
    const vectorMatch = path.match(/^(start|end)\.(rotation|quaternion|position|angularVelocity|velocity)/);
    if (vectorMatch) {
      const key = vectorMatch[2] === 'quaternion' ? 'rotation' : vectorMatch[2];
      const id = `${vectorMatch[1]}-${key}`;
      return { id, inputs: pick([0, 1, 2].map((i) => `${id}-${i}`)), message: text };
    }
    if (path.startsWith('body.mass')) return { id: 'mass', message: text };
    const boxIds = ['box-a', 'box-b', 'box-c'];
    // A moment of a box, G_ii = m/k·(s₁² + s₂²), comes from the mass and two sides: blame the factor furthest
    // from 1 (the mass at m = 1e15, the sides at b = 1e300), the one that was most likely just changed.
    const divisor = params.bodyMode === 'box-paper' ? 24 : 12;
    const sidesOf = (i) => (i >= 0 && i < 3 ? [[0, 1, 2].filter((j) => j !== i)] : [[1, 2], [0, 2], [0, 1]]);
    const massIsFurthest = (i) => {
      const squares = Math.max(...sidesOf(i).map((pair) => pair.reduce((sum, j) => sum + params.box[j] ** 2, 0)));
      return Math.abs(Math.log10(params.mass / divisor)) > Math.abs(Math.log10(squares));
    };
    if (path.startsWith('body.inertia') && params.bodyMode === 'box-paper') {
      // The panel computes G from the box (m/24): G_ii comes from the mass and the two other sides.
      const sides = index >= 0 && index < 3 ? [0, 1, 2].filter((i) => i !== index) : [0, 1, 2];
      const names = sides.map((i) => 'abc'[i]);
      const axis = 'xyz'[index];
      const formula = sides.length === 2 ? `G${axis}${axis} = m/24·(${names[0]}² + ${names[1]}²)` : 'G = m/24·(…)';
      if (massIsFurthest(index)) return { id: 'mass', message: `${formula} from the mass m: ${text}` };
      const from = sides.length === 2 ? `${formula} from ${names.join(' and ')}` : 'G from a, b, c';
      return { id: boxIds[sides[0]], inputs: sides.map((i) => boxIds[i]), message: `${from}: ${text}` };
    }
    // The package's own box (m/12): an error on the box as a whole is about its moments, so the mass's too.
    if (path === 'body.box' && params.bodyMode === 'box-physical' && massIsFurthest(-1)) return { id: 'mass', message: text };
    if (path.startsWith('body.box')) {
      const inputsHit = pick(boxIds);
      return { id: inputsHit.length === 1 ? inputsHit[0] : 'box-a', inputs: inputsHit, message: text };
    }
    if (path.startsWith('body.inertia')) {
      const inputsHit = pick(['inertia-x', 'inertia-y', 'inertia-z']);
      return { id: inputsHit.length === 1 ? inputsHit[0] : 'inertia-x', inputs: inputsHit, message: text };
    }
    if (path.startsWith('body')) return { id: 'body-mode', message: text };
    if (path.startsWith('samples')) return { id: 'samples', message: text };
    if (path.startsWith('kind')) return { id: 'kind', message: text };
    if (path.startsWith('branch')) return { id: 'branch', message: text };
    if (path.startsWith('start') || path.startsWith('end')) {
      const id = `${path.split('.')[0]}-rotation`;
      return { id, inputs: [0, 1, 2].map((i) => `${id}-${i}`), message: text };
    }
    // method, mesh, tolerance, or anything else: beside the method, which chose the solver.
    return { id: 'method', message: text };
  }

  /** Shows the inertia that the body model gives (or the equivalent box in the advanced mode). */
  function showInertia(params) {
    const { bodyMode: mode, box, mass, inertia } = params;
    const fmt = (v) => {
      if (!Number.isFinite(v)) return '—';
      // Exponent notation far from 1: 8.667e+16, not 86670000000000000.
      if (v !== 0 && (Math.abs(v) >= 1e6 || Math.abs(v) < 1e-3)) return v.toExponential(3).replace(/\.?0+e/, 'e');
      return Number(v.toPrecision(4)).toString();
    };
    if (mode === 'inertia') {
      const eq = equivalentBox(inertia, mass);
      inertiaReadout.textContent = `diag(${inertia.map(fmt).join(', ')}); box ${eq ? eq.map(fmt).join(' × ') : '—'}`;
    } else {
      const g = boxInertia(box, mass, mode === 'box-paper' ? 24 : 12);
      inertiaReadout.textContent = `diag(${g.map(fmt).join(', ')})`;
    }
  }

  /** Enables the export buttons, or disables them (while the panel shows an error), with a note under them. */
  function setExports(enabled, note) {
    for (const node of exportButtons) node.disabled = !enabled;
    exportNote.textContent = note;
  }

  syncBodyMode();
  syncKind();
  return { read, write, selectPreset, showErrors, clearErrors, errorFor, showInertia, setExports, inputs };
}
