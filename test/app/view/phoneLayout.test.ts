/**
 * The app's layout on a phone held upright (412×915 CSS px, a common Android size) and on a
 * desktop window (1280×720), playing the bundled sample: the frame fitted to the width, every
 * control inside the screen, at least 44 px tall (WCAG 2.5.5's target size) and in the lower half
 * in portrait (where a thumb reaches); the irradiance plot across the width with time and
 * luminance axes, showing the sample's cloud (3.0–6.6 s, bench/scenes/lumbra_scenes/sample.py) as
 * a dip of the sun; and after a seek back, the plot still drawn as lines over what came before.
 *
 * Tolerances: 95 % of the width for the frame (the canvas is a whole number of pixels); the dip:
 * the sun's luminance inside the cloud below 30 % of its level before it (the sample's cloud takes
 * ~97 % of the direct sun) and back above 70 % after it.
 */
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import { animationFrames, appPath, waitForApi } from '../appHarness.js';
import { CLOUD_END_S, CLOUD_START_S } from '../sampleCloud.js';

interface Box {
  what: string;
  left: number;
  top: number;
  right: number;
  bottom: number;
  width: number;
  height: number;
}

/** The visible controls a person touches: buttons, selects, sliders, file pickers. */
async function controlBoxes(page: Page): Promise<Box[]> {
  return page.evaluate(() =>
    [...document.querySelectorAll<HTMLElement>('button, select, input[type="range"], label.file')]
      .filter((e) => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden')
      .map((e) => {
        const r = e.getBoundingClientRect();
        return {
          what: e.id || e.textContent!.trim(),
          left: r.left,
          top: r.top,
          right: r.right,
          bottom: r.bottom,
          width: r.width,
          height: r.height,
        };
      }),
  );
}

async function boxOf(page: Page, selector: string): Promise<Box> {
  return page.evaluate((s) => {
    const r = document.querySelector(s)!.getBoundingClientRect();
    return {
      what: s,
      left: r.left,
      top: r.top,
      right: r.right,
      bottom: r.bottom,
      width: r.width,
      height: r.height,
    };
  }, selector);
}

/** Pixels of the plot canvas near the sun's colour (#ffd24a). */
async function sunPixels(page: Page): Promise<number> {
  return page.evaluate(() => {
    const canvas = document.querySelector<HTMLCanvasElement>('#plot')!;
    const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 0; i < data.length; i += 4)
      if (
        Math.abs(data[i]! - 255) + Math.abs(data[i + 1]! - 210) + Math.abs(data[i + 2]! - 74) < 60 &&
        data[i + 3]! > 200
      )
        n++;
    return n;
  });
}

function mean(values: number[]): number {
  return values.reduce((s, v) => s + v, 0) / values.length;
}

describe("docs/app.md's pictures of the app (make app-screenshots)", () => {
  it.each([
    ['images/app-phone-412x915.png', 412, 915],
    ['images/app-desktop-1280x720.png', 1280, 720],
  ])('shows %s, a %i × %i screenshot', (image, width, height) => {
    const doc = readFileSync(new URL('../../../docs/app.md', import.meta.url), 'utf8');
    expect(doc).toContain(`](${image})`);
    const png = PNG.sync.read(readFileSync(new URL(`../../../docs/${image}`, import.meta.url)));
    expect([png.width, png.height]).toEqual([width, height]);
  });
});

describe('the app on a phone and on a desktop', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  }, 180_000);
  afterAll(async () => {
    await harness?.close();
  });

  it('portrait 412×915: frame across the width, controls in reach and big enough, a readable plot showing the cloud', async () => {
    const viewport = { width: 412, height: 915 };
    const page = await harness.openPage(appPath({ pace: 'every-frame' }), viewport);
    const afterCloudFrame = 240; // 8.0 s at 30 frames a second
    await waitForApi(page, `api.estimate.frame >= ${afterCloudFrame}`, 180_000);
    await page.evaluate(() => window.lumbra!.pause());
    await animationFrames(page, 12); // the HUD redraws a few times a second

    const frame = await boxOf(page, '#view');
    expect(frame.width).toBeGreaterThanOrEqual(0.95 * viewport.width);
    expect(frame.top).toBeGreaterThanOrEqual(0);
    expect(frame.top).toBeLessThan(1);

    const controls = await controlBoxes(page);
    expect(controls.map((c) => c.what)).toEqual(
      expect.arrayContaining(['mode-sample', 'mode-camera', 'play-pause', 'object-kind', 'sky-lights']),
    );
    for (const c of controls) {
      expect(c.left, c.what).toBeGreaterThanOrEqual(0);
      expect(c.right, c.what).toBeLessThanOrEqual(viewport.width);
      expect(c.top, c.what).toBeGreaterThanOrEqual(viewport.height / 2); // the thumb's half
      expect(c.bottom, c.what).toBeLessThanOrEqual(viewport.height);
      expect(c.height, c.what).toBeGreaterThanOrEqual(44);
      expect(c.width, c.what).toBeGreaterThanOrEqual(44);
    }

    const plotBox = await boxOf(page, '#plot');
    expect(plotBox.width).toBeGreaterThanOrEqual(0.9 * viewport.width);
    expect(plotBox.height).toBeGreaterThanOrEqual(120);
    expect(plotBox.bottom).toBeLessThanOrEqual(Math.min(...controls.map((c) => c.top)));
    const plot = await page.evaluate(() => window.lumbra!.plot());
    expect(plot.windowS).toBe(12);
    expect(plot.timeLabels).toEqual(['0 s', '2 s', '4 s', '6 s', '8 s', '10 s', '12 s']);
    expect(plot.luminanceLabels).toHaveLength(3);
    expect(plot.luminanceLabels[0]).toBe('0');
    // The cloud, as the plot holds it: the sun's luminance dips and comes back.
    const sunIn = (from: number, to: number): number[] =>
      plot.sun.filter(([t]) => t >= from && t <= to).map(([, v]) => v);
    const before = mean(sunIn(1, CLOUD_START_S - 0.2));
    expect(before).toBeGreaterThan(0);
    expect(Math.min(...sunIn(CLOUD_START_S + 0.5, CLOUD_END_S - 0.2))).toBeLessThan(0.3 * before);
    expect(mean(sunIn(CLOUD_END_S + 1, 8))).toBeGreaterThan(0.7 * before);
    // Drawn as lines across the plot, not a few dots: hundreds of sun-coloured pixels.
    expect(await sunPixels(page)).toBeGreaterThan(400);

    // A seek back to 5 s: the plot keeps 0–5 s and goes on from there.
    await page.evaluate(() => {
      window.lumbra!.seek(150);
      window.lumbra!.play();
    });
    await waitForApi(page, 'api.estimate.frame >= 165 && api.estimate.frame < 240', 120_000);
    await page.evaluate(() => window.lumbra!.pause());
    await animationFrames(page, 12);
    const afterSeek = await page.evaluate(() => window.lumbra!.plot());
    const times = afterSeek.sun.map(([t]) => t);
    expect(Math.min(...times)).toBeLessThan(0.5);
    expect(Math.max(...times)).toBeGreaterThan(5.4);
    expect(Math.max(...times)).toBeLessThan(8);
    expect(times.length).toBeGreaterThan(100);
    expect(await sunPixels(page)).toBeGreaterThan(300);
  }, 300_000);

  it('landscape 1280×720: frame across the window, controls inside it, the plot with its axes', async () => {
    const viewport = { width: 1280, height: 720 };
    const page = await harness.openPage(appPath({ pace: 'every-frame' }), viewport);
    await waitForApi(page, 'api.estimate.frame >= 10', 180_000);
    await page.evaluate(() => window.lumbra!.pause());
    await animationFrames(page, 12);
    const frame = await boxOf(page, '#view');
    expect(frame.width).toBeGreaterThanOrEqual(0.95 * viewport.width);
    for (const c of await controlBoxes(page)) {
      expect(c.left, c.what).toBeGreaterThanOrEqual(0);
      expect(c.right, c.what).toBeLessThanOrEqual(viewport.width);
      expect(c.top, c.what).toBeGreaterThanOrEqual(0);
      expect(c.bottom, c.what).toBeLessThanOrEqual(viewport.height);
    }
    const plot = await page.evaluate(() => window.lumbra!.plot());
    expect(plot.timeLabels.length).toBeGreaterThanOrEqual(5);
    expect(plot.luminanceLabels).toHaveLength(3);
    expect((await boxOf(page, '#plot')).width).toBeGreaterThanOrEqual(200);
  }, 240_000);
});
