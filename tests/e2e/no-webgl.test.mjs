// Without WebGL (blocked by policy, or no GPU and no software fallback) the page says so in place of the 3-D
// view, and everything else still works: the solver, the readouts, the plots, the validation.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { choose, launch, openDemo, setField, text } from './harness.mjs';

let browser;
before(async () => {
  browser = await launch(['--disable-webgl', '--disable-3d-apis']);
});
after(async () => {
  await browser?.close();
});

test('without WebGL the page explains it and still solves, plots and validates', async () => {
  const { page, context, errors } = await openDemo(browser, { hash: 'paper-fig-3' });
  try {
    assert.equal(await page.evaluate(() => Boolean(document.createElement('canvas').getContext('webgl2'))), false, 'WebGL was not disabled');
    assert.match(await text(page, 'no-webgl'), /WebGL is not available/);
    // Regression (session 12's review): the readout covered the notice. No view, no frame button either.
    const [notice, readout] = await Promise.all(['no-webgl', 'readout'].map((id) => page.getByTestId(id).boundingBox()));
    assert.ok(notice.y >= readout.y + readout.height || notice.x >= readout.x + readout.width, `${JSON.stringify(notice)} under ${JSON.stringify(readout)}`);
    assert.equal(await page.locator('#frame').count(), 0);
    assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'ok', await text(page, 'status'));
    assert.ok(Number(await text(page, 'readout-largest-angle').then((s) => s.split(' ')[0])) > 0);
    assert.equal(await page.locator('#plots canvas').count(), 2);
    await choose(page, 'method', 'projection');
    assert.match(await text(page, 'readout-method'), /projection/);
    await setField(page, 'mass', 'x');
    assert.match(await text(page, 'message-mass'), /body\.mass/);
    // The only console errors are three.js reporting that it could not create a WebGL context.
    assert.deepEqual(errors.filter((e) => !/WebGL/i.test(e)), []);
  } finally {
    await context.close();
  }
});

test('regression: without WebGL the legend and the orbit hint still showed', async () => {
  const { page, context } = await openDemo(browser, { hash: 'paper-fig-3' });
  try {
    assert.equal(await page.locator('#legend').isVisible(), false, 'the legend of a view that is not there');
    // What the hint shows (innerText: hidden parts left out): how to play, not how to orbit.
    const hint = await page.locator('.hint').innerText();
    assert.doesNotMatch(hint, /orbit|frames the motion/, 'the orbit hint of a view that is not there');
    assert.match(hint, /Space/);
  } finally {
    await context.close();
  }
});
