/**
 * AR mode with WebXR plane detection, under emulation: the patches' sky visibility from the
 * planes the session reports, and the estimate it gives.
 *
 * EMULATED (test/app/xr/emulator.ts): IWER's session; @iwer/sem's synthetic environment holding
 * the ground and the bundled sample's four courtyard walls (bench/scenes/lumbra_scenes/layouts.py,
 * `courtyard`: the walls' inner faces, x = ±6 m, z = −9 m and 2 m, 4.5, 3.5 and 7 m high), which
 * plane detection reports; the camera image and pose from the sample recording.
 * REAL: the app, its plane reading (app/src/xr/xrPlanes.ts), lumbra's form factor, sampler and
 * estimator on WebGL2 (SwiftShader), the recording's pixels and Mitsuba's ground truth.
 *
 * Expected values, from outside lumbra:
 * - each patch's V at its centre: 1 minus the four walls' form factors, each the sum of two
 *   rectangles of Howell's closed form for a plane element and a perpendicular rectangle with an
 *   edge in the element's plane (A Catalog of Radiation Heat Transfer Configuration Factors):
 *   F = 1/(2π)·[atan(1/Y) − Y/√(X²+Y²)·atan(1/√(X²+Y²))], X = h/b, Y = d/b; within 0.003 (the app
 *   averages V over the 0.15 m disc);
 * - against the recording's ray-traced V (Mitsuba, which also sees the bench, the planter, a
 *   person and a lamp post that are no planes here): within 0.03;
 * - the V labels on the outlines: the same V, to two decimals;
 * - a recording of the session: version 3 with the five planes and no patch V; the core's
 *   patchSkyVisibility on the file, and the command line's `lumbra estimate --recording`, give
 *   the app's V (to 1e-9, and to the command line's four decimals);
 * - the estimate on a clear frame: E⊥sun/E⊥sky within 15 % of the ground truth per channel (the
 *   tolerance of xrMode.test.ts), where V = 1 (no planes) is predicted to be off by > 50 %;
 * - the shadow catcher's planes' light at the object's foot (`occluderIrradiance`, and
 *   `skyVisibilityBefore` = 1 − Σ F_i): the core's OccluderIrradianceAt on the recording's planes,
 *   the object's anchored point and the estimate the page reported in the same event, within 1e-6
 *   relative (the ground normal comes from a float32 hit pose, normalised by three.js in the page
 *   and by a division here).
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { LumbraXrState } from '../../../app/src/xr/xrState.js';
import {
  DEFAULT_SURFACE_ALBEDO,
  manifestPolygons,
  OccluderIrradianceAt,
  patchSkyVisibility,
  type Vec3,
} from '../../../src/index.js';
import { readRecording } from '../../../src/node/recordingFiles.js';
import { lumbra } from '../../cli/cliHarness.js';
import {
  animationFrames,
  collectedEstimates,
  collectEstimates,
  discCentreWorld,
  type LumbraEstimate,
  sampleManifest,
  waitForApi,
} from '../appHarness.js';
import type { EmulatedWall } from './emulator.js';
import {
  useXrEmulation,
  endSessionAndExpectFreed,
  openEmulatedApp,
  tapAt,
  SAMPLE_XR_PATH,
  XR_VIEWPORT,
  enterXr,
} from './xrHarness.js';

const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
const UP: Vec3 = [0, 1, 0];
const WALLS: EmulatedWall[] = [
  { atZ: 2, x0: -6, x1: 6, heightM: 7 },
  { atZ: -9, x0: -6, x1: 6, heightM: 3.5 },
  { atX: -6, z0: -9, z1: 2, heightM: 4.5 },
  { atX: 6, z0: -9, z1: 2, heightM: 4.5 },
];

/** Howell: a plane element and a perpendicular rectangle b wide, h high, at distance d, opposite a corner. */
function perpendicularCorner(b: number, h: number, d: number): number {
  if (!(b > 0)) return 0;
  const X = h / b;
  const Y = d / b;
  const r = Math.hypot(X, Y);
  return (Math.atan(1 / Y) - (Y / r) * Math.atan(1 / r)) / (2 * Math.PI);
}

/** V at a ground point inside the courtyard: the walls do not overlap as seen from inside. */
function expectedV([x, , z]: readonly [number, number, number]): number {
  let blocked = 0;
  for (const w of WALLS) {
    if ('atZ' in w)
      blocked +=
        perpendicularCorner(x - w.x0, w.heightM, Math.abs(w.atZ - z)) +
        perpendicularCorner(w.x1 - x, w.heightM, Math.abs(w.atZ - z));
    else
      blocked +=
        perpendicularCorner(z - w.z0, w.heightM, Math.abs(w.atX - x)) +
        perpendicularCorner(w.z1 - z, w.heightM, Math.abs(w.atX - x));
  }
  return 1 - blocked;
}

async function xrState(page: Page): Promise<LumbraXrState> {
  return page.evaluate(() => JSON.parse(JSON.stringify(window.lumbra!.xr)) as LumbraXrState);
}

describe('AR mode with plane detection (emulated)', () => {
  const xr = useXrEmulation();

  let dir: string;
  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-xr-planes-'));
  }, 180_000);

  afterAll(async () => {
    rmSync(dir, { recursive: true, force: true });
  });

  it('gives patches beside walls the V the form factor predicts, and the estimate the truth', async () => {
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      {
        cameraAccess: true,
        lightEstimation: null,
        recordingUrl: '/examples/sample-recording/',
        walls: WALLS,
      },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    const before = await enterXr(
      page,
      "api.mode === 'xr' && api.xr?.groundFound === true && api.xr.cameraFrames > 2 && api.xr.planeCount === 5",
    );
    expect((await xrState(page)).features.planeDetection).toBe(true);
    const lit = discCentreWorld(manifest, 'paving-lit');
    const shadow = discCentreWorld(manifest, 'paving-shadow');
    for (const point of [lit, shadow, [0.3, 0, -2.954] as const]) await tapAt(page, point);
    await waitForApi(page, 'api.xr.placed.length === 3 && api.xr.patchSkyVisibility.length === 2', 30_000);
    const state = await xrState(page);
    const truthV = frame0.ground_truth!['sky_visibility'] as Record<string, number>;
    const got = Object.fromEntries(state.patchSkyVisibility.map((p) => [p.id, p]));
    console.log(
      `AR planes (emulated): V lit ${got['lit-1']!.skyVisibility.toFixed(4)} (Howell ${expectedV(lit).toFixed(4)}, Mitsuba ${truthV['paving-lit']}), shadow ${got['shadow-1']!.skyVisibility.toFixed(4)} (Howell ${expectedV(shadow).toFixed(4)}, Mitsuba ${truthV['paving-shadow']})`,
    );
    for (const [id, point, truth] of [
      ['lit-1', lit, truthV['paving-lit']!],
      ['shadow-1', shadow, truthV['paving-shadow']!],
    ] as const) {
      expect(got[id]!.source).toBe('planes');
      expect(Math.abs(got[id]!.skyVisibility - expectedV(point))).toBeLessThan(0.003);
      expect(Math.abs(got[id]!.skyVisibility - truth)).toBeLessThan(0.03);
    }
    // Each outline's label reads the V the sampler has from the planes (the form factor's).
    await animationFrames(page, 2);
    const labels = await page.evaluate(() => window.lumbra!.patchLabels());
    expect(labels.map((l) => l.id)).toEqual(['lit-1', 'shadow-1']);
    for (const [label, point] of [
      [labels[0]!, lit],
      [labels[1]!, shadow],
    ] as const) {
      expect(label.visible, label.id).toBe(true);
      expect(label.skyVisibility, label.id).toBeCloseTo(got[label.id]!.skyVisibility, 9);
      expect(Math.abs(label.skyVisibility - expectedV(point)), label.id).toBeLessThan(0.003);
      expect(label.text, label.id).toBe(`V ${got[label.id]!.skyVisibility.toFixed(2)}`);
    }
    await expect
      .poll(() => page.locator('#xr-status').textContent(), { timeout: 30_000 })
      .toMatch(/sky visibility \(5 planes\): lit-1 0\.\d\d \(planes\), shadow-1 0\.\d\d \(planes\)/);

    // The estimate on the (clear) first frame, held by the paused recording.
    await collectEstimates(page);
    await waitForApi(page, 'window.__estimates.length >= 10', 120_000);
    await animationFrames(page, 2);
    const estimates = (await collectedEstimates(page)).slice(-5);
    const gt = frame0.ground_truth!;
    const cos = frame0.sun_direction_world![1]! / Math.hypot(...frame0.sun_direction_world!);
    const [vl, vs] = [truthV['paving-lit']!, truthV['paving-shadow']!];
    for (const e of estimates) {
      expect(e.hasEstimate, e.reason).toBe(true);
      for (let c = 0; c < 3; c++) {
        const sky = gt.sky_irradiance![c]!;
        const truthRatio = gt.sun_irradiance![c]! / sky;
        const withoutPlanes = (gt.sun_irradiance![c]! + ((vl - vs) * sky) / cos) / (vs * sky); // Eq. 6–7, V = 1
        expect(Math.abs(withoutPlanes / truthRatio - 1)).toBeGreaterThan(0.5);
        expect(Math.abs(e.sunIrradiance[c]! / e.skyIrradiance[c]! / truthRatio - 1)).toBeLessThan(0.15);
      }
    }
    // The planes' light on the catcher at the object's foot, read in one estimate event with the
    // estimate it was computed from (checked against the core below, on the recording's planes).
    const atObject = await page.evaluate(
      () =>
        new Promise<{ estimate: LumbraEstimate; irradiance: Vec3 | null; skyVisibilityBefore: number }>(
          (resolve) => {
            const api = window.lumbra!;
            const listener = (): void => {
              if (!api.estimate.hasEstimate) return;
              api.events.removeEventListener('estimate', listener);
              resolve(
                JSON.parse(
                  JSON.stringify({
                    estimate: api.estimate,
                    irradiance: api.occluderIrradiance(),
                    skyVisibilityBefore: api.catcherSkyVisibilityBefore(),
                  }),
                ),
              );
            };
            api.events.addEventListener('estimate', listener);
          },
        ),
    );
    const e = estimates.at(-1)!;
    console.log(
      `AR planes (emulated): E⊥sun/E⊥sky ${[0, 1, 2].map((c) => (e.sunIrradiance[c]! / e.skyIrradiance[c]!).toFixed(3)).join(' ')}, truth ${[0, 1, 2].map((c) => (gt.sun_irradiance![c]! / gt.sky_irradiance![c]!).toFixed(3)).join(' ')}`,
    );

    // A recording of the session carries the planes (version 3) and no V of its own: the core and
    // the command line compute from it the V the app used.
    const record = page.locator('#record');
    await page.waitForFunction(
      () => !(document.getElementById('record') as HTMLButtonElement).disabled,
      undefined,
      { timeout: 30_000 },
    );
    await record.dispatchEvent('click'); // IWER's passthrough layer covers the page (xrRecordSession.test.ts)
    await page.waitForFunction(
      () => /^Stop · [1-9] s/.test(document.getElementById('record')!.textContent ?? ''),
      undefined,
      { timeout: 60_000, polling: 100 },
    );
    const download = page.waitForEvent('download', { timeout: 60_000 });
    await record.dispatchEvent('click');
    const zipFile = join(dir, (await download).suggestedFilename());
    await (await download).saveAs(zipFile);
    const recorded = readRecording(zipFile).manifest; // the core's zip reader and validator
    expect(recorded.version).toBe(3);
    expect(recorded.planes!.map((p) => p.source)).toEqual(Array(5).fill('webxr-plane-detection'));
    expect(recorded.planes!.filter((p) => p.orientation === 'vertical')).toHaveLength(4);
    const arV = (await xrState(page)).patchSkyVisibility;
    const cli = await lumbra(['estimate', '--recording', zipFile]);
    expect(cli.code, cli.stderr).toBe(0);
    for (const patch of recorded.patches) {
      expect(patch.sky_visibility, patch.id).toBeUndefined();
      const ar = arV.find((p) => p.id === patch.id)!;
      const normal = patch.shape.type === 'disc' ? patch.shape.normal : ([0, 1, 0] as const);
      const fromFile = patchSkyVisibility(patch, normal, recorded.planes);
      expect(fromFile.source, patch.id).toBe('planes');
      expect(Math.abs(fromFile.skyVisibility - ar.skyVisibility), patch.id).toBeLessThan(1e-9);
      expect(cli.stderr).toContain(`${patch.id} ${ar.skyVisibility.toFixed(4)} (planes)`);
    }
    console.log(`AR recording with planes: ${cli.stderr.trim().split('\n')[0]}`);
    // E_occ at the object's foot: the core on the planes the app used (the file's), the object's
    // anchored point and the hit test's ground normal (the patches', normalised as three.js does).
    const objectWorld = (await xrState(page)).placed.find((p) => p.role === 'object')!.positionWorld;
    const hitNormal = recorded.patches[0]!.shape.type === 'disc' ? recorded.patches[0]!.shape.normal : UP;
    const length = Math.hypot(...hitNormal);
    const at = new OccluderIrradianceAt();
    at.setPolygons(manifestPolygons(recorded));
    at.setPoint(objectWorld, [hitNormal[0] / length, hitNormal[1] / length, hitNormal[2] / length]);
    const ae = atObject.estimate;
    const expectedOcc = at.irradiance(
      {
        sunIrradiance: ae.sunIrradiance,
        skyIrradiance: ae.skyIrradiance,
        sunDirectionWorld: ae.sunDirectionWorld,
        groundRadianceLit: ae.groundRadianceLit,
        groundRadianceShadow: ae.groundRadianceShadow,
      },
      DEFAULT_SURFACE_ALBEDO,
    );
    console.log(
      `AR planes (emulated): E_occ at the object ${atObject.irradiance?.map((x) => x.toFixed(5)).join(' ')} (core ${expectedOcc.map((x) => x.toFixed(5)).join(' ')}), V*_s ${atObject.skyVisibilityBefore.toFixed(4)}`,
    );
    expect(atObject.irradiance).not.toBeNull();
    expect(expectedOcc[1]).toBeGreaterThan(0.05 * ae.skyIrradiance[1]!);
    for (let c = 0; c < 3; c++)
      expect(Math.abs(atObject.irradiance![c]! - expectedOcc[c]!)).toBeLessThan(1e-6 * expectedOcc[c]!);
    expect(Math.abs(atObject.skyVisibilityBefore - (1 - at.blocked))).toBeLessThan(1e-6);
    await endSessionAndExpectFreed(page, before, errors);
    await context.close();
  }, 480_000);
});
