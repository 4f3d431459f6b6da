// Plots under the scene (uPlot): σ(t) in exponential coordinates (section 6 of the paper suggests plotting the
// rotation this way), and ‖ω(t)‖ with the kinetic energy density ωᵀGω + m‖ḋ‖², the integrand of (11).
// In compare mode the projection is dashed. A vertical cursor follows the playback time; clicking seeks.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { cssColourOf } from './motion-view.js';
import { continuousSigma, energyDensity, omegaNorm } from './series.js';

const AXIS = ['#e5534b', '#57ab5a', '#539bf5'];
function axisStyle(extra = {}) {
  return {
    stroke: '#8b96a5',
    grid: { stroke: 'rgba(140,150,165,0.12)', width: 1 },
    ticks: { stroke: 'rgba(140,150,165,0.25)', width: 1 },
    font: '11px system-ui, sans-serif',
    size: 42,
    ...extra,
  };
}

// ‖ω‖ and T get different headroom: both constant (a geodesic of an axisymmetric body) would otherwise be one line.
const fromZero = (headroom) => (u, min, max) => [0, max > 0 ? max * headroom : 1];
const caption = (host) => host.closest('figure').querySelector('figcaption');

export function createPlots(sigmaHost, energyHost, { onSeek }) {
  let charts = [];
  let shape = '';
  let time = 0;
  const cursors = [];

  function cursorFor(chart) {
    const line = document.createElement('div');
    line.className = 'plot-cursor';
    chart.over.append(line);
    chart.over.addEventListener('click', (event) => {
      const rect = chart.over.getBoundingClientRect();
      onSeek(Math.min(Math.max(chart.posToVal(event.clientX - rect.left, 'x'), 0), 1));
    });
    return line;
  }

  function placeCursors() {
    charts.forEach((chart, i) => {
      // x spans exactly [0, 1] over the plot area, so the cursor needs no uPlot scale: right after a rebuild
      // (a new method while paused) valToPos could still be NaN, which left the cursor at t = 0.
      const x = time * chart.over.clientWidth;
      if (cursors[i]) cursors[i].style.transform = `translateX(${x}px)`;
    });
  }

  function build(methods) {
    charts.forEach((c) => c.destroy());
    charts = [];
    cursors.length = 0;
    const dash = (i) => (i === 0 ? undefined : [6, 4]);
    const sigmaSeries = [{ label: 't' }];
    methods.forEach((method, i) => {
      ['σx', 'σy', 'σz'].forEach((name, axis) =>
        sigmaSeries.push({ label: methods.length > 1 ? `${name} ${method}` : name, stroke: AXIS[axis], width: 1.6, dash: dash(i), points: { show: false } }),
      );
    });
    const energySeries = [{ label: 't' }];
    methods.forEach((method, i) => {
      energySeries.push({ label: `‖ω‖ ${method}`, stroke: cssColourOf(method), width: 1.8, dash: dash(i), scale: 'w', points: { show: false } });
    });
    methods.forEach((method, i) => {
      energySeries.push({ label: `T ${method}`, stroke: '#c7b7ff', width: 1.2, dash: dash(i), scale: 'T', points: { show: false } });
    });
    const common = (host) => ({
      width: Math.max(120, host.clientWidth), // no wider than the host, which would clip the right axis
      height: Math.max(80, host.clientHeight),
      legend: { show: false },
      cursor: { drag: { x: false, y: false }, points: { show: false } },
      // After each redraw, whose size uPlot may only have settled then (a rebuilt chart on a phone).
      hooks: { draw: [() => placeCursors()] },
      // Magnitudes from zero, so that a constant ‖ω‖ or T (a geodesic of an axisymmetric body) reads as such.
      scales: { x: { time: false, range: [0, 1] }, w: { range: fromZero(1.15) }, T: { range: fromZero(1.4) } },
    });
    charts.push(
      new uPlot(
        { ...common(sigmaHost), series: sigmaSeries, axes: [axisStyle({ size: 24 }), axisStyle({ label: 'rad', labelSize: 14, size: 46 })] },
        [[0, 1], ...sigmaSeries.slice(1).map(() => [0, 0])],
        sigmaHost,
      ),
    );
    charts.push(
      new uPlot(
        {
          ...common(energyHost),
          series: energySeries,
          axes: [axisStyle({ size: 24 }), axisStyle({ scale: 'w', label: 'rad/s', labelSize: 14, size: 46 }), axisStyle({ scale: 'T', side: 1, label: 'T', labelSize: 14, size: 52, grid: { show: false } })],
        },
        [[0, 1], ...energySeries.slice(1).map(() => [0, 0])],
        energyHost,
      ),
    );
    charts.forEach((c) => cursors.push(cursorFor(c)));
    shape = methods.join();
    const styles = methods.length > 1 ? `<span class="key"><i class="solid"></i>${methods[0]}</span><span class="key"><i class="dashed"></i>${methods[1]}</span>` : '';
    caption(sigmaHost).innerHTML =
      `rotation in exponential coordinates σ(t) <span class="key" style="color:${AXIS[0]}">σx</span><span class="key" style="color:${AXIS[1]}">σy</span><span class="key" style="color:${AXIS[2]}">σz</span>${styles}`;
    caption(energyHost).innerHTML =
      `<span class="key" style="color:${cssColourOf(methods[0])}">‖ω(t)‖</span><span class="key" style="color:#c7b7ff">T(t) = ωᵀGω + m‖ḋ‖²</span>, the integrand of (11)${styles}`;
  }

  const resize = () => {
    const hosts = [sigmaHost, energyHost];
    charts.forEach((chart, i) => {
      chart.setSize({ width: Math.max(120, hosts[i].clientWidth), height: Math.max(80, hosts[i].clientHeight) });
    });
    placeCursors();
  };
  const observer = new ResizeObserver(resize);
  observer.observe(sigmaHost);
  observer.observe(energyHost);

  return {
    /** New data: motions (first solid, others dashed) with the body's inertia and mass for the energy. */
    setMotions(motions, inertia, mass) {
      const methods = motions.map((m) => m.method);
      if (methods.join() !== shape) {
        build(methods);
        resize();
      }
      const times = motions[0].times;
      const sigma = motions.flatMap((m) => continuousSigma(m.rotationVectors));
      charts[0].setData([times, ...sigma]);
      charts[1].setData([times, ...motions.map(omegaNorm), ...motions.map((m) => energyDensity(m, inertia, mass))]);
      placeCursors();
    },
    setTime(t) {
      time = t;
      placeCursors();
    },
  };
}
