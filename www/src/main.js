// Wires the demo together: panel → problem → the se3-motion package → scene, plots and readout, one frame at
// a time. Edits only mark the problem dirty; the next animation frame solves once and redraws, so dragging a
// slider re-solves on every frame without queueing work.
import '../style.css';
import { createControls } from './controls.js';
import { preset, defaultPresetId } from './presets.js';
import { buildProblem, drawnBox } from './problem.js';
import { boxInertia } from './inertia.js';
import { loadSolver, timedSolve, measure, describeError, solve } from './solver.js';
import { createStage } from './scene.js';
import { createMotionView, cssColourOf } from './motion-view.js';
import { createPlayback } from './playback.js';
import { createPlots } from './plots.js';
import { createReadout } from './readout.js';
import { denseLargestAngle } from './compare.js';
import { createStatus } from './status.js';
import { motionToJson, motionToCsv, motionToGlb, download } from './export.js';

const status = createStatus(document.getElementById('status'), document.getElementById('status-live'));
const query = new URLSearchParams(location.search);

/** Read-only figures for the end-to-end tests and for the curious (window.se3demo in the console). */
const stats = { ready: false, solves: 0, rejected: 0, lastFrameMs: null, frameMs: [], breakdown: {}, motions: [] };
window.se3demo = stats;

function usedInertia(params) {
  if (params.bodyMode === 'inertia') return params.inertia;
  return boxInertia(params.box, params.mass, params.bodyMode === 'box-paper' ? 24 : 12);
}

/**
 * The three.js scene, or, where WebGL is unavailable (blocked, or no GPU and no software fallback), a notice in
 * its place: the solver, the readouts, the plots and the exports keep working without it.
 */
function createScene(host, avoid) {
  try {
    const stage = createStage(host, { avoid });
    return { stage, view: createMotionView(stage), webgl: true };
  } catch (error) {
    const notice = document.createElement('p');
    notice.className = 'no-webgl';
    notice.dataset.testid = 'no-webgl';
    notice.textContent = `WebGL is not available here (${error.message}), so the 3-D view is off; the solver, readouts, plots and exports still work.`;
    host.append(notice);
    const stage = { invalidate() {}, renderIfNeeded: () => false, layout() {}, frame() {}, onResize() {} };
    const view = { setMotions() {}, setTime() {}, setStrip() {}, bounds: () => null, screenBoxes: () => [] };
    return { stage, view, webgl: false };
  }
}

async function main() {
  try {
    await loadSolver();
  } catch (error) {
    status.error(`Could not load the se3-motion WebAssembly module: ${error.message}`);
    throw error;
  }

  // The first calls into a fresh wasm module run in the baseline compiler; warm it up so the readout's
  // per-solve figures are the steady state a user sees while dragging (the measure button gives medians).
  for (const id of ['paper-fig-3', 'paper-fig-2']) {
    for (const method of ['relaxation', 'projection']) {
      try {
        for (let i = 0; i < 3; i++) timedSolve(buildProblem(preset(id).values, method));
      } catch {
        // A preset the package rejects is reported when it is loaded, not here.
      }
    }
  }

  const legend = document.getElementById('legend');
  const readoutNode = document.getElementById('readout');
  // Framing keeps the motion clear of the overlays on the view.
  const { stage, view, webgl } = createScene(document.getElementById('viewport'), [readoutNode, legend]);
  if (!webgl) {
    // Nothing to key or to orbit.
    legend.hidden = true;
    document.getElementById('hint-view').hidden = true;
  }
  stats.screenBoxes = (times) => view.screenBoxes(times);
  const readout = createReadout(readoutNode);
  const plots = createPlots(document.getElementById('plot-sigma'), document.getElementById('plot-energy'), {
    onSeek: (t) => playback.setTime(t),
  });
  const playback = createPlayback(document.getElementById('playback'), {
    onTime: (t) => {
      view.setTime(t);
      plots.setTime(t);
    },
    onStrip: (frames) => view.setStrip(frames),
  });

  let dirty = false;
  let relayout = false;
  let current = null; // the last good motion(s): { params, entries: [{ problem, motion, ms }], dims }

  const controls = createControls(document.getElementById('controls'), {
    onChange: () => {
      dirty = true;
      // The panel no longer shows the preset in the address: a reload must not silently undo the edits.
      if (location.hash) history.replaceState(null, '', `${location.pathname}${location.search}`);
    },
    onPreset: (id) => loadPreset(id),
    onAction: (name) => act(name),
  });
  document.getElementById('controls').addEventListener('change', () => {
    relayout = true;
  });
  // A drag re-solves every frame: screen readers hear the status once it ends.
  document.getElementById('controls').addEventListener('pointerdown', (event) => {
    if (event.target.matches('input')) status.hold(true);
  });
  for (const type of ['pointerup', 'pointercancel']) window.addEventListener(type, () => status.hold(false));

  function showLegend(methods) {
    const item = (colour, text, cls = '') => `<span class="item"><span class="swatch ${cls}" style="background:${colour}"></span>${text}</span>`;
    legend.innerHTML = [
      ...methods.map((m, i) => item(cssColourOf(m), `${m}${methods.length > 1 ? (i === 0 ? ' (solid)' : ' (translucent)') : ''}`, i ? 'translucent' : '')),
      item('#dfe6ef', 'start / end', 'ghost'),
      '<span class="item"><span class="star">★</span>centroid</span>',
      '<span class="item"><span class="path"></span>centroid path</span>',
    ].join('');
  }

  /** Shows a rejected problem: messages beside the fields, the last good motion kept, the exports disabled. */
  function reject(errors) {
    controls.showErrors(errors);
    status.error(`${errors[0].message} — showing the last good motion`);
    controls.setExports(false, 'The panel shows an error: fix it to export (the view still shows the last good motion).');
    stats.rejected++;
  }

  /**
   * Solves the panel's problem; on any error shows it beside its field and keeps the last good motion. In compare
   * mode a method that cannot take this problem (the relaxation does not converge for boundary spins far beyond
   * a turn per unit time, the projection has no long way round) leaves the other one drawn, with a note; bad
   * input fails both.
   */
  function solveNow() {
    const { params, errors } = controls.read();
    controls.showInertia(params);
    if (errors.length) {
      reject(errors);
      return false;
    }
    const methods = params.method === 'compare' ? ['relaxation', 'projection'] : [params.method];
    const entries = [];
    const failures = [];
    for (const method of methods) {
      const problem = buildProblem(params, method);
      try {
        entries.push({ problem, ...timedSolve(problem) });
      } catch (error) {
        failures.push({ method, error, code: error?.code, ...describeError(error) });
      }
    }
    const fatal = failures.find((f) => f.code === 'invalid-input' || !f.known) ?? (entries.length === 0 ? failures[0] : null);
    if (fatal) {
      // In compare mode, say which method failed, unless the input itself is at fault (both would say so).
      const shown = methods.length > 1 && fatal.code !== 'invalid-input' ? `${fatal.method}: ${fatal.message}` : fatal.message;
      reject([controls.errorFor(fatal.field, shown, params)]);
      // An error without a field path is not a validation message but a bug: let it be seen.
      if (!fatal.known) console.error(fatal.error);
      return false;
    }
    controls.clearErrors();
    const dims = drawnBox(params) ?? [1, 1, 1];
    const motions = entries.map((e) => e.motion);
    const t0 = performance.now();
    view.setMotions(motions, dims);
    const t1 = performance.now();
    plots.setMotions(motions, usedInertia(params), params.mass);
    const t2 = performance.now();
    stats.breakdown = { solve: entries.reduce((sum, e) => sum + e.ms, 0), scene: t1 - t0, plots: t2 - t1 };
    showLegend(motions.map((m) => m.method));
    const f = motions[0].kind === 'minimum-acceleration' ? 'L_a' : 'E';
    if (entries.length === 2) {
      const largest = denseLargestAngle(entries, solve);
      readout.compare({ relaxation: entries[0], projection: entries[1], largest });
      status.ok(
        `${motions[0].kind}: relaxation ${f} = ${motions[0].energy.toPrecision(6)}, projection ${f} = ${motions[1].energy.toPrecision(6)}, ` +
          `largest angle between them ${largest.angle.toPrecision(3)} rad`,
      );
      controls.setExports(true, `Compare mode: the exports hold the ${motions[0].method}, the solid body.`);
    } else {
      const failure = failures[0] ?? null;
      readout.single(entries[0], failure);
      const summary = `${motions[0].kind} by ${motions[0].method}: ${f} = ${motions[0].energy.toPrecision(6)}, ${motions[0].times.length} samples in ${entries[0].ms.toFixed(2)} ms`;
      if (failure) {
        status.warn(`${summary}; not drawn: ${failure.method}: ${failure.message}`);
        controls.setExports(true, `Compare mode: only the ${motions[0].method} could solve this; the exports hold it.`);
      } else {
        status.ok(summary);
        controls.setExports(true, '');
      }
    }
    current = { params, entries, dims };
    stats.solves++;
    stats.motions = motions.map((m) => ({ method: m.method, kind: m.kind, energy: m.energy, samples: m.times.length, branch: m.branch }));
    return true;
  }

  function fit() {
    const bounds = view.bounds();
    stage.layout(bounds);
    stage.frame(bounds);
  }

  // A preset is solved in the next frame like any edit (so its solve + redraw is measured), then framed.
  let fitPending = false;
  let resolveIn = 0; // frames until the measured re-solve after a preset
  function loadPreset(id) {
    const p = preset(id) ?? preset(defaultPresetId);
    controls.selectPreset(p);
    history.replaceState(null, '', `#${p.id}`);
    dirty = true;
    fitPending = true;
  }

  // The drawn motion, or in compare mode the solid one (the panel's export note says which).
  function act(name) {
    if (!current) return;
    const { motion, problem } = current.entries[0];
    const base = `se3-motion-${motion.kind}-${motion.method}`;
    if (name === 'export-json') download(`${base}.json`, motionToJson(motion), 'application/json');
    else if (name === 'export-csv') download(`${base}.csv`, motionToCsv(motion), 'text/csv');
    else if (name === 'export-problem') download(`${base}-problem.json`, JSON.stringify(problem, null, 2), 'application/json');
    else if (name === 'export-gltf') {
      motionToGlb(motion, current.dims).then(
        (glb) => download(`${base}.glb`, new Blob([glb], { type: 'model/gltf-binary' })),
        (error) => status.error(`glTF export failed: ${error.message}`),
      );
    }
  }

  readout.onMeasure(() => {
    if (!current) return;
    const parts = current.entries.map(({ problem }) => {
      const { median, mean, runs } = measure(problem);
      return `${problem.method} ${median.toFixed(2)} ms median, ${mean.toFixed(3)} ms mean of ${runs}`;
    });
    readout.measured(parts.join('; '));
  });

  const frameButton = document.createElement('button');
  frameButton.type = 'button';
  frameButton.id = 'frame';
  frameButton.title = 'frame the motion (F)';
  frameButton.textContent = '⤢ frame';
  frameButton.addEventListener('click', fit);
  // In the view's bottom-left corner, clear of the legend (top left) and the readout (top right); no view, no button.
  if (webgl) document.getElementById('viewport').append(frameButton);
  window.addEventListener('keydown', (event) => {
    if ((event.key === 'f' || event.key === 'F') && !event.target.closest?.('input, select, textarea')) fit();
  });

  window.addEventListener('hashchange', () => {
    const id = location.hash.slice(1);
    if (preset(id)) loadPreset(id);
  });
  const initial = location.hash.slice(1);
  loadPreset(preset(initial) ? initial : defaultPresetId);
  playback.setTime(0.5);
  if (query.get('autoplay') !== '0') playback.setPlaying(true);

  function frame(now) {
    requestAnimationFrame(frame);
    const start = performance.now();
    let solved = false;
    if (resolveIn > 0 && --resolveIn === 0) dirty = true;
    if (dirty) {
      dirty = false;
      solved = solveNow();
    }
    if (relayout && !dirty) {
      relayout = false;
      if (current) stage.layout(view.bounds());
    }
    playback.tick(now);
    const renderStart = performance.now();
    stage.renderIfNeeded();
    if (solved) stats.breakdown.render = performance.now() - renderStart;
    if (!stats.ready) {
      // Ready once the first preset was solved (or rejected) and drawn.
      stats.ready = true;
      document.documentElement.dataset.ready = 'true';
    }
    if (solved) {
      const elapsed = performance.now() - start;
      stats.breakdown.total = elapsed;
      if (fitPending) {
        // A preset's first frames also build materials, compile shaders and upload textures: not an edit's
        // cost. Frame the motion, and re-solve once a few frames later, as an edit would.
        fitPending = false;
        fit();
        stage.renderIfNeeded();
        resolveIn = 8;
      } else {
        stats.lastFrameMs = elapsed;
        stats.frameMs.push(elapsed);
        if (stats.frameMs.length > 500) stats.frameMs.shift();
        // The last edit's figure and the median of recent ones (a single frame can catch a GC pause).
        const recent = stats.frameMs.slice(-30).sort((a, b) => a - b);
        const middle = recent.length >> 1;
        const median = recent.length % 2 ? recent[middle] : (recent[middle - 1] + recent[middle]) / 2;
        readout.frame(elapsed, median, recent.length);
      }
    }
  }
  requestAnimationFrame(frame);
}

main().catch((error) => {
  console.error(error);
});
