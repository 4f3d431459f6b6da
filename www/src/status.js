// The status line at the bottom: what was solved, or what is wrong and that the last good motion is kept.
// The visible line follows every solve; screen readers get a copy in a separate live region that, while a
// slider or number is being dragged (`hold(true)`), waits for the drag to end, so that they announce the
// result once instead of every frame of the drag.
export function createStatus(node, live) {
  let held = false;
  let pending = null;

  function show(state, text) {
    node.dataset.state = state;
    node.textContent = text;
    node.title = text; // the line is cut to the width of the window
    if (held) pending = text;
    else live.textContent = text;
  }

  return {
    ok: (text) => show('ok', text),
    /** A partial result: something is drawn, something asked for is not. */
    warn: (text) => show('warning', text),
    error: (text) => show('error', text),
    info: (text) => show('info', text),
    hold(value) {
      held = value;
      if (!held && pending !== null) {
        live.textContent = pending;
        pending = null;
      }
    },
  };
}
