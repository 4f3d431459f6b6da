// The readout in the corner of the scene: what was solved and what it cost. In compare mode: the largest
// angle between the relaxation and the projection, both energies, both solve times, the relaxation's
// iterations and the projection's nearness-to-singular figure (smallest singular value of M(t)W).
import { cssColourOf } from './motion-view.js';

const fmt = (value, digits = 4) => {
  if (value === null || value === undefined || Number.isNaN(value)) return '—';
  if (typeof value !== 'number') return String(value);
  if (value !== 0 && (Math.abs(value) < 1e-3 || Math.abs(value) >= 1e6)) return value.toExponential(2);
  return Number(value.toPrecision(digits)).toString();
};
const ms = (value) => (value === null || value === undefined ? '—' : `${value < 10 ? value.toFixed(2) : value.toFixed(1)} ms`);

/** What `energy` holds: the minimized functional, E (11) for geodesics, L_a (19) for minimum acceleration. */
export const functionalLabel = (kind) => (kind === 'minimum-acceleration' ? 'accel. L<sub>a</sub> (19)' : 'energy E (11)');
const MARGIN_TITLE =
  'how far the projection stayed from a pose where its rotation is not unique: the least λmin(tr(P)I − P), P = RᵀM(t)W, over the motion; 0 means R(t) jumps';
const functionalTitle = (kind) => (kind === 'minimum-acceleration' ? '∫ aᵀGa + m‖d̈‖² dt, a the covariant acceleration' : '∫ ωᵀGω + m‖ḋ‖² dt');

// Rows marked minor are hidden on a narrow screen until the readout's "more" button shows them (style.css).
function row(label, value, id, title, minor = true) {
  const attributes = `${title ? ` title="${title}"` : ''}${minor ? ' class="minor"' : ''}`;
  return `<tr${attributes}><th>${label}</th><td data-testid="readout-${id}">${value}</td></tr>`;
}

const moreButton = '<button type="button" class="more" data-testid="readout-more" aria-expanded="false">more</button>';

// The result goes beside the button, not in its place, so that it can be pressed again.
const measureRow = () =>
  `<tr class="minor" title="median of many solves of this problem"><th>measured</th><td><button type="button" data-testid="measure">measure</button> <span data-testid="readout-measured"></span></td></tr>`;

/** A method that could not solve the problem in compare mode: the reason in full in the title and the status line. */
const notDrawnRow = (failure) =>
  failure
    ? `<tr title="${failure.message.replaceAll('"', '&quot;')}"><th>not drawn</th><td data-testid="readout-not-drawn">${failure.method}: ${failure.code === 'not-converged' ? 'did not converge' : 'does not apply here'} (see the status line)</td></tr>`
    : '';

export function createReadout(node) {
  let frameCell = null;
  let measureCell = null;

  let expanded = false;
  node.addEventListener('click', (event) => {
    const more = event.target.closest('[data-testid="readout-more"]');
    if (!more) return;
    expanded = !expanded;
    node.classList.toggle('expanded', expanded);
    more.setAttribute('aria-expanded', String(expanded));
    more.textContent = expanded ? 'less' : 'more';
  });

  function render(html) {
    node.innerHTML = html;
    const more = node.querySelector('[data-testid="readout-more"]');
    more?.setAttribute('aria-expanded', String(expanded));
    if (more && expanded) more.textContent = 'less';
    frameCell = node.querySelector('[data-testid="readout-frame-ms"]');
    measureCell = node.querySelector('[data-testid="readout-measured"]');
  }

  return {
    /** One motion; `failure` ({ method, code, message }) names the other method of compare mode when it failed. */
    single(entry, failure = null) {
      const { motion, ms: solveMs } = entry;
      const swatch = `<span class="swatch" style="background:${cssColourOf(motion.method)}"></span>`;
      render(`<table>
        ${row('method', `${swatch}${motion.method}`, 'method', '', false)}
        ${notDrawnRow(failure)}
        ${row('kind', motion.kind, 'kind')}
        ${row(functionalLabel(motion.kind), fmt(motion.energy, 6), 'energy', functionalTitle(motion.kind), false)}
        ${row('branch', motion.branch ?? '—', 'branch', 'short or long way round to the end rotation')}
        ${motion.method === 'relaxation' ? row('iterations', fmt(motion.iterations), 'iterations') + row('residual', fmt(motion.residual), 'residual') + row('mesh', fmt(motion.mesh), 'mesh') : ''}
        ${motion.method === 'projection' ? row('singularity margin', fmt(motion.singularityMargin), 'singularity-margin', MARGIN_TITLE) : ''}
        ${row('samples', motion.times.length, 'samples')}
        ${row('solve', ms(solveMs), 'solve-ms', 'one solve() call, timed in this page', false)}
        ${row('solve + redraw', '—', 'frame-ms', 'solve, scene and plot update, and render submission')}
        ${measureRow()}
      </table>${moreButton}`);
    },
    compare({ relaxation, projection, largest }) {
      const head = (m) => `<span class="swatch${m === 'projection' ? ' translucent' : ''}" style="background:${cssColourOf(m)}"></span>${m}`;
      render(`<table class="compare">
        <tr><th></th><th>${head('relaxation')}</th><th>${head('projection')}</th></tr>
        <tr title="${functionalTitle(relaxation.motion.kind)}"><th>${functionalLabel(relaxation.motion.kind)}</th><td data-testid="readout-energy-relaxation">${fmt(relaxation.motion.energy, 6)}</td><td data-testid="readout-energy-projection">${fmt(projection.motion.energy, 6)}</td></tr>
        <tr><th>solve</th><td data-testid="readout-solve-relaxation">${ms(relaxation.ms)}</td><td data-testid="readout-solve-projection">${ms(projection.ms)}</td></tr>
        <tr class="minor"><th>iterations</th><td data-testid="readout-iterations">${fmt(relaxation.motion.iterations)}</td><td>—</td></tr>
        <tr class="minor" title="${MARGIN_TITLE}"><th>singularity margin</th><td>—</td><td data-testid="readout-singularity-margin">${fmt(projection.motion.singularityMargin)}</td></tr>
        <tr class="minor"><th>branch</th><td data-testid="readout-branch">${relaxation.motion.branch ?? '—'}</td><td>${projection.motion.branch ?? '—'}</td></tr>
      </table>
      <table>
        ${row(largest.atSamples ? 'largest angle at the samples' : 'largest angle', `<b>${fmt(largest.angle, 3)} rad</b> = ${fmt((largest.angle * 180) / Math.PI, 3)}° at t = ${largest.at.toFixed(3)}`, 'largest-angle', largest.atSamples ? 'max over the samples of the angle of R_relaxationᵀ R_projection' : `max of the angle of R_relaxationᵀ R_projection over ${largest.samples} times in [0, 1], whatever the samples drawn`, false)}
        ${row('kind', relaxation.motion.kind, 'kind')}
        ${row('solve + redraw', '—', 'frame-ms', 'both solves, scene and plot update, and render submission')}
        ${measureRow()}
      </table>${moreButton}`);
    },
    frame(value, median, count) {
      if (frameCell) frameCell.textContent = count > 1 ? `${ms(value)} (median ${ms(median)} of ${count})` : ms(value);
    },
    measured(text) {
      if (measureCell) measureCell.textContent = text;
    },
    onMeasure(handler) {
      node.addEventListener('click', (event) => {
        if (event.target.closest('[data-testid="measure"]')) handler();
      });
    },
  };
}
