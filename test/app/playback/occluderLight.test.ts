/**
 * The planes' light on the shadow catcher in playback (app/src/view/augmentedView.ts). The bundled
 * sample (version 3: its courtyard's walls, bench and planter are 36 `planes`) says its renders
 * hold direct light only (`app.light_transport` "direct"), so the app leaves the planes' light out
 * there: its real shadows have none. The same recording without that statement (its first 30
 * frames, opened as a folder) is what a real recording with planes is, and there the
 * catcher's `occluderIrradiance` the app sets equals E_occ = π·Σ F_i·L_i computed here in Node by
 * the core (src/estimate/occluderIrradiance.ts, whose own test checks it against the closed-form
 * form factor of a wall) from the manifest's planes, the object's foot and the estimate the page
 * reports in the same event (filtered E⊥sun, E⊥sky, ŝ and the patches' radiances; faces modelled
 * with DEFAULT_SURFACE_ALBEDO), and the catcher's V*_s is 1 − Σ F_i there (the sky the planes' light
 * replaces). It follows the object when it moves, goes off (null, V*_s 1) when the page
 * switches it off (`setOccluderLight(false)`, or `surfaces=off` in the URL), and a recording
 * without planes leaves it null and V*_s 1 (the plain Eq. 15 catcher).
 *
 * Tolerance: 1e-9 relative. The page and Node run the same double-precision arithmetic on the same
 * inputs (the snapshot's numbers pass through JSON exactly); the catcher keeps the value in a
 * three.js Color (doubles). Not zero only because the two engines' Math.atan/acos may differ in
 * the last bit.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import {
  DEFAULT_SURFACE_ALBEDO,
  manifestPolygons,
  OccluderIrradianceAt,
  type RecordingManifest,
  type Vec3,
} from '../../../src/index.js';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import {
  APP_VIEWPORT,
  appPath,
  type LumbraEstimate,
  openRecordingFolder,
  sampleManifest,
  sampleRecordingFolder,
  waitForApi,
} from '../appHarness.js';

interface Seen {
  estimate: LumbraEstimate;
  occluderIrradiance: Vec3 | null;
  skyVisibilityBefore: number;
}

/** At the next estimate that has one: the page's snapshot and the catcher's value, read together. */
async function nextEstimate(page: Page): Promise<Seen> {
  return page.evaluate(
    () =>
      new Promise<Seen>((resolve) => {
        const api = window.lumbra!;
        const listener = (): void => {
          if (!api.estimate.hasEstimate) return;
          api.events.removeEventListener('estimate', listener);
          resolve(
            JSON.parse(
              JSON.stringify({
                estimate: api.estimate,
                occluderIrradiance: api.occluderIrradiance(),
                skyVisibilityBefore: api.catcherSkyVisibilityBefore(),
              }),
            ) as Seen,
          );
        };
        api.events.addEventListener('estimate', listener);
      }),
  );
}

function coreAt(manifest: RecordingManifest, footWorld: Vec3): OccluderIrradianceAt {
  const at = new OccluderIrradianceAt();
  at.setPolygons(manifestPolygons(manifest));
  at.setPoint(footWorld, manifest.ground_plane.normal);
  return at;
}

/** E_occ from the core, in Node, at `footWorld` on level ground under the page's estimate. */
function expectedAt(manifest: RecordingManifest, footWorld: Vec3, e: LumbraEstimate): Vec3 {
  return coreAt(manifest, footWorld).irradiance(
    {
      sunIrradiance: e.sunIrradiance,
      skyIrradiance: e.skyIrradiance,
      sunDirectionWorld: e.sunDirectionWorld,
      groundRadianceLit: e.groundRadianceLit,
      groundRadianceShadow: e.groundRadianceShadow,
    },
    DEFAULT_SURFACE_ALBEDO,
  ) as Vec3;
}

function expectSame(actual: Vec3 | null, expected: Vec3): void {
  expect(actual).not.toBeNull();
  for (let c = 0; c < 3; c++) expect(Math.abs(actual![c]! - expected[c]!)).toBeLessThan(1e-9 * expected[c]!);
}

/** The sample as a recording whose frames would hold bounce light: no `app.light_transport`. */
const withBounce = (m: RecordingManifest): RecordingManifest => {
  const { light_transport: _direct, ...app } = m.app!;
  return { ...m, app: { ...app, name: app.name } };
};
const BOUNCE_FRAMES = 30;

describe("the catcher takes the recording's planes' light", () => {
  let harness: BrowserHarness;
  let page: Page;
  let dir: string;
  const errors: string[] = [];

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-occluder-light-'));
    harness = await startBrowserHarness();
    page = await harness.openPage(appPath({ pace: 'every-frame', sky: '8' }), APP_VIEWPORT);
    page.on('pageerror', (error) => errors.push(error.message));
    await waitForApi(page, "api.mode === 'playback' && api.frame >= 0");
  }, 180_000);

  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  it("the bundled sample: direct light only, so no planes' light", async () => {
    expect(sampleManifest().app!['light_transport']).toBe('direct');
    const seen = await nextEstimate(page);
    expect(seen.estimate.hasEstimate).toBe(true);
    expect(seen.occluderIrradiance).toBeNull();
    expect(seen.skyVisibilityBefore).toBe(1);
    expect(errors).toEqual([]);
  }, 180_000);

  it("with bounce light: E_occ at the object's foot as the core computes it, following the object", async () => {
    const manifest = withBounce(sampleManifest());
    expect(manifest.planes?.length).toBe(36);
    await openRecordingFolder(
      page,
      sampleRecordingFolder(dir, 'bounce', BOUNCE_FRAMES, withBounce),
      BOUNCE_FRAMES,
    );
    // Where the app places the object: the recording's app.virtual_object_world.
    const foot = JSON.parse(String(manifest.app!['virtual_object_world'])) as Vec3;
    const first = await nextEstimate(page);
    const expected = expectedAt(manifest, foot, first.estimate);
    console.log(
      `E_occ at the object (frame ${first.estimate.frame}): ${first.occluderIrradiance?.map((x) => x.toFixed(5)).join(' ')} vs core ${expected.map((x) => x.toFixed(5)).join(' ')}; E⊥sky ${first.estimate.skyIrradiance.map((x) => x.toFixed(4)).join(' ')}`,
    );
    // The courtyard's walls hide ~37 % of the hemisphere there: their light is not negligible.
    expect(expected[1]).toBeGreaterThan(0.05 * first.estimate.skyIrradiance[1]!);
    expectSame(first.occluderIrradiance, expected);
    // … and the sky the planes hide taken out of the catcher's "before": V*_s = 1 − Σ F_i.
    expect(Math.abs(first.skyVisibilityBefore - (1 - coreAt(manifest, foot).blocked))).toBeLessThan(1e-9);

    // Moved 2.3 m west and 1 m south, nearer plane 13 (its share 0.13 instead of 0.07).
    const moved: Vec3 = [-2, 0, -2];
    await page.evaluate((p) => window.lumbra!.placeObject(p), moved);
    const after = await nextEstimate(page);
    const expectedMoved = expectedAt(manifest, moved, after.estimate);
    expect(Math.abs(expectedMoved[1] / expectedAt(manifest, foot, after.estimate)[1] - 1)).toBeGreaterThan(
      0.02,
    );
    expectSame(after.occluderIrradiance, expectedMoved);
    expect(Math.abs(after.skyVisibilityBefore - (1 - coreAt(manifest, moved).blocked))).toBeLessThan(1e-9);

    // Switched off: the plain catcher; back on: the value again.
    await page.evaluate(() => window.lumbra!.setOccluderLight(false));
    expect(await page.evaluate(() => window.lumbra!.occluderIrradiance())).toBeNull();
    expect(await page.evaluate(() => window.lumbra!.catcherSkyVisibilityBefore())).toBe(1);
    await page.evaluate(() => window.lumbra!.setOccluderLight(true));
    const again = await nextEstimate(page);
    expectSame(again.occluderIrradiance, expectedAt(manifest, moved, again.estimate));
    expect(errors).toEqual([]);
  }, 180_000);

  it("surfaces=off in the URL: no planes' light, bounce or not", async () => {
    const off = await harness.openPage(
      appPath({ pace: 'every-frame', sky: '8', surfaces: 'off' }),
      APP_VIEWPORT,
    );
    off.on('pageerror', (error) => errors.push(error.message));
    await waitForApi(off, "api.mode === 'playback' && api.frame >= 0");
    await openRecordingFolder(off, join(dir, 'bounce'), BOUNCE_FRAMES);
    const seen = await nextEstimate(off);
    expect(seen.estimate.hasEstimate).toBe(true);
    expect(seen.occluderIrradiance).toBeNull();
    expect(seen.skyVisibilityBefore).toBe(1);
    await off.close();
    expect(errors).toEqual([]);
  }, 180_000);

  it('a recording without planes: null, the plain catcher', async () => {
    const folder = sampleRecordingFolder(dir, 'no-planes', 3, (m) => {
      const { planes: _planes, ...withoutPlanes } = withBounce(m);
      return { ...withoutPlanes, version: 2 };
    });
    await openRecordingFolder(page, folder, 3);
    const seen = await nextEstimate(page);
    expect(seen.estimate.hasEstimate).toBe(true);
    expect(seen.occluderIrradiance).toBeNull();
    expect(seen.skyVisibilityBefore).toBe(1);
    expect(errors).toEqual([]);
  }, 180_000);
});
