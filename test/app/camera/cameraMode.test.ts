/**
 * Camera mode end to end: Chromium's fake camera plays a y4m clip of the tiny fixture's frame 0
 * (test/fixtures/recordings/tiny: rendered from Eq. 6–7 with a known sun and sky), the test taps
 * the lit and the shadow patch where the fixture's own projection puts them, and the page must
 * produce an estimate. The fixture's truth (scripts/make-fixture-recording.ts): E⊥sun/E⊥sky =
 * 4.275/1.35 = 3.17 in green. Then the heading calibration's two taps (an object's foot, its
 * shadow's tip) on the assumed ground must turn lumbra's sun to lie opposite the shadow.
 */
import { describe, expect, it } from 'vitest';
import { readEstimate, waitForApi } from '../appHarness.js';
import { openCameraMode, patchCentrePx, useFakeCamera } from '../fakeCamera.js';

describe('camera mode (fake camera, y4m clip)', () => {
  const camera = useFakeCamera('lumbra-camera-');

  it('taps a lit and a shadow patch and estimates, then takes the heading from a shadow', async () => {
    const { context, page, manifest, errors } = await openCameraMode(camera.browser, camera.harness.baseUrl);
    const { width, height } = manifest.frames[0]!.camera.intrinsics;
    const box = (await page.locator('#view').boundingBox())!;
    for (const id of ['lit-1', 'shadow-1']) {
      const [u, v] = patchCentrePx(manifest, id);
      await page.mouse.click(box.x + (u / width) * box.width, box.y + (v / height) * box.height);
    }
    await waitForApi(page, 'api.estimate.count >= 5 && api.estimate.hasEstimate', 60_000);
    const estimate = await readEstimate(page);
    expect(errors).toEqual([]);
    expect(estimate.raw.status).toBe('ok');
    const ratioG = estimate.sunIrradiance[1] / estimate.skyIrradiance[1];
    // ±10 %: the y4m's 4:2:0 chroma and BT.601 round trip and an 8-bit video path in between
    // (measured: 3.172, +0.1 %).
    expect(ratioG).toBeGreaterThan(3.17 * 0.9);
    expect(ratioG).toBeLessThan(3.17 * 1.1);
    console.log(
      `camera mode: E⊥sun/E⊥sky (green) ${ratioG.toFixed(3)} (truth 3.17), status ${estimate.status}`,
    );

    // Heading from a shadow: a foot and a tip 0.6 m to its east on the assumed ground (the camera
    // 1.4 m up, pitched 45° down, 65° across: cameraMode.ts), projected here with the pinhole
    // model. Whatever the sun's azimuth, after the calibration lumbra's sun must lie exactly
    // opposite the shadow: world azimuth 270° (x east, −z north, as the yaw now turns it).
    const fx = width / 2 / Math.tan((65 / 2) * (Math.PI / 180));
    const pixelOf = (x: number, z: number): [number, number] => {
      const t = -Math.PI / 4; // R_x(t), camera at (0, 1.4, 0)
      const dy = -1.4;
      const yc = Math.cos(t) * dy + Math.sin(t) * z;
      const zc = -Math.sin(t) * dy + Math.cos(t) * z;
      return [width / 2 + (fx * x) / -zc, height / 2 - (fx * yc) / -zc];
    };
    await page.click('#calibrate-heading');
    // Left of centre: the controls' column covers the right of the canvas.
    for (const [x, z] of [
      [-0.6, -1.5],
      [0, -1.5],
    ] as const) {
      const [u, v] = pixelOf(x, z);
      await page.mouse.click(box.x + (u / width) * box.width, box.y + (v / height) * box.height);
    }
    await expect
      .poll(() => page.locator('#hint').textContent(), { timeout: 10_000 })
      .toMatch(/Heading set from the shadow/);
    const count = (await readEstimate(page)).count;
    await waitForApi(page, `api.estimate.count >= ${count + 40}`, 60_000); // past the sun's 1 s refresh
    const sun = (await readEstimate(page)).sunDirectionWorld;
    const azimuthDeg = ((Math.atan2(sun[0], -sun[2]) * 180) / Math.PI + 360) % 360;
    console.log(
      `camera mode: sun's world azimuth after the shadow calibration ${azimuthDeg.toFixed(2)}° (shadow towards 90°)`,
    );
    // A click may land half a CSS pixel (0.19 canvas px here) off, on a 36 px shadow: ~0.3° at each
    // end; 1.5° leaves room (measured 0.00°).
    expect(Math.abs(azimuthDeg - 270)).toBeLessThan(1.5);
    await context.close();
  }, 180_000);
});
