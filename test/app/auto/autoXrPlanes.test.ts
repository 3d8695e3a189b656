/**
 * Auto in AR with plane detection, under WebXR emulation: the detected planes reach the proposer
 * (proposePairs' `occludersWorld`), so no proposal is made on what the camera sees of a plane.
 *
 * EMULATED (test/app/xr/emulator.ts): IWER's session, the sample recording's first frame as the
 * camera image and pose (the recording is held there), and a synthetic environment holding the
 * ground and one low wall that plane detection reports: 0.4 m high, across the view at z = −3.5 m,
 * 1.75 m in front of the camera. The picture has no wall there (it shows the courtyard's paving):
 * the wall is a known surface that hides the ground behind it, placed where the proposals fall
 * without planes, which is what makes the check below able to fail.
 * REAL: the app, its plane reading (app/src/xr/xrPlanes.ts), the worker and proposePairs on the
 * camera image read back from WebGL2 (SwiftShader).
 *
 * Expected from the geometry, not from lumbra: a pixel sees the wall when its ray from the camera
 * (the recording's pose and intrinsics, which the emulated view has) meets the wall's rectangle
 * before the ground plane y = 0 (a ray–rectangle test written here). Checks:
 * - without planes (the core on the same frame, in Node) the proposals' regions hold thousands of
 *   wall pixels: the wall lies where the proposals go;
 * - with the planes, in the app: every pixel of every rectangle Auto measures (each proposal's
 *   shadow and lit side) sees the ground, none the wall; and the accepted pairs' discs, cast onto
 *   the hit-tested ground, are seen from the camera past no wall (the segment from the camera to
 *   each disc's centre does not cross it) and lie on the ground (|y| < 1 mm).
 */
import { describe, expect, it } from 'vitest';
import type { LumbraXrState } from '../../../app/src/xr/xrState.js';
import { frameSunDirectionWorld, proposePairs, regionFullResolutionIndices } from '../../../src/index.js';
import { readFrameImage, readRecording } from '../../../src/node/recordingFiles.js';
import { appPath, SAMPLE_DIR, sampleManifest, waitForApi } from '../appHarness.js';
import { endSessionAndExpectFreed, openEmulatedApp, useXrEmulation } from '../xr/xrHarness.js';

const VIEWPORT = { width: 480, height: 270 }; // the recording's aspect: the view's projection is the camera's
const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
const WALL = { atZ: -3.5, x0: -6, x1: 6, heightM: 0.4 };

const m = frame0.camera.world_from_camera;
const k = frame0.camera.intrinsics;
const eye = [m[12]!, m[13]!, m[14]!] as const;

/** Where a segment or ray from the camera along `d` meets the wall's rectangle (its t), or null. */
function wallHit(d: readonly number[]): number | null {
  if (d[2] === 0) return null;
  const t = (WALL.atZ - eye[2]) / d[2]!;
  if (!(t > 0)) return null;
  const x = eye[0] + t * d[0]!;
  const y = eye[1] + t * d[1]!;
  return x > WALL.x0 && x < WALL.x1 && y > 0 && y < WALL.heightM ? t : null;
}

/** What the centre of frame pixel (u, v) sees: the wall, the ground, or the sky (pinhole, camera looks down −z). */
function pixelSees(u: number, v: number): 'wall' | 'ground' | 'sky' {
  const c = [(u + 0.5 - k.cx) / k.fx, -(v + 0.5 - k.cy) / k.fy, -1];
  const d = [0, 1, 2].map((r) => m[r]! * c[0]! + m[4 + r]! * c[1]! + m[8 + r]! * c[2]!);
  const tGround = d[1]! < 0 ? -eye[1] / d[1]! : Infinity;
  const tWall = wallHit(d);
  if (tWall !== null && tWall < tGround) return 'wall';
  return tGround < Infinity ? 'ground' : 'sky';
}

describe('Auto in AR with detected planes (emulated)', () => {
  const xr = useXrEmulation();

  it('proposes nothing on what the camera sees of a detected plane', async () => {
    // Without planes, the core's proposals on this frame cover the wall's pixels.
    const recording = readRecording(SAMPLE_DIR);
    const image = await readFrameImage(recording, 0);
    const plain = proposePairs({
      image,
      sunDirectionWorld: frameSunDirectionWorld(manifest, frame0, [0, 0, 0]),
      groundView: { kind: 'camera', worldFromCamera: m, intrinsics: k, plane: manifest.ground_plane },
    });
    let plainOnWall = 0;
    for (const p of plain.proposals)
      for (const region of [p.shadow, p.lit])
        for (const i of regionFullResolutionIndices(region, plain.analysis))
          if (pixelSees(i % k.width, Math.floor(i / k.width)) === 'wall') plainOnWall++;
    console.log(
      `Auto AR planes: without planes, ${plainOnWall} proposed pixels see the wall (core, frame 0)`,
    );
    expect(plain.status).toBe('ok');
    expect(plainOnWall).toBeGreaterThan(1000);

    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      {
        cameraAccess: true,
        lightEstimation: null,
        recordingUrl: '/examples/sample-recording/',
        walls: [WALL],
      },
      appPath({
        sky: '8',
        time: frame0.time_utc as string,
        lat: String(manifest.location.latitude_deg),
        lon: String(manifest.location.longitude_deg),
      }),
      VIEWPORT,
    );
    await waitForApi(page, "api.mode === 'playback' && api.frame > 3", 120_000);
    const before = await page.evaluate(() => window.lumbra!.stats());
    await expect.poll(() => page.locator('#mode-xr').isVisible(), { timeout: 30_000 }).toBe(true);
    await page.click('#mode-xr');
    // The ground and the wall detected: Auto's next proposal has them.
    await waitForApi(
      page,
      "api.mode === 'xr' && api.xr?.groundFound === true && api.xr.cameraFrames > 2 && api.xr.planeCount === 2",
      60_000,
    );
    // Session frames stop the page's animation frames: buttons are clicked as DOM elements (autoXr.test.ts).
    await page.evaluate(() => document.getElementById('auto')!.click());
    await waitForApi(
      page,
      "api.auto.state === 'offered' || (api.auto.state === 'idle' && api.auto.proposalCount > 0)",
      120_000,
    );
    const offered = await page.evaluate(
      () =>
        JSON.parse(JSON.stringify(window.lumbra!.auto)) as {
          state: string;
          reason: string;
          proposals: {
            id: string;
            shadowRectPx: { x: number; y: number; w: number; h: number };
            litRectPx: { x: number; y: number; w: number; h: number };
          }[];
        },
    );
    console.log(`Auto AR planes: ${offered.reason}`);
    expect(offered.state, offered.reason).toBe('offered');
    const seen = { wall: 0, ground: 0, sky: 0 };
    for (const p of offered.proposals)
      for (const r of [p.shadowRectPx, p.litRectPx]) {
        expect(r.w * r.h, p.id).toBeGreaterThan(0);
        for (let v = Math.floor(r.y); v < Math.ceil(r.y + r.h); v++)
          for (let u = Math.floor(r.x); u < Math.ceil(r.x + r.w); u++) seen[pixelSees(u, v)]++;
      }
    console.log(
      `Auto AR planes: the measured rectangles' pixels see the ground ${seen.ground}, the wall ${seen.wall}, the sky ${seen.sky}`,
    );
    expect(seen.wall).toBe(0);
    expect(seen.sky).toBe(0);
    expect(seen.ground).toBeGreaterThan(0);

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
      const d = [0, 1, 2].map((c) => p.positionWorld[c]! - eye[c]!);
      const t = wallHit(d);
      expect(t === null || t > 1, `${p.id} at ${p.positionWorld.map((c) => c.toFixed(2)).join(', ')}`).toBe(
        true,
      );
    }
    await endSessionAndExpectFreed(page, before, errors);
    await context.close();
  }, 360_000);
});
