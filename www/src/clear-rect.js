// The part of the 3-D view that no overlay (the readout, the legend) covers, so that framing can fit the scene
// there. Pure: rectangles in, a rectangle out (unit-tested under Node).

/**
 * The rectangle of a width × height view that intersects none of `obstacles` ({ x, y, width, height }, relative
 * to the view, each grown by `margin`) and whose smaller side is the largest (then the larger area). The whole
 * view when nothing is in the way, or when the overlays leave no room at all.
 */
export function clearRect(width, height, obstacles, margin = 0) {
  const rects = obstacles
    .filter((r) => r && r.width > 0 && r.height > 0)
    .map((r) => ({ left: r.x - margin, top: r.y - margin, right: r.x + r.width + margin, bottom: r.y + r.height + margin }))
    .filter((r) => r.left < width && r.top < height && r.right > 0 && r.bottom > 0);
  // The best rectangle has each side on the view's edge or on an obstacle's edge: try them all (a few overlays).
  const lefts = [0, ...rects.map((r) => r.right)].filter((v) => v >= 0 && v < width);
  const rights = [width, ...rects.map((r) => r.left)].filter((v) => v > 0 && v <= width);
  const tops = [0, ...rects.map((r) => r.bottom)].filter((v) => v >= 0 && v < height);
  const bottoms = [height, ...rects.map((r) => r.top)].filter((v) => v > 0 && v <= height);
  let best = null;
  let bestScore = [-1, -1];
  for (const left of lefts) {
    for (const right of rights) {
      if (right <= left) continue;
      for (const top of tops) {
        for (const bottom of bottoms) {
          if (bottom <= top) continue;
          if (rects.some((r) => r.left < right && r.right > left && r.top < bottom && r.bottom > top)) continue;
          const w = right - left;
          const h = bottom - top;
          const score = [Math.min(w, h), w * h];
          if (score[0] > bestScore[0] || (score[0] === bestScore[0] && score[1] > bestScore[1])) {
            bestScore = score;
            best = { x: left, y: top, width: w, height: h };
          }
        }
      }
    }
  }
  return best ?? { x: 0, y: 0, width, height };
}
