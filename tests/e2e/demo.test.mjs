// The demo in headless Chromium, against the built www/dist: the acceptance checks of issue 4.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  AMBER,
  browserForFile,
  CYAN,
  canvasPixels,
  choose,
  colourStats,
  difference,
  number,
  resultsDir,
  save,
  setField,
  setRange,
  settle,
  shareOfHue,
  solves,
  text,
} from './harness.mjs';

const onPage = browserForFile();

test('loads with no console errors and draws a non-blank, many-coloured canvas', async () => {
  await onPage({}, async (page, { wasm }) => {
    assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'ok', await text(page, 'status'));
    // The solver is the package's WebAssembly build, fetched from the site's assets.
    assert.equal(wasm.length, 1, JSON.stringify(wasm));
    assert.match(wasm[0].url, /\/assets\/se3_motion_bg-[\w-]+\.wasm$/);
    assert.equal(wasm[0].status, 200);
    const pixels = await canvasPixels(page, 'load.png');
    const { distinct, nonBackground } = colourStats(pixels);
    assert.ok(distinct > 300, `only ${distinct} distinct colours`);
    assert.ok(nonBackground > 0.05, `only ${(100 * nonBackground).toFixed(1)}% of the canvas differs from the background`);
    assert.ok(shareOfHue(pixels, ...AMBER) > 0.002, 'the relaxation body (amber) is not drawn');
    // The plots are drawn too (uPlot canvases with curves).
    assert.equal(await page.locator('#plots canvas').count(), 2);
    save('page.png', await page.screenshot());
  });
});

test('resizes with the window and draws at the device pixel ratio (high-DPI)', async () => {
  await onPage({ scale: 2, viewport: { width: 1280, height: 800 } }, async (page) => {
    const size = () =>
      page.getByTestId('canvas').evaluate((canvas) => ({ width: canvas.width, height: canvas.height, css: canvas.clientWidth, cssHeight: canvas.clientHeight }));
    const wide = await size();
    assert.equal(wide.width, 2 * wide.css, 'drawing buffer is not at 2× the CSS size');
    assert.equal(wide.height, 2 * wide.cssHeight);
    await page.setViewportSize({ width: 960, height: 720 });
    await settle(page);
    await settle(page);
    const narrow = await size();
    assert.ok(narrow.css < wide.css, 'the canvas did not follow the window');
    assert.equal(narrow.width, 2 * narrow.css);
    assert.ok(colourStats(await canvasPixels(page, 'resized-2x.png')).distinct > 300);
  });
});

test('playback: play, pause, scrubber and the strip of frames', async () => {
  await onPage({ autoplay: true }, async (page) => {
    // The page opens playing.
    const t0 = await text(page, 'time');
    await page.waitForFunction((t) => document.querySelector('[data-testid="time"]').textContent !== t, t0, { timeout: 5000 });
    await page.getByTestId('play').click();
    await settle(page);
    const paused = await text(page, 'time');
    await page.waitForTimeout(300);
    assert.equal(await text(page, 'time'), paused, 'time moves while paused');

    await setRange(page, 'scrubber', 0.1);
    assert.equal(await text(page, 'time'), 't = 0.100');
    const early = await canvasPixels(page);
    await setRange(page, 'scrubber', 0.9);
    const late = await canvasPixels(page);
    assert.ok(difference(early, late) > 0.002, 'the body did not move with the scrubber');

    await page.getByTestId('strip').check();
    await settle(page);
    const strip = await canvasPixels(page, 'strip.png');
    assert.ok(difference(late, strip) > 0.005, 'the strip of frames drew nothing');
  });
});

test('changing the method changes the picture and the readouts', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const relaxation = { pixels: await canvasPixels(page, 'method-relaxation.png'), method: await text(page, 'readout-method'), energy: number(await text(page, 'readout-energy')) };
    await choose(page, 'method', 'projection');
    const projection = { pixels: await canvasPixels(page, 'method-projection.png'), method: await text(page, 'readout-method'), energy: number(await text(page, 'readout-energy')) };
    assert.match(relaxation.method, /relaxation/);
    assert.match(projection.method, /projection/);
    assert.ok(Number.isFinite(relaxation.energy) && Number.isFinite(projection.energy));
    assert.notEqual(relaxation.energy, projection.energy);
    // The relaxation is the minimizer (paper's slab): the projection costs more.
    assert.ok(relaxation.energy < projection.energy, `E relaxation ${relaxation.energy} ≥ E projection ${projection.energy}`);
    assert.ok(difference(relaxation.pixels, projection.pixels) > 0.002, 'the picture did not change');
    assert.ok(shareOfHue(projection.pixels, ...CYAN) > 0.002, 'the projection body (cyan) is not drawn');
    assert.ok(await page.getByTestId('readout-singularity-margin').count(), 'no nearness-to-singular figure for the projection');
    assert.ok(number(await text(page, 'readout-singularity-margin')) > 0);
  });
});

test('changing the kind changes the picture and the readouts', async () => {
  await onPage({ hash: 'paper-fig-2' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const before = { pixels: await canvasPixels(page, 'kind-min-acc.png'), energy: await text(page, 'readout-energy'), kind: await text(page, 'readout-kind') };
    await choose(page, 'kind', 'geodesic');
    const afterwards = { pixels: await canvasPixels(page, 'kind-geodesic.png'), energy: await text(page, 'readout-energy'), kind: await text(page, 'readout-kind') };
    assert.equal(before.kind, 'minimum-acceleration');
    assert.equal(afterwards.kind, 'geodesic');
    assert.notEqual(before.energy, afterwards.energy);
    // The centroid path goes from the cubic (21) to the straight line (13): the picture changes.
    assert.ok(difference(before.pixels, afterwards.pixels) > 0.002, 'the picture did not change');
  });
});

test('changing the inertia changes the picture and the readouts', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const before = { pixels: await canvasPixels(page), energy: await text(page, 'readout-energy'), g: await text(page, 'inertia-readout') };
    await setField(page, 'box-b', 4);
    const box = { pixels: await canvasPixels(page), energy: await text(page, 'readout-energy'), g: await text(page, 'inertia-readout') };
    assert.match(before.g, /52, 4, 52/);
    assert.notEqual(box.g, before.g);
    assert.notEqual(box.energy, before.energy);
    assert.ok(difference(before.pixels, box.pixels) > 0.002, 'the picture did not change with b');

    // The advanced mode starts from the box's own inertia: the same body, the same motion and energy.
    await choose(page, 'body-mode', 'inertia');
    assert.equal(await text(page, 'readout-energy'), box.energy);
    assert.match(await text(page, 'inertia-readout'), /^diag\(10, 4, 10\); box /);
    await setField(page, 'inertia-x', 12);
    const direct = { pixels: await canvasPixels(page), energy: await text(page, 'readout-energy'), g: await text(page, 'inertia-readout') };
    assert.match(direct.g, /^diag\(12,/);
    assert.notEqual(direct.energy, box.energy);
    assert.ok(difference(box.pixels, direct.pixels) > 0.002, 'the picture did not change with Gxx');
  });
});

test('each preset loads and solves', async () => {
  await onPage({}, async (page) => {
    const ids = await page.getByTestId('preset').locator('option').evaluateAll((options) => options.map((o) => o.value).filter(Boolean));
    assert.ok(ids.length >= 4, `only ${ids.length} presets`);
    assert.ok(ids.includes('paper-fig-2') && ids.includes('paper-fig-3'));
    for (const id of ids) {
      const count = await solves(page);
      await choose(page, 'preset', id);
      assert.ok((await solves(page)) > count, `${id}: no solve`);
      assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'ok', `${id}: ${await text(page, 'status')}`);
      assert.equal(await page.locator('.field-message:not(:empty)').count(), 0, `${id}: a field shows an error`);
      const pixels = await canvasPixels(page, `preset-${id}.png`);
      assert.ok(colourStats(pixels).distinct > 300, `${id}: canvas looks blank`);
      const motions = await page.evaluate(() => window.se3demo.motions);
      assert.ok(motions.length >= 1 && motions.every((m) => Number.isFinite(m.energy) && m.energy > 0), `${id}: ${JSON.stringify(motions)}`);
      assert.equal(await page.evaluate(() => location.hash), `#${id}`);
    }
  });
});

/**
 * Sets each bad value in turn and checks: a message beside the field, the status line, the field marked invalid,
 * the last good motion kept (readout, picture, no solve accepted); then restores the value and the message goes.
 */
async function checkInvalid(page, cases) {
  const good = { pixels: await canvasPixels(page), readout: await text(page, 'readout'), solves: await solves(page) };
  for (const [field, value, messageId, pattern, marked = field] of cases) {
    const select = (await page.getByTestId(field).evaluate((node) => node.tagName)) === 'SELECT';
    const original = await page.getByTestId(field).inputValue();
    if (select) await choose(page, field, value);
    else await setField(page, field, value);
    const message = await text(page, messageId);
    assert.match(message, pattern, `${field} = ${value}: message "${message}"`);
    assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'error', `${field} = ${value}`);
    assert.match(await text(page, 'status'), pattern);
    assert.equal(await page.getByTestId(marked).getAttribute('aria-invalid'), 'true', `${marked} not marked`);
    // The last good motion stays: same readout, same picture, no new solve accepted.
    assert.equal(await text(page, 'readout'), good.readout, `${field} = ${value}: readout changed`);
    assert.equal(await solves(page), good.solves);
    assert.ok(difference(good.pixels, await canvasPixels(page, `invalid-${field}.png`)) < 0.0005, `${field} = ${value}: picture changed`);
    if (select) await choose(page, field, original);
    else await setField(page, field, original);
    assert.equal(await text(page, messageId), '', `${field}: message not cleared`);
    assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'ok');
    assert.equal(await page.locator('[aria-invalid="true"]').count(), 0);
    // The restored value is solved again (fresh timings in the readout): the new baseline.
    good.solves = await solves(page);
    good.readout = await text(page, 'readout');
    good.pixels = await canvasPixels(page);
  }
}

test('an invalid value shows a message beside the field and in the status line, and keeps the last motion', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    // [field, value, message beside, expected text]: rejected by the panel (not a number) or by the package; the last element, when given, is the field marked.
    await checkInvalid(page, [
      ['end-rotation-0', 'abc', 'message-end-rotation', /end\.rotation/],
      ['mass', '-1', 'message-mass', /body\.mass: must be positive/],
      ['samples', '3.5', 'message-samples', /samples: expected an integer/],
      ['samples', '1', 'message-samples', /samples: must be at least 2/],
      ['box-b', '0', 'message-box-b', /body\.box\[1\]: must be positive/],
      ['box-b', '1e999', 'message-box-b', /body\.box/],
      // Regression (session 12's review): G comes from the box here, and an error on G_xx was put under a.
      ['box-b', '1e300', 'message-box-b', /Gxx = m\/24·\(b² \+ c²\) from b and c: body\.inertia\[0\]: expected a finite number, got Infinity/],
      ['box-c', '1e10', 'message-box-b', /Gxx = m\/24·\(b² \+ c²\) from b and c: body\.inertia\[0\]: magnitude must be at most 1e15/],
    ]);
  });
  await onPage({ hash: 'long-slab' }, async (page) => {
    await choose(page, 'method', 'projection');
    // The physical box goes to the package as a box: its own messages.
    await checkInvalid(page, [
      ['box-a', '-2', 'message-box-a', /body\.box\[0\]: must be positive/],
      ['mass', '0', 'message-mass', /body\.mass/],
      // Three different moments: no closed form.
      ['method', 'closed-form', 'message-method', /isotropic inertia G = αI .* or two equal principal moments/],
    ]);
    await choose(page, 'body-mode', 'inertia');
    await checkInvalid(page, [['inertia-x', '1000', 'message-inertia-x', /body\.inertia: .*triangle/]]);
  });
  await onPage({ hash: 'paper-fig-2' }, async (page) => {
    // Minimum acceleration takes the boundary velocities; a geodesic has their fields disabled, and sends none.
    await checkInvalid(page, [['start-velocity-2', '', 'message-start-velocity', /start\.velocity/]]);
    assert.equal(await page.getByTestId('start-velocity-2').isDisabled(), false);
    await choose(page, 'kind', 'geodesic');
    assert.equal(await page.getByTestId('start-velocity-2').isDisabled(), true);
    assert.equal(await page.getByTestId('end-angularVelocity-0').isDisabled(), true);
  });
});

/**
 * Every drawn body at 41 times (so the start and end poses, which the ghosts show, too), projected on the
 * screen, lies inside the view and clear of the readout.
 */
async function assertBodyInClearView(page, where) {
  const times = Array.from({ length: 41 }, (_, i) => i / 40);
  const readout = await page.getByTestId('readout').boundingBox();
  const view = await page.getByTestId('viewport').boundingBox();
  const boxes = await page.evaluate((ts) => window.se3demo.screenBoxes(ts), times);
  assert.ok(boxes.length >= 1, `${where}: no bodies`);
  for (const [m, poses] of boxes.entries()) {
    for (const [k, b] of poses.entries()) {
      const at = `${where}: body ${m} at t = ${times[k]} ${JSON.stringify(b)}`;
      const under = b.left < readout.x + readout.width && b.right > readout.x && b.top < readout.y + readout.height && b.bottom > readout.y;
      assert.ok(!under, `${at} under the readout ${JSON.stringify(readout)}`);
      assert.ok(b.left >= view.x && b.right <= view.x + view.width && b.top >= view.y && b.bottom <= view.y + view.height, `${at} outside the view ${JSON.stringify(view)}`);
    }
  }
}

/** The bounding boxes of two test ids overlap. */
async function overlap(page, a, b) {
  const [p, q] = await Promise.all([a, b].map((id) => page.locator(id).boundingBox()));
  return p.x < q.x + q.width && q.x < p.x + p.width && p.y < q.y + q.height && q.y < p.y + p.height;
}

// Regression (session 14's review): the view is framed in the area the overlays leave clear, but a readout that
// grew afterwards (compare mode's second column, or "more") covered the body until F or a resize: on a phone,
// 82 of fig. 3's 82 poses lay under the readout after "more".
test('regression: a readout that grew after framing (compare mode, "more") covered the body until F or a resize', async () => {
  await onPage({ hash: 'paper-fig-3', viewport: { width: 390, height: 844 } }, async (page) => {
    await choose(page, 'method', 'projection');
    await page.locator('#frame').click();
    await settle(page);
    await assertBodyInClearView(page, 'framed with the one-method readout');
    await choose(page, 'method', 'compare');
    await settle(page);
    await settle(page);
    await assertBodyInClearView(page, 'compare mode after framing');
    await page.getByTestId('readout-more').click();
    await settle(page);
    await settle(page);
    await assertBodyInClearView(page, 'compare mode, more');
  });
});

// Regressions (session 12's review): the frame button sat on the legend's second line in compare mode; on a
// phone the readout covered most of the view and the plots were wider than their hosts (the right axis cut off);
// there, a method change while paused sent the plot cursors to t = 0; the strip's frame count clamped silently;
// and 24 number fields were described by message ids that did not exist. The next review: at 901–1150 px
// the readout (up to 430 px wide) covered the moving body; framing now keeps the motion clear of it.
test('regression: layout: nothing covers the legend, the view or the moving body (the readout did at 901–1150 px), on desktops and a phone', async () => {
  await onPage({ hash: 'paper-fig-3', viewport: { width: 1280, height: 800 } }, async (page) => {
    await choose(page, 'method', 'compare');
    await assertBodyInClearView(page, '1280×800');
    assert.equal(await overlap(page, '#frame', '#legend'), false, 'frame button on the legend');
    assert.equal(await overlap(page, '#frame', '#readout'), false, 'frame button on the readout');
    // The strip's frame count shows what it draws once left: 2 to 24.
    await page.getByTestId('strip').check();
    for (const [typed, used] of [['100', '24'], ['-3', '2'], ['7', '7']]) {
      await page.getByTestId('strip-frames').fill(typed);
      await page.getByTestId('strip-frames').blur();
      assert.equal(await page.getByTestId('strip-frames').inputValue(), used, `typed ${typed}`);
    }
    await page.getByTestId('strip').uncheck();
    // Every described-by id exists.
    const missing = await page.evaluate(() =>
      [...document.querySelectorAll('[aria-describedby]')].filter((n) => !document.getElementById(n.getAttribute('aria-describedby'))).map((n) => n.id),
    );
    assert.deepEqual(missing, []);
  });
  // Opened at a medium width, then resized (the framing follows until the camera is moved).
  await onPage({ hash: 'paper-fig-3', viewport: { width: 920, height: 640 } }, async (page) => {
    assert.equal(await page.getByTestId('method').inputValue(), 'compare');
    await assertBodyInClearView(page, '920×640');
    for (const [width, height] of [[1100, 720], [1000, 700], [1150, 800]]) {
      await page.setViewportSize({ width, height });
      await settle(page);
      await settle(page);
      await assertBodyInClearView(page, `${width}×${height}`);
    }
  });
  await onPage({ hash: 'paper-fig-3', viewport: { width: 1100, height: 720 } }, async (page) => {
    await assertBodyInClearView(page, '1100×720');
  });
  await onPage({ hash: 'paper-fig-3', viewport: { width: 390, height: 844 } }, async (page) => {
    await choose(page, 'method', 'compare');
    await assertBodyInClearView(page, '390×844');
    const view = await page.getByTestId('viewport').boundingBox();
    const readout = await page.getByTestId('readout').boundingBox();
    assert.ok(readout.height * readout.width < 0.35 * view.height * view.width, `readout ${JSON.stringify(readout)} over view ${JSON.stringify(view)}`);
    // The energies and the largest angle stay; "more" shows the rest, "less" hides it again.
    assert.ok(await page.getByTestId('readout-energy-relaxation').isVisible());
    assert.ok(await page.getByTestId('readout-largest-angle').isVisible());
    assert.equal(await page.getByTestId('readout-iterations').isVisible(), false);
    await page.getByTestId('readout-more').click();
    assert.ok(await page.getByTestId('readout-iterations').isVisible());
    assert.equal(await page.getByTestId('readout-more').getAttribute('aria-expanded'), 'true');
    await page.getByTestId('readout-more').click();
    assert.equal(await page.getByTestId('readout-iterations').isVisible(), false);
    const scroll = await page.getByTestId('readout').evaluate((n) => n.scrollWidth - n.clientWidth);
    assert.ok(scroll <= 0, `readout overflows by ${scroll} px`);
    const plots = await page.evaluate(() =>
      [...document.querySelectorAll('.plot-host')].map((host) => [host.clientWidth, host.querySelector('.uplot').offsetWidth]),
    );
    for (const [host, chart] of plots) assert.ok(chart <= host, `plot ${chart} px in a host of ${host} px`);
    // Paused at t = 0.5, a new method rebuilds the plots; their cursors stay at t = 0.5.
    await choose(page, 'method', 'relaxation');
    const cursors = await page.evaluate(() =>
      [...document.querySelectorAll('.plot-cursor')].map((line) => {
        const over = line.parentElement;
        return new DOMMatrix(getComputedStyle(line).transform).m41 / over.clientWidth;
      }),
    );
    assert.equal(cursors.length, 2);
    for (const at of cursors) assert.ok(Math.abs(at - 0.5) < 0.01, `cursor at ${at}`);
  });
});

test('the way-round control takes the long way with the relaxation, and says why the projection cannot', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const read = async (name) => ({
      pixels: await canvasPixels(page, `branch-${name}.png`),
      energy: number(await text(page, 'readout-energy')),
      branch: await text(page, 'readout-branch'),
    });
    const cheaper = await read('cheaper');
    await choose(page, 'branch', 'long');
    const long = await read('long');
    await choose(page, 'branch', 'short');
    const short = await read('short');
    assert.deepEqual([cheaper.branch, long.branch, short.branch], ['short', 'long', 'short']);
    assert.equal(short.energy, cheaper.energy);
    assert.ok(long.energy > short.energy, `E long ${long.energy} ≤ E short ${short.energy}`);
    assert.ok(difference(short.pixels, long.pixels) > 0.002, 'the long way round looks the same');
    // The slab has two equal moments: the closed form (a regular precession) takes both ways round
    // too, and shows the relaxation's energies.
    await choose(page, 'method', 'closed-form');
    const closed = { short: number(await text(page, 'readout-energy')) };
    await choose(page, 'branch', 'long');
    closed.long = number(await text(page, 'readout-energy'));
    assert.deepEqual(closed, { short: short.energy, long: long.energy });
    await choose(page, 'branch', 'short');
    await choose(page, 'branch', 'cheaper');
    await choose(page, 'method', 'projection');
    await checkInvalid(page, [['branch', 'long', 'message-branch', /branch: only the relaxation .* turn the long way round/]]);
  });
});

test('compare mode on the slab preset shows both bodies and a non-zero largest angle', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    assert.equal(await page.getByTestId('method').inputValue(), 'compare');
    const compare = await canvasPixels(page, 'compare-slab.png');
    assert.ok(shareOfHue(compare, ...AMBER) > 0.002, 'relaxation body missing');
    assert.ok(shareOfHue(compare, ...CYAN, { saturation: 0.2, value: 0.12 }) > 0.0005, 'projection body missing');
    const angle = number(await text(page, 'readout-largest-angle'));
    assert.ok(angle > 0 && angle < 1, `largest angle ${angle}`);
    const relaxation = number(await text(page, 'readout-energy-relaxation'));
    const projection = number(await text(page, 'readout-energy-projection'));
    assert.ok(relaxation < projection, `energies ${relaxation}, ${projection}`);
    assert.ok(number(await text(page, 'readout-iterations')) >= 1);
    assert.ok(number(await text(page, 'readout-singularity-margin')) > 0);
    assert.match(await text(page, 'readout-solve-relaxation'), /ms$/);
    assert.match(await text(page, 'readout-solve-projection'), /ms$/);
    // Without the projection the translucent body is gone: compare really draws two bodies.
    await choose(page, 'method', 'relaxation');
    const single = await canvasPixels(page);
    assert.ok(difference(compare, single) > 0.001, 'compare and relaxation alone look the same');
    save('compare-page.png', await page.screenshot());
  });
});

test('dragging a slider or a number field re-solves on every frame of the drag', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const slider = page.getByTestId('box-a-slider');
    const box = await slider.boundingBox();
    const before = await solves(page);
    await page.evaluate(() => {
      window.se3demo.frameMs.length = 0;
    });
    await page.mouse.move(box.x + 4, box.y + box.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 30; i++) {
      await page.mouse.move(box.x + 4 + i * ((box.width - 8) / 40), box.y + box.height / 2);
      await settle(page);
    }
    const during = await solves(page);
    await page.mouse.up();
    assert.ok(during - before >= 20, `only ${during - before} solves during a 30-step drag`);
    assert.equal(await page.getByTestId('status').getAttribute('data-state'), 'ok');
    // The figure the readout shows, kept for the record (no timed assertion: the machine is shared).
    const frames = await page.evaluate(() => window.se3demo.frameMs.slice());
    frames.sort((a, b) => a - b);
    const summary = { solves: during - before, medianFrameMs: frames[frames.length >> 1], maxFrameMs: frames[frames.length - 1], readout: await text(page, 'readout-frame-ms') };
    writeFileSync(join(resultsDir, 'drag-timings.json'), JSON.stringify(summary, null, 2));
    console.log(`# drag re-solve + redraw at 201 samples: ${JSON.stringify(summary)}`);
    assert.match(summary.readout, /^\d+\.\d+ ms \(median \d+\.\d+ ms of \d+\)$/);
    // Number fields scrub too: drag sideways on one (here σz at the end, 0.01 rad per pixel).
    const field = page.getByTestId('end-rotation-2');
    const where = await field.boundingBox();
    const value = Number(await field.inputValue());
    const solvesBefore = await solves(page);
    await page.mouse.move(where.x + where.width / 2, where.y + where.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) {
      await page.mouse.move(where.x + where.width / 2 + 4 * i, where.y + where.height / 2);
      await settle(page);
    }
    await page.mouse.up();
    assert.ok(Math.abs(Number(await field.inputValue()) - (value + 0.4)) < 0.02, `scrubbed to ${await field.inputValue()}`);
    assert.ok((await solves(page)) - solvesBefore >= 5, 'scrubbing a number field did not re-solve while dragging');

    // The in-page measurement: medians of many solves of the current problem.
    await page.getByTestId('measure').click();
    const measured = await text(page, 'readout-measured');
    assert.match(measured, /^relaxation \d+\.\d+ ms median, \d+\.\d+ ms mean of \d+/);
    console.log(`# in-page measurement, paper slab geodesic relaxation at 201 samples: ${measured}`);
  });
});

test('exports the motion as JSON, CSV, problem and glTF', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const grab = async (action) => {
      const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId(`action-${action}`).click()]);
      const stream = await download.createReadStream();
      const chunks = [];
      for await (const chunk of stream) chunks.push(chunk);
      return { name: download.suggestedFilename(), data: Buffer.concat(chunks) };
    };
    const json = await grab('export-json');
    const motion = JSON.parse(json.data.toString());
    assert.equal(motion.kind, 'geodesic');
    assert.equal(motion.method, 'relaxation');
    assert.equal(motion.times.length, 201);
    assert.equal(motion.poses.length, 16 * 201);
    assert.equal(motion.quaternions.length, 4 * 201);
    for (const key of ['positions', 'rotationVectors', 'angularVelocities', 'velocities']) assert.equal(motion[key].length, 3 * 201, key);

    const csv = (await grab('export-csv')).data.toString().trim().split('\n');
    assert.equal(csv.length, 1 + 201);
    assert.equal(csv[0].split(',').length, 17);
    assert.deepEqual(csv[201].split(',').slice(1, 4).map(Number), motion.positions.slice(600, 603));

    const problem = JSON.parse((await grab('export-problem')).data.toString());
    assert.deepEqual(problem.end.position, [8, 10, 12]);

    const glb = (await grab('export-gltf')).data;
    assert.equal(glb.toString('ascii', 0, 4), 'glTF');
    const jsonLength = glb.readUInt32LE(12);
    const gltf = JSON.parse(glb.toString('utf8', 20, 20 + jsonLength));
    assert.equal(gltf.animations.length, 1);
    assert.deepEqual(gltf.animations[0].channels.map((c) => c.target.path).sort(), ['rotation', 'translation']);
  });
});
