// Regression tests of a review of the demo: each test names the defect it guards against and fails on the
// demo as it was before the fix. (The layout one, the readout over the body at 901–1150 px, is
// the layout test of demo.test.mjs.)
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { canvasPixels, choose, launch, setAndCommit, setField, setRange, settle, shareOfHue, solves, text, withPage } from './harness.mjs';

const AMBER = [18, 42];
const CYAN = [188, 208];

let browser;
before(async () => {
  browser = await launch();
});
after(async () => {
  await browser?.close();
});

const onPage = (options, body) => withPage(browser, options, body);
const state = (page) => page.getByTestId('status').getAttribute('data-state');
const number = (s) => Number(String(s).match(/[-+]?\d*\.?\d+(e[-+]?\d+)?/i)?.[0] ?? NaN);

/** The drawn bodies' screen rectangles at `times` lie in the view, each at least `min` px across. */
async function assertInView(page, times, where, min = 0) {
  const view = await page.getByTestId('viewport').boundingBox();
  const boxes = await page.evaluate((ts) => window.se3demo.screenBoxes(ts), times);
  assert.ok(boxes.length >= 1, `${where}: nothing drawn`);
  for (const poses of boxes) {
    for (const [k, b] of poses.entries()) {
      const at = `${where}, t = ${times[k]}: ${JSON.stringify(b)} in ${JSON.stringify(view)}`;
      assert.ok(b.left >= view.x && b.right <= view.x + view.width && b.top >= view.y && b.bottom <= view.y + view.height, `${at}: outside the view`);
      assert.ok(b.right - b.left >= min && b.bottom - b.top >= min, `${at}: smaller than ${min} px`);
    }
  }
}

test('regression: large positions froze the page (one grid cell per unit: 6e6 cells at 3e6, a RangeError at 1e8) and far from the origin lost the path', async () => {
  await onPage({ hash: 'paper-fig-3', viewport: { width: 1280, height: 800 } }, async (page) => {
    await choose(page, 'method', 'relaxation');
    for (const x of ['3000000', '1e8', '1e15']) {
      const count = await solves(page);
      await setAndCommit(page, 'end-position-0', x);
      assert.ok((await solves(page)) > count, `end x = ${x}: not solved`);
      assert.equal(await state(page), 'ok', await text(page, 'status'));
      await page.locator('#frame').click();
      await settle(page);
      await assertInView(page, [0, 0.5, 1], `end x = ${x}`);
    }
    // A short motion near 1e15: framed as large as near the origin, and its path drawn (in single precision
    // positions there are multiples of 1.3e8, and the path was one point).
    await setAndCommit(page, 'end-position-0', '1e15');
    await setAndCommit(page, 'start-position-0', '999999999999992');
    assert.equal(await state(page), 'ok', await text(page, 'status'));
    await page.locator('#frame').click();
    await settle(page);
    await assertInView(page, [0, 0.5, 1], 'near 1e15', 20);
    const pixels = await canvasPixels(page, 'regression-far.png');
    assert.ok(shareOfHue(pixels, ...AMBER) > 0.002, 'the body is not drawn near 1e15');
    // The path's pink end (#ff8a8a): no other pixel has its hue here (the red x axis is at the origin, far away).
    assert.ok(shareOfHue(pixels, 335, 360, { value: 0.45 }) > 0.0001, 'the path is not drawn near 1e15');
  });
});
