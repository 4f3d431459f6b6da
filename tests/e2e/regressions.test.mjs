// Regression tests of a review of the demo: each test names the defect it guards against and fails on the
// demo as it was before the fix. (The layout one, the readout over the body at 901–1150 px, is
// the layout test of demo.test.mjs.)
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  AMBER,
  browserForFile,
  CYAN,
  canvasPixels,
  choose,
  number,
  setAndCommit,
  setField,
  setRange,
  settle,
  shareOfHue,
  solves,
  text,
} from './harness.mjs';

const onPage = browserForFile();
const state = (page) => page.getByTestId('status').getAttribute('data-state');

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

test('regression: on touch a vertical swipe on a number field focused it (pointercancel), and a sideways one did not scrub', async () => {
  await onPage({ hash: 'paper-fig-3', viewport: { width: 390, height: 844 }, touch: true }, async (page, { context }) => {
    const cdp = await context.newCDPSession(page);
    const field = page.getByTestId('mass');
    await field.scrollIntoViewIfNeeded();
    await settle(page);
    const read = () =>
      page.evaluate(() => ({ focused: document.activeElement?.id ?? '', value: document.getElementById('mass').value, scroll: document.getElementById('panel').scrollTop }));
    const swipe = async (dx, dy) => {
      const box = await field.boundingBox();
      const x = box.x + box.width / 2;
      const y = box.y + box.height / 2;
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
      for (let i = 1; i <= 10; i++) {
        await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: x + (dx * i) / 10, y: y + (dy * i) / 10 }] });
      }
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
      await settle(page);
    };
    const start = await read();
    assert.equal(start.value, '12');
    await swipe(0, -120);
    const vertical = await read();
    assert.ok(vertical.scroll > start.scroll, `the swipe did not scroll the panel: ${JSON.stringify([start, vertical])}`);
    assert.notEqual(vertical.focused, 'mass', 'a vertical swipe focused the field (the keyboard would pop up)');
    assert.equal(vertical.value, '12');
    await swipe(40, 0);
    const sideways = await read();
    assert.notEqual(sideways.focused, 'mass', 'a sideways swipe focused the field');
    assert.ok(Number(sideways.value) > 12, `a sideways swipe did not scrub: ${sideways.value}`);
    await swipe(0, 0);
    assert.equal((await read()).focused, 'mass', 'a tap did not focus the field');
  });
});

test('regression: m/24 box with m = 1e15 marked b and c, not the mass (and G printed 86670000000000000, its label unlinked)', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    const invalid = () => page.locator('[aria-invalid="true"]').evaluateAll((nodes) => nodes.map((n) => n.id));
    await setField(page, 'mass', '1e15');
    assert.equal(await state(page), 'error');
    assert.deepEqual(await invalid(), ['mass']);
    assert.match(await text(page, 'message-mass'), /Gxx = m\/24·\(b² \+ c²\) from the mass m: body\.inertia\[0\]: magnitude must be at most 1e15/);
    assert.equal(await text(page, 'message-box-b'), '');
    assert.match(await text(page, 'inertia-readout'), /^diag\(4\.333e\+15, 3\.333e\+14, 4\.333e\+15\)$/);
    assert.equal(await page.evaluate(() => [...document.getElementById('inertia-readout').labels].map((l) => l.textContent).join()), 'G');
    await setField(page, 'mass', '12');
    assert.equal(await state(page), 'ok');
    // The sides are still blamed when they are out of range.
    await setField(page, 'box-c', '1e10');
    assert.deepEqual(await invalid(), ['box-b', 'box-c']);
    await setField(page, 'box-c', '2');
    // The physical box goes to the package, which reports its moments on body.box: the mass again.
    await choose(page, 'preset', 'long-slab');
    await setField(page, 'mass', '1e15');
    assert.deepEqual(await invalid(), ['mass']);
    assert.match(await text(page, 'message-mass'), /body\.box: the moments of inertia exceed 1e15/);
  });
});

test('regression: Alt+ArrowUp or an Alt-drag made #samples a fraction (202.1, "expected an integer")', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const samples = page.getByTestId('samples');
    await samples.focus();
    await page.keyboard.press('Alt+ArrowUp');
    await settle(page);
    assert.equal(await samples.inputValue(), '202');
    await page.keyboard.press('Alt+ArrowDown');
    await page.keyboard.press('Shift+ArrowUp');
    await settle(page);
    assert.equal(await samples.inputValue(), '211');
    assert.equal(await state(page), 'ok', await text(page, 'status'));
    await samples.blur();
    const box = await samples.boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.keyboard.down('Alt');
    await page.mouse.down();
    for (let i = 1; i <= 7; i++) {
      await page.mouse.move(box.x + box.width / 2 + 5 * i, box.y + box.height / 2);
      await settle(page);
      const value = await samples.inputValue();
      assert.ok(/^\d+$/.test(value), `Alt-drag gave ${value}`);
    }
    await page.mouse.up();
    await page.keyboard.up('Alt');
    await settle(page);
    assert.ok(Number(await samples.inputValue()) > 211, `Alt-drag to ${await samples.inputValue()}`);
    assert.equal(await state(page), 'ok', await text(page, 'status'));
  });
});

test('regression: number fields clipped six digits (0.523599 showed as 0.5235), and samples above 10,000 came without a note', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    assert.equal(await page.getByTestId('end-rotation-0').inputValue(), '0.523599');
    const clipped = await page.evaluate(() =>
      [...document.querySelectorAll('input.num')].filter((n) => n.offsetParent && n.scrollWidth > n.clientWidth).map((n) => `${n.id} ${n.value}`),
    );
    assert.deepEqual(clipped, []);
    await choose(page, 'method', 'relaxation');
    assert.equal(await page.getByTestId('samples-note').isVisible(), false);
    await setField(page, 'samples', 10001);
    assert.match(await text(page, 'samples-note'), /slow/);
    assert.ok(await page.getByTestId('samples-note').isVisible());
    await setField(page, 'samples', 201);
    assert.equal(await page.getByTestId('samples-note').isVisible(), false);
  });
});

test('regression: the measure button worked once (its result replaced it)', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    for (let i = 0; i < 2; i++) {
      // The second result must be new, not the first one left standing.
      if (i > 0) {
        await page.getByTestId('readout-measured').evaluate((node) => {
          node.textContent = '';
        });
      }
      await page.getByTestId('measure').click();
      assert.match(await text(page, 'readout-measured'), /^relaxation \d+\.\d+ ms median, \d+\.\d+ ms mean of \d+/, `measurement ${i + 1}`);
      assert.equal(await page.getByTestId('measure').count(), 1, `no measure button after measurement ${i + 1}`);
    }
  });
});

test('regression: compare mode took the largest angle at the samples only (3.89e-16 rad at 2 samples of fig. 3)', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    const dense = number(await text(page, 'readout-largest-angle'));
    assert.ok(Math.abs(dense - 0.146) < 0.001, `at 201 samples: ${dense}`);
    for (const samples of [2, 3, 50]) {
      await setField(page, 'samples', samples);
      const angle = number(await text(page, 'readout-largest-angle'));
      assert.ok(Math.abs(angle - dense) < 1e-6, `${samples} samples: ${angle}, ${dense} at 201`);
    }
  });
});

test('regression: compare mode showed nothing new when one method could not run (a spin too fast for the relaxation, the long way)', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    const drawn = () => page.evaluate(() => window.se3demo.motions.map((m) => `${m.method} ${m.kind}`));
    // Both methods take the slab's minimum acceleration (the relaxation, any G).
    await choose(page, 'kind', 'minimum-acceleration');
    assert.deepEqual(await drawn(), ['relaxation minimum-acceleration', 'projection minimum-acceleration']);
    assert.equal(await state(page), 'ok');
    // At 100 rad/s the relaxation does not converge: the projection alone, solid, and a note.
    await setField(page, 'start-angularVelocity-0', 100);
    assert.deepEqual(await drawn(), ['projection minimum-acceleration']);
    assert.equal(await state(page), 'warning');
    assert.match(await text(page, 'status'), /not drawn: relaxation: .*did not converge/);
    assert.match(await text(page, 'readout-not-drawn'), /^relaxation: did not converge/);
    assert.match(await text(page, 'readout-method'), /projection/);
    assert.ok(shareOfHue(await canvasPixels(page, 'regression-compare-projection.png'), ...CYAN) > 0.002, 'the projection is not drawn solid');
    assert.equal(await page.locator('.field-message:not(:empty)').count(), 0, 'a field shows an error');
    await setField(page, 'start-angularVelocity-0', 1);
    // The projection has no long way round: the relaxation alone.
    await choose(page, 'kind', 'geodesic');
    await choose(page, 'branch', 'long');
    assert.deepEqual(await drawn(), ['relaxation geodesic']);
    assert.match(await text(page, 'status'), /not drawn: projection: branch/);
    assert.match(await text(page, 'readout-branch'), /long/);
    await choose(page, 'branch', 'cheaper');
    assert.deepEqual(await drawn(), ['relaxation geodesic', 'projection geodesic']);
    assert.equal(await state(page), 'ok');
  });
});

test('regression: "median of 2" showed the larger figure', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    // Edits until an even number of figures is recorded (the preset's own re-solve may or may not be in).
    for (let i = 0; (await page.evaluate(() => window.se3demo.frameMs.length)) % 2 === 1 || i === 0; i++) {
      await setField(page, 'box-a', 2 + 0.1 * (i + 1));
    }
    const figures = await page.evaluate(() => window.se3demo.frameMs.slice(-30).sort((a, b) => a - b));
    const n = figures.length;
    const median = (figures[n / 2 - 1] + figures[n / 2]) / 2;
    const ms = (v) => `${v < 10 ? v.toFixed(2) : v.toFixed(1)} ms`;
    assert.match(await text(page, 'readout-frame-ms'), new RegExp(`\\(median ${ms(median).replace('.', '\\.')} of ${n}\\)$`));
  });
});

test('regression: the aria-live status line changed on every frame of a drag', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await choose(page, 'method', 'relaxation');
    const live = () => text(page, 'status-live');
    const before = await live();
    assert.equal(before, await text(page, 'status'));
    const slider = page.getByTestId('box-a-slider');
    const box = await slider.boundingBox();
    await page.mouse.move(box.x + 4, box.y + box.height / 2);
    await page.mouse.down();
    const seen = new Set();
    for (let i = 1; i <= 6; i++) {
      await page.mouse.move(box.x + 4 + i * 8, box.y + box.height / 2);
      await settle(page);
      seen.add(await text(page, 'status'));
      assert.equal(await live(), before, 'the live region changed during the drag');
    }
    assert.ok(seen.size > 1, 'the drag did not change the status line');
    await page.mouse.up();
    await settle(page);
    assert.equal(await live(), await text(page, 'status'), 'the live region did not catch up when the drag ended');
    assert.notEqual(await live(), before);
  });
});

/** A .glb's JSON and binary chunks. */
function parseGlb(glb) {
  assert.equal(glb.toString('ascii', 0, 4), 'glTF');
  const jsonLength = glb.readUInt32LE(12);
  const gltf = JSON.parse(glb.toString('utf8', 20, 20 + jsonLength));
  const binStart = 20 + jsonLength + 8;
  return { gltf, bin: glb.subarray(binStart, binStart + glb.readUInt32LE(20 + jsonLength)) };
}

/** The float values of an accessor. */
function accessorValues({ gltf, bin }, index) {
  const accessor = gltf.accessors[index];
  const view = gltf.bufferViews[accessor.bufferView];
  const width = { SCALAR: 1, VEC3: 3, VEC4: 4 }[accessor.type];
  const offset = (view.byteOffset ?? 0) + (accessor.byteOffset ?? 0);
  return Array.from(new Float32Array(bin.buffer.slice(bin.byteOffset + offset, bin.byteOffset + offset + 4 * width * accessor.count)));
}

/** Rotates v by the unit quaternion [x, y, z, w]. */
function rotate([x, y, z, w], v) {
  const u = [x, y, z];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const t = cross(u, v).map((c) => 2 * c);
  const ut = cross(u, t);
  return v.map((c, i) => c + w * t[i] + ut[i]);
}

test('regression: exports: the glTF lay on its side (z-up), compare mode exported the relaxation silently, bad input exported the last good motion', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    const grab = async (action) => {
      const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId(`action-${action}`).click()]);
      const chunks = [];
      for await (const chunk of await download.createReadStream()) chunks.push(chunk);
      return { name: download.suggestedFilename(), data: Buffer.concat(chunks) };
    };
    assert.match(await text(page, 'export-note'), /the exports hold the relaxation, the solid body/);
    const glb = await grab('export-gltf');
    assert.match(glb.name, /relaxation/);
    const parsed = parseGlb(glb.data);
    const { gltf } = parsed;
    const channel = gltf.animations[0].channels.find((c) => c.target.path === 'translation');
    const sampler = gltf.animations[0].samplers[channel.sampler];
    const parent = gltf.nodes.find((n) => n.children?.includes(channel.target.node));
    assert.ok(parent?.rotation, 'the body has no rotated root');
    // y-up: the end position (8, 10, 12) of the z-up demo is (8, 12, −10), reached at 1 s (real time).
    const positions = accessorValues(parsed, sampler.output);
    const end = rotate(parent.rotation, positions.slice(-3));
    [8, 12, -10].forEach((v, i) => assert.ok(Math.abs(end[i] - v) < 1e-4, `end position ${end} in y-up`));
    assert.equal(accessorValues(parsed, sampler.input).at(-1), 1);

    await setField(page, 'mass', '-1');
    for (const action of ['export-json', 'export-csv', 'export-gltf', 'export-problem']) {
      assert.equal(await page.getByTestId(`action-${action}`).isDisabled(), true, `${action} enabled with bad input`);
    }
    assert.match(await text(page, 'export-note'), /error/);
    await setField(page, 'mass', '12');
    assert.equal(await page.getByTestId('action-export-json').isDisabled(), false);
    await choose(page, 'method', 'projection');
    assert.equal(await text(page, 'export-note'), '');
    assert.match((await grab('export-json')).name, /projection/);
  });
});

test('regression: playback at "1×" took four seconds for one unit of time', async () => {
  await onPage({ hash: 'paper-fig-3' }, async (page) => {
    await setRange(page, 'scrubber', 0);
    // Playwright's clock: time moves only when the test says, so the figure is exact, not timed.
    await page.clock.install();
    await page.clock.pauseAt(Date.now() + 10000);
    await page.getByTestId('speed').selectOption('1');
    assert.equal((await page.getByTestId('speed').locator('option:checked').textContent()).trim(), '1×');
    await page.getByTestId('play').click();
    await page.clock.runFor(100);
    const from = number(await text(page, 'time'));
    await page.clock.runFor(500);
    const to = number(await text(page, 'time'));
    assert.ok(Math.abs(to - from - 0.5) < 0.02, `0.5 s at 1× moved t by ${to - from}`);
    await page.getByTestId('play').click();
    await page.clock.resume();
  });
});
