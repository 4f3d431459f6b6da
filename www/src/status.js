// The status line at the bottom: what was solved, or what is wrong and that the last good motion is kept.
export function createStatus(node) {
  return {
    ok(text) {
      node.dataset.state = 'ok';
      node.textContent = text;
    },
    error(text) {
      node.dataset.state = 'error';
      node.textContent = text;
    },
    info(text) {
      node.dataset.state = 'info';
      node.textContent = text;
    },
  };
}
