/**
 * Auto in AR with plane detection, under WebXR emulation: the detected planes reach the proposer
 * (proposePairs' `occludersWorld`), so no proposal is made on what the camera sees of a plane.
 *
 * EMULATED (test/app/xr/emulator.ts): IWER's session, the sample recording's first frame as the
 * camera image and pose (the recording is held there), and a synthetic environment holding the
 * ground and one low wall that plane detection reports (lowWall.ts: 0.4 m high, 1.75 m in front of
 * the camera, where the proposals fall without planes; the picture shows paving there).
 * REAL: the app, its plane reading (app/src/xr/xrPlanes.ts), the worker and proposePairs on the
 * camera image read back from WebGL2 (SwiftShader).
 *
 * Expected from the geometry, not from lumbra: a pixel sees the wall when its ray from the camera
 * (the recording's pose and intrinsics, which the emulated view has) meets the wall's rectangle
 * before the ground plane y = 0 (lowWall.ts's ray–rectangle test). Checks:
 * - without planes (the core on the same frame, in Node) the proposals' regions hold thousands of
 *   wall pixels: the wall lies where the proposals go;
 * - with the planes, in the app: every pixel of every rectangle Auto measures (each proposal's
 *   shadow and lit side) sees the ground, none the wall; and the accepted pairs' discs, cast onto
 *   the hit-tested ground, are seen from the camera past no wall (the segment from the camera to
 *   each disc's centre does not cross it) and lie on the ground (|y| < 1 mm).
 */
import { describe, expect, it } from 'vitest';
import type { LumbraXrState } from '../../../app/src/xr/xrState.js';
import { waitForApi } from '../appHarness.js';
import {
  endSessionAndExpectFreed,
  openEmulatedApp,
  useXrEmulation,
  SAMPLE_XR_PATH,
  XR_VIEWPORT,
  enterXr,
} from '../xr/xrHarness.js';
import {
  expectOfferOffTheWall,
  EYE,
  plainProposalsOnWall,
  WALL,
  wallHit,
  type AutoOffer,
} from './lowWall.js';

describe('Auto in AR with detected planes (emulated)', () => {
  const xr = useXrEmulation();

  it('proposes nothing on what the camera sees of a detected plane', async () => {
    // Without planes, the core's proposals on this frame cover the wall's pixels.
    const plain = await plainProposalsOnWall();
    console.log(
      `Auto AR planes: without planes, ${plain.onWall} proposed pixels see the wall (core, frame 0)`,
    );
    expect(plain.status).toBe('ok');
    expect(plain.onWall).toBeGreaterThan(1000);

    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      {
        cameraAccess: true,
        lightEstimation: null,
        recordingUrl: '/examples/sample-recording/',
        walls: [WALL],
      },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    // The ground and the wall detected: Auto's next proposal has them.
    const before = await enterXr(
      page,
      "api.mode === 'xr' && api.xr?.groundFound === true && api.xr.cameraFrames > 2 && api.xr.planeCount === 2",
    );
    // Session frames stop the page's animation frames: buttons are clicked as DOM elements (autoXr.test.ts).
    await page.evaluate(() => document.getElementById('auto')!.click());
    await waitForApi(
      page,
      "api.auto.state === 'offered' || (api.auto.state === 'idle' && api.auto.proposalCount > 0)",
      120_000,
    );
    const offered = await page.evaluate(() => JSON.parse(JSON.stringify(window.lumbra!.auto)) as AutoOffer);
    expectOfferOffTheWall(offered, 'Auto AR planes');

    await page.evaluate(() => document.getElementById('auto-accept')!.click());
    await waitForApi(
      page,
      "api.auto.state === 'on' && api.xr.placed.length > 0 && api.xr.placed.every((p) => p.anchor === 'anchored')",
      30_000,
    );
    const state = await page.evaluate(() => JSON.parse(JSON.stringify(window.lumbra!.xr)) as LumbraXrState);
    // Still the first frame: the pose the geometry above assumed.
    expect(
      await page.evaluate(
        () =>
          (window as unknown as { __xrEmulation: { driver: { index: number } } }).__xrEmulation.driver.index,
      ),
    ).toBe(0);
    expect(state.placed.length).toBe(2 * offered.proposals.length);
    for (const p of state.placed) {
      expect(Math.abs(p.positionWorld[1]!), p.id).toBeLessThan(1e-3);
      const d = [0, 1, 2].map((c) => p.positionWorld[c]! - EYE[c]!);
      const t = wallHit(d);
      expect(t === null || t > 1, `${p.id} at ${p.positionWorld.map((c) => c.toFixed(2)).join(', ')}`).toBe(
        true,
      );
    }
    await endSessionAndExpectFreed(page, before, errors);
    await context.close();
  }, 360_000);
});
