/**
 * The app's WebXR `immersive-ar` mode end to end, under emulation: there is no AR phone here.
 *
 * EMULATED (test/app/xr/emulator.ts): the phone and its browser's WebXR — Meta's IWER for the
 * session, poses, views, anchors, select events and (with @iwer/sem) hit testing against one level
 * ground plane; raw camera access and lighting estimation added by the test layer; the device's
 * pose and camera image driven by the bundled sample recording (examples/sample-recording).
 * REAL: the app, three.js, lumbra's GPU sampler and estimator on real WebGL2 (SwiftShader), the
 * browser, the recording's pixels and its ground truth (Mitsuba renders, bench/scenes).
 *
 * 1. Without camera access: the AR button, a session, the hit test's ground where the camera's
 *    centre ray meets y = 0, taps placing a lit and a shadow patch and the object with anchors
 *    where the test aimed (the object's at the ring, by the hit test's result; the others at their
 *    poses), everything following its anchor when the emulated tracker moves them, the "no camera
 *    pixels" status, a clean end with the GPU objects freed.
 * 2. With camera access: the recording plays through the session; lumbra's estimate against the
 *    ground truth. The app cannot know the patches' sky visibility V (the courtyard's walls hide
 *    ~40 % of the sky; the recording's truth says how much), so it takes V = 1 for both, and by
 *    Eq. 6–7 then estimates E_sky' = V_s·E_sky and E_sun' = E_sun + (V_l − V_s)·E_sky/(n·ŝ): the
 *    ratio E_sun'/E_sky' per channel is predicted from the truth and checked within 15 % on the
 *    clear frames (the tolerance and the cloud phases of test/app/playback/demoPlayback.test.ts, which
 *    says why). The heading: an emulated compass 15° off gives a yaw of 345° (pose azimuth minus
 *    the true heading, with the WMM declination), and the shadow-tip calibration on a virtual
 *    0.5 m pole lit by the recording's ground-truth sun brings it back to the recording's 0°.
 *    The browser's light estimate (emulated from the truth) is read and turned right.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { magneticDeclination } from '../../../src/index.js';
import jpeg from 'jpeg-js';
import {
  animationFrames,
  canvasPixels,
  collectedEstimates,
  collectEstimates,
  discCentreWorld,
  SAMPLE_DIR,
  sampleManifest,
  waitForApi,
} from '../appHarness.js';
import type { LumbraXrState } from '../../../app/src/xr/xrState.js';
import {
  useXrEmulation,
  emulationProgress,
  endSessionAndExpectFreed,
  openEmulatedApp,
  playRecording,
  shiftAnchors,
  tapAt,
  pavingRatioWithUnitV,
  SAMPLE_XR_PATH,
  XR_VIEWPORT,
  enterXr,
} from './xrHarness.js';
import { cloudPhase, luminance } from '../sampleCloud.js';

const SAMPLE = SAMPLE_DIR;

const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
const centre = (id: string): [number, number, number] => discCentreWorld(manifest, id);
const OBJECT_AT: [number, number, number] = [0.3, 0, -2.954]; // the recording's app.virtual_object_world
async function xrState(page: Page): Promise<LumbraXrState> {
  return page.evaluate(() => JSON.parse(JSON.stringify(window.lumbra!.xr)) as LumbraXrState);
}

/** Where the recording's frame-0 camera's centre ray meets the ground y = 0 (the reticle's hit). */
function centreRayOnGround(): [number, number, number] {
  const m = frame0.camera.world_from_camera;
  // origin (m12, m13, m14) + t·(−m8, −m9, −m10) with y = 0.
  const t = m[13]! / m[9]!;
  return [m[12]! - t * m[8]!, 0, m[14]! - t * m[10]!];
}

/** Taps the lit and the shadow patch, then the object at `objectAt`; waits for the three anchors. */
async function placeAll(page: Page, objectAt: readonly number[]): Promise<void> {
  await waitForApi(page, 'api.xr?.groundFound === true', 60_000);
  for (const point of [centre('paving-lit'), centre('paving-shadow'), objectAt]) await tapAt(page, point);
  await waitForApi(
    page,
    "api.xr.placed.length === 3 && api.xr.placed.every((p) => p.anchor === 'anchored')",
    30_000,
  );
}

function expectPlaced(state: LumbraXrState, objectAt: readonly number[]): void {
  expect(state.placed.map((p) => p.role)).toEqual(['lit', 'shadow', 'object']);
  const targets = [centre('paving-lit'), centre('paving-shadow'), objectAt];
  state.placed.forEach((p, i) => {
    // The tap's ray met the hit-tested plane y = 0 where the test aimed it.
    for (let c = 0; c < 3; c++)
      expect(Math.abs(p.positionWorld[c]! - targets[i]![c]!), `${p.id}[${c}]`).toBeLessThan(1e-3);
  });
}

describe('AR mode under WebXR emulation', () => {
  const xr = useXrEmulation();

  it('without camera access: finds the ground, places anchored patches and the object, says there are no camera pixels, ends cleanly', async () => {
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      { cameraAccess: false, lightEstimation: null, recordingUrl: '/examples/sample-recording/' },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    const before = await enterXr(page);
    const start = await xrState(page);
    expect(start.features).toEqual({
      cameraAccess: false,
      anchors: true,
      lightEstimation: false,
      domOverlay: true,
      planeDetection: false,
    });
    expect(start.referenceSpace).toBe('local-floor');
    const expectedReticle = centreRayOnGround();
    for (let c = 0; c < 3; c++)
      expect(Math.abs(start.reticleWorld[c]! - expectedReticle[c]!)).toBeLessThan(1e-3);
    // The object at the ring: that tap's ray is the hit test's own, so its result makes the anchor.
    await placeAll(page, start.reticleWorld);
    const placed = await xrState(page);
    expectPlaced(placed, start.reticleWorld);
    expect(placed.placed.map((p) => p.anchoredBy)).toEqual(['pose', 'pose', 'hit-test']);
    // The tracker corrects its map: everything placed follows its anchor.
    expect(await shiftAnchors(page, [0.05, 0, -0.02])).toBe(3);
    await animationFrames(page, 4);
    const moved = await xrState(page);
    moved.placed.forEach((p, i) => {
      const was = placed.placed[i]!.positionWorld;
      expect(
        Math.abs(p.positionWorld[0]! - was[0]! - 0.05) + Math.abs(p.positionWorld[2]! - was[2]! + 0.02),
        p.id,
      ).toBeLessThan(1e-6);
    });
    expect(placed.status).toBe('no-camera-pixels');
    expect(placed.cameraFrames).toBe(0);
    expect(placed.reason).toMatch(/no camera pixels/);
    await expect
      .poll(() => page.locator('#xr-status').textContent(), { timeout: 30_000 })
      .toMatch(/no camera pixels/);
    expect(await page.evaluate(() => window.lumbra!.estimate.count)).toBe(0);
    await endSessionAndExpectFreed(page, before, errors); // reticle, outlines and the rest freed
    await context.close();
  }, 300_000);

  it('with camera access: estimates from the recording’s frames within 15 % of the ground truth, and calibrates the heading from a shadow', async () => {
    const truthSun = frame0.ground_truth!.sun_irradiance!;
    const truthSky = frame0.ground_truth!.sky_irradiance!;
    const sunWorld = frame0.sun_direction_world!;
    const lightEstimation = {
      sunDirectionWorld: [...sunWorld] as [number, number, number],
      sunIrradiance: [...truthSun] as [number, number, number],
      skyIrradiance: [...truthSky] as [number, number, number],
    };
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      { cameraAccess: true, lightEstimation, recordingUrl: '/examples/sample-recording/' },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    const before = await enterXr(
      page,
      "api.mode === 'xr' && api.xr?.groundFound === true && api.xr.cameraFrames > 2",
    );
    expect((await xrState(page)).features).toEqual({
      cameraAccess: true,
      anchors: true,
      lightEstimation: true,
      domOverlay: true,
      planeDetection: false,
    });

    // The browser's estimate, read and turned into the world: direction and ambient exact.
    const light = (await xrState(page)).lightEstimate!;
    expect(light.hasEstimate).toBe(true);
    const sunNorm = Math.hypot(...sunWorld);
    for (let c = 0; c < 3; c++) {
      expect(Math.abs(light.primaryDirectionWorld[c]! - sunWorld[c]! / sunNorm)).toBeLessThan(1e-6);
      expect(Math.abs(light.ambientIrradianceUp[c]! / truthSky[c]! - 1)).toBeLessThan(1e-4); // R&H's constants, 6 digits
    }
    await expect
      .poll(() => page.locator('#xr-status').textContent(), { timeout: 30_000 })
      .toMatch(/browser light: primary .* 0\.0° from lumbra's sun/);

    // Compass 15° off: magnetic = true + 15° − declination; W3C alpha = 360° − heading (β 60°, γ 0).
    const forward = [-frame0.camera.world_from_camera[8]!, -frame0.camera.world_from_camera[10]!];
    const trueHeading = (Math.atan2(forward[0]!, -forward[1]!) * 180) / Math.PI;
    const declination = magneticDeclination({
      latitudeDeg: manifest.location.latitude_deg,
      longitudeDeg: manifest.location.longitude_deg,
      timeMs: Date.parse(frame0.time_utc as string),
    }).declinationDeg;
    const alpha = (((360 - (trueHeading + 15 - declination)) % 360) + 360) % 360;
    await page.evaluate((a) => {
      for (let i = 0; i < 3; i++)
        window.dispatchEvent(
          new DeviceOrientationEvent('deviceorientationabsolute', {
            alpha: a,
            beta: 60,
            gamma: 0,
            absolute: true,
          }),
        );
    }, alpha);
    const compass = await xrState(page);
    expect(compass.headingSource).toBe('compass');
    expect(Math.abs(compass.worldYawDeg - 345)).toBeLessThan(0.01);

    // Shadow-tip calibration: a 0.5 m pole at the object's spot under the recording's sun.
    await page.evaluate(() => window.lumbra!.startHeadingCalibration());
    const t = 0.5 / sunWorld[1]!;
    await tapAt(page, OBJECT_AT);
    await tapAt(page, [OBJECT_AT[0] - t * sunWorld[0]!, 0, OBJECT_AT[2] - t * sunWorld[2]!]);
    const calibrated = await xrState(page);
    expect(calibrated.headingSource, calibrated.headingReason).toBe('shadow-tip');
    // lumbra's SPA against the generator's sun (frame 0): well under a tenth of a degree apart.
    const yaw = calibrated.worldYawDeg > 180 ? calibrated.worldYawDeg - 360 : calibrated.worldYawDeg;
    expect(Math.abs(yaw - manifest.world_yaw_deg)).toBeLessThan(0.1);

    await placeAll(page, OBJECT_AT);
    expectPlaced(await xrState(page), OBJECT_AT);
    // What the person sees: the camera image behind the scene, upright and in its own colours
    // (raw sRGB bytes decoded in the shader, encoded once on output), but where the object, its
    // shadow, the outlines and the ring are: most pixels within 3 codes of the frame's JPEG
    // (jpeg-js here, Chromium's decoder there: they differ by a code or two).
    await animationFrames(page, 8);
    const shown = await canvasPixels(page);
    const jpegFrame = jpeg.decode(readFileSync(join(SAMPLE, frame0.image!)), { useTArray: true });
    expect([shown.width, shown.height]).toEqual([jpegFrame.width, jpegFrame.height]);
    let close = 0;
    for (let i = 0; i < shown.data.length; i += 4) {
      if ([0, 1, 2].every((c) => Math.abs(shown.data[i + c]! - jpegFrame.data[i + c]!) <= 3)) close++;
    }
    const closeShare = close / (shown.width * shown.height);
    console.log(
      `AR (emulated): ${(100 * closeShare).toFixed(1)} % of the canvas within 3 codes of the camera frame`,
    );
    expect(closeShare).toBeGreaterThan(0.8);
    await collectEstimates(page);
    await playRecording(page);
    await waitForApi(
      page,
      'window.__xrEmulation.driver.index === window.__xrEmulation.driver.frames.length - 1',
      240_000,
    );
    await animationFrames(page, 6);
    // The estimates first: the camera log read after them covers every frame they name (the
    // emulator goes on handing out its last image, so a log read first can end before them).
    const estimates = await collectedEstimates(page);
    const progress = await emulationProgress(page);
    // Every camera image handed out in XR mode is one the app measured, in order.
    expect(progress.appCameraFrames).toBe(progress.cameraLog.length);
    const t0 = Date.parse(frame0.time_utc as string);
    const clearSun = luminance(truthSun);
    let worst = 0;
    let clear = 0;
    let covered = 0;
    for (const e of estimates) {
      const index = progress.cameraLog[e.frame]!;
      const f = manifest.frames[index]!;
      const timeS = (Date.parse(f.time_utc as string) - t0) / 1000;
      const p = cloudPhase(timeS);
      if (p === 'edge' || index === 0) continue; // frame 0 is also where the test tapped and waited
      expect(e.hasEstimate, `camera frame ${e.frame} (recording ${index}): ${e.reason}`).toBe(true);
      if (p === 'covered') {
        covered++;
        expect(luminance(e.sunIrradiance), `recording frame ${index}, under the cloud`).toBeLessThan(
          0.15 * clearSun,
        );
        continue;
      }
      clear++;
      for (let c = 0; c < 3; c++) {
        const predicted = pavingRatioWithUnitV(f, c);
        worst = Math.max(worst, Math.abs(e.sunIrradiance[c]! / e.skyIrradiance[c]! / predicted - 1));
      }
    }
    console.log(
      `AR (emulated): ${estimates.length} estimates over ${progress.cameraLog.length} camera frames (${clear} clear, ${covered} covered); worst E⊥sun/E⊥sky error against the V = 1 prediction ${(100 * worst).toFixed(1)} %`,
    );
    expect(clear).toBeGreaterThan(100);
    expect(covered).toBeGreaterThan(40);
    expect(worst).toBeLessThan(0.15);

    await endSessionAndExpectFreed(page, before, errors);
    await context.close();
  }, 480_000);
});
