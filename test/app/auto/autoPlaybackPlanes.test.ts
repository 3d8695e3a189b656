/**
 * Auto in playback of a version 3 recording with planes: the recording's `planes` reach the
 * proposer (proposePairs' `occludersWorld`), so no proposal is made on what a frame sees of one.
 *
 * The recording: the bundled sample's first three frames (pixels, poses, sun: Mitsuba's), opened
 * as a folder, its manifest made version 3 with one plane, the low wall of lowWall.ts (0.4 m high,
 * 1.75 m in front of the first frame's camera, where the proposals fall without planes; the
 * pictures show paving there). Real: the app's playback, its worker, proposePairs.
 *
 * Expected from the geometry (lowWall.ts's ray–rectangle test on the first frame's camera):
 * without planes the core's proposals on that frame hold thousands of wall pixels; with them, no
 * pixel of any rectangle Auto measures sees the wall, and all see the ground.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import {
  APP_VIEWPORT,
  appPath,
  openRecordingFolder,
  sampleRecordingFolder,
  waitForApi,
} from '../appHarness.js';
import { expectOfferOffTheWall, plainProposalsOnWall, WALL_POLYGON, type AutoOffer } from './lowWall.js';

const FRAMES = 3;

describe('Auto in playback of a recording with planes', () => {
  let harness: BrowserHarness;
  let page: Page;
  let dir: string;
  const errors: string[] = [];

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-auto-planes-'));
    harness = await startBrowserHarness();
    page = await harness.openPage(appPath({ sky: '8' }), APP_VIEWPORT);
    page.on('pageerror', (error) => errors.push(error.message));
    await waitForApi(page, "api.mode === 'playback' && api.frame >= 0");
  }, 180_000);

  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  it('proposes nothing on what the frame sees of a recording plane', async () => {
    const plain = await plainProposalsOnWall();
    console.log(
      `Auto playback planes: without planes, ${plain.onWall} proposed pixels see the wall (core, frame 0)`,
    );
    expect(plain.status).toBe('ok');
    expect(plain.onWall).toBeGreaterThan(1000);

    const folder = sampleRecordingFolder(dir, 'planes', FRAMES, (sample) => ({
      ...sample,
      version: 3,
      planes: [{ id: 'low-wall', polygon: WALL_POLYGON, orientation: 'vertical', source: 'test' }],
    }));
    await openRecordingFolder(page, folder, FRAMES);
    await page.evaluate(() => {
      window.lumbra!.pause();
      window.lumbra!.seek(0);
    });
    await waitForApi(page, 'api.frame === 0');

    await page.locator('#auto').click();
    await waitForApi(
      page,
      "api.auto.state === 'offered' || (api.auto.state === 'idle' && api.auto.proposalCount > 0)",
      120_000,
    );
    const offered = await page.evaluate(
      () => JSON.parse(JSON.stringify((window.lumbra as unknown as { auto: AutoOffer }).auto)) as AutoOffer,
    );
    expectOfferOffTheWall(offered, 'Auto playback planes');
    await page.locator('#auto-accept').click();
    await waitForApi(page, "api.auto.state === 'on'");
    expect(errors).toEqual([]);
  }, 240_000);
});
