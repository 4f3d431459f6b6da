// Shared pieces of the e2e tests: the browser, a page that records console errors, a PNG decoder for
// screenshots (node:zlib only) and pixel statistics.
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { after, before } from 'node:test';
import { chromium } from 'playwright-core';

export const baseUrl = process.env.E2E_BASE_URL;
export const resultsDir = process.env.E2E_RESULTS ?? 'test-results';
if (!baseUrl) throw new Error('E2E_BASE_URL is not set: run the e2e tests through scripts/test-e2e.mjs');

const FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--no-first-run',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];

// Hue bands of the method colours (relaxation amber #f29e4c ≈ 30°, projection cyan #4cc3ff ≈ 200°); no
// other element of the scene (grid, axes, path gradient, ghosts) has these hues.
export const AMBER = [18, 42];
export const CYAN = [188, 208];

/** The first number in a readout's text, NaN if none. */
export const number = (s) => Number(String(s).match(/[-+]?\d*\.?\d+(e[-+]?\d+)?/i)?.[0] ?? NaN);

/** One browser for a test file (launched before its tests, closed after): `onPage(options, body)`. */
export function browserForFile(extraFlags = []) {
  let browser;
  before(async () => {
    browser = await launch(extraFlags);
  });
  after(async () => {
    await browser?.close();
  });
  return (options, body) => withPage(browser, options, body);
}

export async function launch(extraFlags = []) {
  return chromium.launch({ executablePath: process.env.E2E_CHROMIUM ?? '/usr/bin/chromium', args: [...FLAGS, ...extraFlags] });
}

/** A page on the demo, paused (autoplay=0) so that pictures change only when the motion does. */
export async function openDemo(browser, { hash = '', autoplay = false, viewport = { width: 1440, height: 900 }, scale = 1, touch = false } = {}) {
  // touch: a phone's context (touch events, mobile viewport), for the number fields' swipes.
  const context = await browser.newContext({ viewport, deviceScaleFactor: scale, acceptDownloads: true, hasTouch: touch, isMobile: touch });
  const page = await context.newPage();
  const errors = [];
  const wasm = [];
  page.on('response', (response) => {
    if (/\.wasm$/.test(new URL(response.url()).pathname)) wasm.push({ url: response.url(), status: response.status() });
  });
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(`console.error: ${message.text()}`);
  });
  page.on('pageerror', (error) => errors.push(`uncaught: ${error.message}`));
  page.on('requestfailed', (request) => errors.push(`request failed: ${request.url()} ${request.failure()?.errorText}`));
  await page.goto(`${baseUrl}${autoplay ? '' : '?autoplay=0'}${hash ? `#${hash}` : ''}`);
  await page.waitForFunction(() => window.se3demo?.ready === true, null, { timeout: 30000 });
  await settle(page);
  return { page, context, errors, wasm };
}

/** Runs `body` on a fresh paused page (openDemo's options) and fails on any console error or uncaught exception. */
export async function withPage(browser, options, body) {
  const { page, context, errors, wasm } = await openDemo(browser, options);
  try {
    await body(page, { wasm, context });
    await settle(page);
    assert.deepEqual(errors, [], 'the page logged errors');
  } finally {
    await context.close();
  }
}

/** Waits for two animation frames: the pending solve and its render have happened. */
export async function settle(page) {
  await page.evaluate(
    () => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(resolve, 30)))),
  );
}

export async function solves(page) {
  return page.evaluate(() => window.se3demo.solves);
}

/** Sets a panel field as a user would (fill fires `input`), then waits for the re-solve and redraw. */
export async function setField(page, testId, value) {
  await page.getByTestId(testId).fill(String(value));
  await settle(page);
}

export async function choose(page, testId, value) {
  await page.getByTestId(testId).selectOption(value);
  await settle(page);
}

export async function text(page, testId) {
  return (await page.getByTestId(testId).textContent())?.trim() ?? '';
}

export function save(name, png) {
  mkdirSync(resultsDir, { recursive: true });
  writeFileSync(join(resultsDir, name), png);
}

/** The canvas as decoded RGBA pixels. */
export async function canvasPixels(page, name) {
  const png = await page.getByTestId('canvas').screenshot();
  if (name) save(name, png);
  return decodePng(png);
}

/** Decodes an 8-bit, non-interlaced RGB or RGBA PNG (what Chromium's screenshots are). */
export function decodePng(buffer) {
  const signature = '89504e470d0a1a0a';
  if (buffer.subarray(0, 8).toString('hex') !== signature) throw new Error('not a PNG');
  let offset = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const data = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('ascii', offset + 4, offset + 8);
    const body = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const depth = body[8];
      const colour = body[9];
      if (depth !== 8 || (colour !== 2 && colour !== 6) || body[12] !== 0) {
        throw new Error(`unsupported PNG: depth ${depth}, colour type ${colour}, interlace ${body[12]}`);
      }
      channels = colour === 6 ? 4 : 3;
    } else if (type === 'IDAT') data.push(body);
    else if (type === 'IEND') break;
    offset += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(data));
  const stride = width * channels;
  const out = new Uint8Array(width * height * 4);
  let prev = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = new Uint8Array(stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? cur[x - channels] : 0;
      const b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[x] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      out[4 * (y * width + x)] = cur[channels * x];
      out[4 * (y * width + x) + 1] = cur[channels * x + 1];
      out[4 * (y * width + x) + 2] = cur[channels * x + 2];
      out[4 * (y * width + x) + 3] = channels === 4 ? cur[channels * x + 3] : 255;
    }
    prev = cur;
  }
  return { width, height, data: out };
}

/** Distinct colours (quantized to 5 bits per channel) and the share of pixels unlike the most common one. */
export function colourStats({ data }) {
  const counts = new Map();
  for (let i = 0; i < data.length; i += 4) {
    const key = ((data[i] >> 3) << 10) | ((data[i + 1] >> 3) << 5) | (data[i + 2] >> 3);
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  const pixels = data.length / 4;
  const background = Math.max(...counts.values());
  return { distinct: counts.size, nonBackground: 1 - background / pixels };
}

/** Share of pixels that differ by more than `threshold` in any channel. */
export function difference(a, b, threshold = 24) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let changed = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (
      Math.abs(a.data[i] - b.data[i]) > threshold ||
      Math.abs(a.data[i + 1] - b.data[i + 1]) > threshold ||
      Math.abs(a.data[i + 2] - b.data[i + 2]) > threshold
    ) {
      changed++;
    }
  }
  return changed / (a.data.length / 4);
}

/** Share of pixels near an sRGB colour (Euclidean distance in 0..255 units), e.g. a method's body colour. */
export function shareNear({ data }, [r, g, b], radius) {
  let hits = 0;
  for (let i = 0; i < data.length; i += 4) {
    const d = Math.hypot(data[i] - r, data[i + 1] - g, data[i + 2] - b);
    if (d < radius) hits++;
  }
  return hits / (data.length / 4);
}

/** Share of pixels whose hue lies in [from, to] degrees with saturation and value above the given floors. */
export function shareOfHue({ data }, from, to, { saturation = 0.3, value = 0.2 } = {}) {
  let hits = 0;
  for (let i = 0; i < data.length; i += 4) {
    const r = data[i] / 255;
    const g = data[i + 1] / 255;
    const b = data[i + 2] / 255;
    const max = Math.max(r, g, b);
    const min = Math.min(r, g, b);
    const chroma = max - min;
    if (max < value || chroma / max < saturation || chroma === 0) continue;
    let hue;
    if (max === r) hue = 60 * (((g - b) / chroma + 6) % 6);
    else if (max === g) hue = 60 * ((b - r) / chroma + 2);
    else hue = 60 * ((r - g) / chroma + 4);
    if (hue >= from && hue <= to) hits++;
  }
  return hits / (data.length / 4);
}

/** Sets a field's text and fires `input` and `change`, as the end of an edit does, then waits for the redraw. */
export async function setAndCommit(page, testId, value) {
  await page.getByTestId(testId).evaluate((input, v) => {
    input.value = String(v);
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  }, value);
  await settle(page);
}

/** Moves a range input as a user's drag would end: sets the value and fires `input`. */
export async function setRange(page, testId, value) {
  await page.getByTestId(testId).evaluate((input, v) => {
    input.value = String(v);
    input.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
  await settle(page);
}
