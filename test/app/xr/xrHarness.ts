/**
 * Node side of the WebXR emulation (emulator.ts): bundles it once per test file into one classic
 * script (Vite's library build, IIFE), and opens the app with it injected before any of the app's
 * own scripts (`addInitScript`), so the app finds an `immersive-ar`-capable `navigator.xr` exactly
 * as it would on a phone. The app itself is served unchanged by the shared harness.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { BrowserContext, Page } from 'playwright-core';
import { build } from 'vite';
import { afterAll, beforeAll, expect } from 'vitest';
import { REPO_ROOT, startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import type { RecordingFrame } from '../../../src/index.js';
import type { XrEmulationOptions } from './emulator.js';
import { animationFrames, appPath, sampleManifest, waitForApi } from '../appHarness.js';

/** The AR tests' view: the sample recording's aspect, so the view's projection is its camera's. */
export const XR_VIEWPORT = { width: 480, height: 270 } as const;

const sample = sampleManifest();
/** The app's URL for the AR tests: the sample's first frame's time and place, 8 sky lights. */
export const SAMPLE_XR_PATH = appPath({
  sky: '8',
  time: sample.frames[0]!.time_utc as string,
  lat: String(sample.location.latitude_deg),
  lon: String(sample.location.longitude_deg),
});

/**
 * From the app's playback (the recording shown, a few frames in) into AR: clicks the AR button
 * and waits until `xrReady` holds (default: the session has found the ground). Returns the page's
 * GPU object counts from before the session, for endSessionAndExpectFreed.
 */
export async function enterXr(
  page: Page,
  xrReady = "api.mode === 'xr' && api.xr?.groundFound === true",
): Promise<{ geometries: number; textures: number }> {
  // After the first estimate: the object is drawn from then on, so its geometries are on the GPU
  // in `before` as they are after the session.
  await waitForApi(page, "api.mode === 'playback' && api.frame > 3 && api.estimate.hasEstimate", 120_000);
  await animationFrames(page, 2);
  const before = await page.evaluate(() => window.lumbra!.stats());
  await expect.poll(() => page.locator('#mode-xr').isVisible(), { timeout: 30_000 }).toBe(true);
  await page.click('#mode-xr');
  await waitForApi(page, xrReady, 60_000);
  return before;
}

/** Bundles the emulator; returns the script's path and a cleanup. */
export async function bundleEmulator(): Promise<{ path: string; remove: () => void }> {
  const dir = mkdtempSync(join(tmpdir(), 'lumbra-xr-emulator-'));
  await build({
    configFile: false,
    root: REPO_ROOT,
    logLevel: 'error',
    plugins: [
      {
        // @iwer/sem's bundled room captures (4.6 MB, imported lazily by name): unused, the test
        // loads its own ground plane.
        name: 'lumbra-no-sem-captures',
        resolveId: (id: string) =>
          id.includes('/captures/') && id.endsWith('.json') ? '\0lumbra-empty-capture' : null,
        load: (id: string) =>
          id === '\0lumbra-empty-capture' ? 'export default { spatialEntities: [] };' : null,
      },
    ],
    build: {
      outDir: dir,
      emptyOutDir: true,
      minify: false,
      sourcemap: false,
      lib: {
        entry: join(REPO_ROOT, 'test/app/xr/emulator.ts'),
        formats: ['iife'],
        name: 'lumbraXrEmulator',
        fileName: () => 'emulator.js',
      },
    },
  });
  return { path: join(dir, 'emulator.js'), remove: () => rmSync(dir, { recursive: true, force: true }) };
}

/** A test file's browser and bundled emulator, made once before its tests and freed after them. */
export interface XrEmulation {
  readonly harness: BrowserHarness;
  readonly emulatorPath: string;
}

/** Registers the file's beforeAll/afterAll that bundle the emulator and start the browser. */
export function useXrEmulation(): XrEmulation {
  let harness: BrowserHarness | undefined;
  let emulator: { path: string; remove: () => void } | undefined;
  beforeAll(async () => {
    emulator = await bundleEmulator();
    harness = await startBrowserHarness();
  }, 180_000);
  afterAll(async () => {
    await harness?.close();
    emulator?.remove();
  });
  return {
    get harness() {
      if (!harness) throw new Error('the browser harness is not started (used outside a test?)');
      return harness;
    },
    get emulatorPath() {
      if (!emulator) throw new Error('the emulator is not bundled (used outside a test?)');
      return emulator.path;
    },
  };
}

/** A fresh context and page with the emulator installed, at `path` (the app's URL). */
export async function openEmulatedApp(
  harness: BrowserHarness,
  emulatorPath: string,
  options: XrEmulationOptions,
  path: string,
  viewport: { width: number; height: number },
): Promise<{ context: BrowserContext; page: Page; errors: string[] }> {
  const context = await harness.browser.newContext({ viewport, deviceScaleFactor: 1 });
  await context.addInitScript({ content: `window.__xrEmulationOptions = ${JSON.stringify(options)};` });
  await context.addInitScript({ path: emulatorPath });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(harness.baseUrl + path);
  await page.waitForFunction(
    () => (window as unknown as { __xrEmulation?: { ready: boolean } }).__xrEmulation?.ready === true,
    undefined,
    { timeout: 60_000 },
  );
  return { context, page, errors };
}

interface EmulationApi {
  tapAt(point: [number, number, number]): Promise<void>;
  shiftAnchors(dx: number, dy: number, dz: number): number;
  play(): void;
  cameraLog: number[];
  driver: { index: number; frames: unknown[] };
  device: { activeSession?: { end(): Promise<void> } };
}

/** A tap on the ground at `pointWorld` (the ray from the camera through it, as a screen tap's). */
export async function tapAt(page: Page, pointWorld: readonly number[]): Promise<void> {
  await page.evaluate(
    (p) =>
      (window as unknown as { __xrEmulation: EmulationApi }).__xrEmulation.tapAt(
        p as [number, number, number],
      ),
    [...pointWorld],
  );
}

/** Moves every anchor (a tracker's correction); returns how many there were. */
export async function shiftAnchors(page: Page, offset: readonly number[]): Promise<number> {
  return page.evaluate(
    (o) =>
      (window as unknown as { __xrEmulation: EmulationApi }).__xrEmulation.shiftAnchors(o[0]!, o[1]!, o[2]!),
    [...offset],
  );
}

export async function playRecording(page: Page): Promise<void> {
  await page.evaluate(() => (window as unknown as { __xrEmulation: EmulationApi }).__xrEmulation.play());
}

/** The recording frame shown now and the recording frames of the camera images handed to the app. */
export async function emulationProgress(
  page: Page,
): Promise<{ index: number; frameCount: number; cameraLog: number[]; appCameraFrames: number }> {
  return page.evaluate(() => {
    const e = (window as unknown as { __xrEmulation: EmulationApi }).__xrEmulation;
    const xr = (window as unknown as { lumbra?: { xr: { cameraFrames: number } | null } }).lumbra?.xr;
    return {
      index: e.driver.index,
      frameCount: e.driver.frames.length,
      cameraLog: [...e.cameraLog],
      appCameraFrames: xr?.cameraFrames ?? -1,
    };
  });
}

/** Ends the session the way the phone's back gesture does (the session's own `end`). */
export async function endSession(page: Page): Promise<void> {
  await page.evaluate(() =>
    (window as unknown as { __xrEmulation: EmulationApi }).__xrEmulation.device.activeSession?.end(),
  );
}

/**
 * Ends the session, waits for the sample to play again, and checks that the AR mode freed what it
 * made: three.js's live geometries and textures back to `before` (programs are a cache: the
 * camera-decode variant may stay), and nothing thrown in the page.
 */
export async function endSessionAndExpectFreed(
  page: Page,
  before: { geometries: number; textures: number },
  pageErrors: readonly string[],
): Promise<void> {
  await endSession(page);
  await waitForApi(page, "api.mode === 'playback' && api.xr === null && api.frame > 3", 60_000);
  await animationFrames(page, 8);
  const after = await page.evaluate(() => window.lumbra!.stats());
  expect(after.geometries).toBe(before.geometries);
  expect(after.textures).toBe(before.textures);
  expect(pageErrors).toEqual([]);
}

/**
 * The sample frame's E⊥sun/E⊥sky in channel `c` that the paving pair should measure when both
 * patches are taken as V = 1: the frame's true sun and sky with the pair's true V (Eq. 6–7).
 */
export function pavingRatioWithUnitV(frame: RecordingFrame, c: number): number {
  const gt = frame.ground_truth!;
  const visibility = gt['sky_visibility'] as Record<string, number>;
  const vl = visibility['paving-lit']!;
  const vs = visibility['paving-shadow']!;
  const cos = frame.sun_direction_world![1]! / Math.hypot(...frame.sun_direction_world!);
  const sky = gt.sky_irradiance![c]!;
  return (gt.sun_irradiance![c]! + ((vl - vs) * sky) / cos) / (vs * sky); // Eq. 6–7 with V = 1
}
