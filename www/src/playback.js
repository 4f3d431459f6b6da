// Playback of the motion over t in [0, 1]: play/pause, a scrubber, speed, loop, and the strip-of-frames mode.
// The velocities are per unit of the problem's time, so 1× is real time: t runs from 0 to 1 in one second.
// The default, 1/4×, takes four.

export function createPlayback(host, { onTime, onStrip }) {
  host.innerHTML = `
    <button type="button" id="play" data-testid="play" aria-label="play" title="play / pause (space)">▶</button>
    <input type="range" id="scrubber" data-testid="scrubber" min="0" max="1" step="0.001" value="0" aria-label="time" />
    <output id="time" data-testid="time">t = 0.000</output>
    <label title="1× is real time: t from 0 to 1 in one second, one unit of the problem's time">speed <select id="speed" data-testid="speed">
      <option value="0.0625">1/16×</option><option value="0.125">1/8×</option><option value="0.25" selected>1/4×</option>
      <option value="0.5">1/2×</option><option value="1">1×</option></select></label>
    <label><input type="checkbox" id="loop" data-testid="loop" checked /> loop</label>
    <label title="several snapshots along the path at once, like the paper's figure 4"><input type="checkbox" id="strip" data-testid="strip" /> strip</label>
    <label class="frames">frames <input type="number" id="strip-frames" data-testid="strip-frames" min="2" max="24" value="6" /></label>`;
  const play = host.querySelector('#play');
  const scrubber = host.querySelector('#scrubber');
  const label = host.querySelector('#time');
  const speed = host.querySelector('#speed');
  const loop = host.querySelector('#loop');
  const strip = host.querySelector('#strip');
  const frames = host.querySelector('#strip-frames');

  let t = 0;
  let playing = false;
  let last = null;

  function setTime(value, fromScrubber = false) {
    t = Math.min(Math.max(value, 0), 1);
    if (!fromScrubber) scrubber.value = String(t);
    label.textContent = `t = ${t.toFixed(3)}`;
    onTime(t);
  }

  function setPlaying(value) {
    playing = value;
    last = null;
    play.textContent = playing ? '❚❚' : '▶';
    play.setAttribute('aria-label', playing ? 'pause' : 'play');
    if (playing && t >= 1) setTime(0);
  }

  play.addEventListener('click', () => setPlaying(!playing));
  scrubber.addEventListener('input', () => setTime(parseFloat(scrubber.value), true));
  const emitStrip = () => {
    const n = Math.round(Math.min(Math.max(parseFloat(frames.value) || 6, 2), 24));
    // Out of 2..24 (or not a number) the field shows what is drawn, once it is left.
    frames.dataset.used = String(n);
    onStrip(strip.checked ? n : 0);
  };
  strip.addEventListener('change', emitStrip);
  frames.addEventListener('input', emitStrip);
  frames.addEventListener('change', () => {
    if (frames.dataset.used !== undefined && frames.value !== frames.dataset.used) frames.value = frames.dataset.used;
  });
  window.addEventListener('keydown', (event) => {
    if (event.code !== 'Space' || event.target.closest?.('input, select, textarea, button')) return;
    event.preventDefault();
    setPlaying(!playing);
  });

  return {
    /** Advances time by the wall-clock step since the last call; true when t moved. */
    tick(now) {
      if (!playing) return false;
      if (last === null) {
        last = now;
        return false;
      }
      const dt = ((now - last) / 1000) * parseFloat(speed.value);
      last = now;
      let next = t + dt;
      if (next >= 1) {
        if (loop.checked) next %= 1;
        else {
          next = 1;
          setPlaying(false);
        }
      }
      setTime(next);
      return true;
    },
    get time() {
      return t;
    },
    setTime,
    setPlaying,
    get playing() {
      return playing;
    },
  };
}
