/**
 * Helpers for the app's end-to-end tests: the shared browser harness (test/browser/harness.ts:
 * Vite on the repository root + Debian's chromium, WebGL2 on SwiftShader) opening the demo page
 * at `/app/index.html`, and reading the page's `window.lumbra` (app/src/lumbraApi.ts).
 */
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { expect } from 'vitest';
import { parseRecordingJson, type RecordingManifest, type Vec3 } from '../../src/index.js';
import { REPO_ROOT } from '../browser/harness.js';
import pngjs from 'pngjs';
import type { LumbraEstimate, LumbraPageApi } from '../../app/src/lumbraApi.js';

export type { LumbraEstimate };

/** The bundled sample recording (Mitsuba renders with per-frame ground truth: bench/scenes). */
export const SAMPLE_DIR = join(REPO_ROOT, 'examples/sample-recording');

export function sampleManifest(): RecordingManifest {
  const parsed = parseRecordingJson(
    readFileSync(join(SAMPLE_DIR, 'recording.json'), 'utf8'),
    'recording.json',
  );
  if (!parsed.ok) throw new Error('the sample recording does not validate');
  return parsed.manifest;
}

/** The centre of a recording's disc patch, world metres. */
export function discCentreWorld(manifest: RecordingManifest, id: string): Vec3 {
  const shape = manifest.patches.find((p) => p.id === id)!.shape;
  if (shape.type !== 'disc') throw new Error('disc patches expected');
  return [...shape.center];
}

/** The viewport of every app test: small, so software rendering on two shared cores keeps up. */
export const APP_VIEWPORT = Object.freeze({ width: 480, height: 320 });

export function appPath(query: Record<string, string>): string {
  return `/app/index.html?${new URLSearchParams(query).toString()}`;
}

/** Waits until `window.lumbra` says `test(api)` (evaluated in the page). */
export async function waitForApi(page: Page, test: string, timeoutMs = 60_000): Promise<void> {
  await page.waitForFunction(
    `(() => { const api = window.lumbra; return !!api && (${test}); })()`,
    undefined,
    { timeout: timeoutMs, polling: 100 },
  );
}

export async function readEstimate(page: Page): Promise<LumbraEstimate> {
  return page.evaluate(
    () =>
      JSON.parse(
        JSON.stringify((window as unknown as { lumbra: LumbraPageApi }).lumbra.estimate),
      ) as LumbraEstimate,
  );
}

/**
 * Starts recording every estimate into `window.__estimates` (copies), from now on. The app's own
 * per-frame code allocates nothing; the test's listener does.
 */
export async function collectEstimates(page: Page): Promise<void> {
  await page.evaluate(() => {
    const w = window as unknown as { lumbra: LumbraPageApi; __estimates: LumbraEstimate[] };
    w.__estimates = [];
    w.lumbra.events.addEventListener('estimate', () =>
      w.__estimates.push(JSON.parse(JSON.stringify(w.lumbra.estimate)) as LumbraEstimate),
    );
  });
}

export async function collectedEstimates(page: Page): Promise<LumbraEstimate[]> {
  return page.evaluate(() => (window as unknown as { __estimates: LumbraEstimate[] }).__estimates);
}

/**
 * The rendered canvas as the person sees it, without the page's overlays: 8-bit sRGB RGBA, rows
 * top-down. The HUD (swatches, plot, frame rate), the controls, the hint and the message box sit
 * over the canvas and change every frame even while playback is paused, so an element screenshot
 * with them in it differs between two captures of the same rendering (by up to 233 codes).
 */
export async function canvasPixels(page: Page): Promise<{ width: number; height: number; data: Uint8Array }> {
  const hideOverlays = '#hud, #controls, #hint, #message { visibility: hidden !important; }';
  const png = pngjs.PNG.sync.read(
    await page.locator('#view').screenshot({ animations: 'disabled', style: hideOverlays }),
  );
  return {
    width: png.width,
    height: png.height,
    data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.byteLength),
  };
}

/** Waits `n` animation frames in the page (the render loop runs in them). */
export async function animationFrames(page: Page, n: number): Promise<void> {
  await page.evaluate(async (count) => {
    for (let i = 0; i < count; i++) await new Promise((r) => requestAnimationFrame(r));
  }, n);
}

/**
 * After a bad file was refused: playback of what was playing goes on (new estimates arrive), no
 * script from the file ran (`window.__pwned` is what hostile test files try to set), the message
 * box holds text only, no element from the file reached the page, and the page threw nothing.
 */
export async function expectPlaybackGoesOnUntouched(
  page: Page,
  pageErrors: readonly string[],
): Promise<void> {
  const before = await page.evaluate(() => window.lumbra!.estimate.count);
  await waitForApi(page, `api.mode === 'playback' && api.estimate.count > ${before}`, 30_000);
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
  expect(await page.evaluate(() => document.querySelector('#message')!.children.length)).toBe(0);
  expect(
    await page.evaluate(() => document.querySelectorAll('img, script:not([type="module"]), b').length),
  ).toBe(0);
  expect(pageErrors).toEqual([]);
}

/** The sample's first `frames` frames as a recording folder under `dir`, its manifest changed by `edit`. */
export function sampleRecordingFolder(
  dir: string,
  name: string,
  frames: number,
  edit: (m: RecordingManifest) => RecordingManifest,
): string {
  const sample = sampleManifest();
  const manifest = edit({ ...sample, frames: sample.frames.slice(0, frames) });
  const folder = join(dir, name);
  mkdirSync(join(folder, 'frames'), { recursive: true });
  writeFileSync(join(folder, 'recording.json'), JSON.stringify(manifest));
  for (const f of manifest.frames) copyFileSync(join(SAMPLE_DIR, f.image!), join(folder, f.image!));
  return folder;
}

/** Opens a recording folder in the page (#open-recording) and waits until it plays its `frames` frames. */
export async function openRecordingFolder(page: Page, folder: string, frames: number): Promise<void> {
  await page.locator('#open-recording').setInputFiles(folder);
  await page.waitForFunction(
    (count) =>
      new RegExp(`^frame \\d+/${count} `).test(document.getElementById('frame-label')!.textContent ?? ''),
    frames,
    { timeout: 30_000 },
  );
}
