/**
 * Camera-mode tests' set-up: the tiny analytic fixture (test/fixtures/recordings/tiny, rendered
 * from Eq. 6–7 with a known sun and sky), its frame 0 as a y4m clip for Chromium's fake camera
 * (`--use-file-for-fake-video-capture`), and where its patches project in that frame (the taps).
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';
import { parseRecordingJson, projectPatch, type RecordingManifest } from '../../src/index.js';
import { afterAll, beforeAll } from 'vitest';
import {
  CHROMIUM_ARGS,
  CHROMIUM_PATH,
  REPO_ROOT,
  startBrowserHarness,
  type BrowserHarness,
} from '../browser/harness.js';
import { readPngRgba8 } from '../gpu/gpuTestTools.js';
import { APP_VIEWPORT, appPath, waitForApi } from './appHarness.js';
import { y4mFromRgba } from './y4m.js';

export const TINY_FIXTURE = join(REPO_ROOT, 'test/fixtures/recordings/tiny');

export function tinyFixtureManifest(): RecordingManifest {
  const parsed = parseRecordingJson(
    readFileSync(join(TINY_FIXTURE, 'recording.json'), 'utf8'),
    'recording.json',
  );
  if (!parsed.ok) throw new Error('the tiny fixture does not validate');
  return parsed.manifest;
}

/** The centroid of a patch's projected outline in frame 0, pixels. */
export function patchCentrePx(manifest: RecordingManifest, id: string): [number, number] {
  const patch = manifest.patches.find((p) => p.id === id)!;
  const polygon = projectPatch(patch, manifest.frames[0]!).polygonPx;
  const n = polygon.length;
  return [polygon.reduce((s, p) => s + p[0], 0) / n, polygon.reduce((s, p) => s + p[1], 0) / n];
}

/** Writes the fixture's frame 0 as a 30-frame y4m clip into `dir` and launches chromium with it as the camera. */
export async function launchWithFakeCamera(dir: string): Promise<Browser> {
  const png = readPngRgba8(join(TINY_FIXTURE, 'frames/000.png'));
  const clip = join(dir, 'fixture.y4m');
  writeFileSync(clip, y4mFromRgba(png.width, png.height, png.data, 30));
  return chromium.launch({
    executablePath: CHROMIUM_PATH,
    args: [
      ...CHROMIUM_ARGS,
      '--use-fake-ui-for-media-stream',
      '--use-fake-device-for-media-stream',
      `--use-file-for-fake-video-capture=${clip}`,
    ],
  });
}

/** A test file's app server and fake-camera browser, made once before its tests, freed after. */
export interface FakeCameraSession {
  readonly harness: BrowserHarness;
  readonly browser: Browser;
  /** A temporary folder of the file's own (the y4m clip lies in it), removed after the tests. */
  readonly dir: string;
}

/** Registers the file's beforeAll/afterAll: a temporary folder, the app server, the camera browser. */
export function useFakeCamera(prefix: string): FakeCameraSession {
  let harness: BrowserHarness | undefined;
  let browser: Browser | undefined;
  let dir: string | undefined;
  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), prefix));
    harness = await startBrowserHarness();
    browser = await launchWithFakeCamera(dir);
  }, 180_000);
  afterAll(async () => {
    await browser?.close();
    await harness?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });
  const started = <T>(value: T | undefined): T => {
    if (value === undefined) throw new Error('the fake-camera session is not started (used outside a test?)');
    return value;
  };
  return {
    get harness() {
      return started(harness);
    },
    get browser() {
      return started(browser);
    },
    get dir() {
      return started(dir);
    },
  };
}

/**
 * The app in camera mode on the fake camera (`launchWithFakeCamera`), at the tiny fixture's place
 * and time, once it has shown a few frames; page errors are collected in `errors`.
 */
export async function openCameraMode(
  browser: Browser,
  baseUrl: string,
): Promise<{ context: BrowserContext; page: Page; manifest: RecordingManifest; errors: string[] }> {
  const manifest = tinyFixtureManifest();
  const context = await browser.newContext({ viewport: APP_VIEWPORT, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(error.message));
  const query = {
    mode: 'camera',
    sky: '8',
    time: manifest.frames[0]!.time_utc as string,
    lat: String(manifest.location.latitude_deg),
    lon: String(manifest.location.longitude_deg),
  };
  await page.goto(baseUrl + appPath(query));
  await waitForApi(page, "api.mode === 'camera' && api.frame > 3", 120_000);
  return { context, page, manifest, errors };
}
