/**
 * Auto in camera mode: Chromium's fake camera plays a y4m clip of the tiny fixture's frame 0
 * (test/fixtures/recordings/tiny: rendered from Eq. 6–7 with a known sun and sky; a box casts a
 * shadow on textured ground), no tap: **Auto** proposes on the video frame, **Accept** makes
 * tracked image patches, and the page must estimate. Truth (scripts/make-fixture-recording.ts):
 * E⊥sun/E⊥sky = 4.275/1.35 = 3.17 in green, V = 1 everywhere (open ground), so no V correction.
 * ±10 %, as the tapped camera test (test/app/camera/cameraMode.test.ts): the y4m's 4:2:0 chroma
 * and BT.601 round trip and the 8-bit video path. Then a tap pair is added: both pairs measured.
 */
import { describe, expect, it } from 'vitest';
import { readEstimate, waitForApi } from '../appHarness.js';
import { openCameraMode, patchCentrePx, useFakeCamera } from '../fakeCamera.js';

describe('Auto in camera mode (fake camera, y4m clip)', () => {
  const camera = useFakeCamera('lumbra-auto-camera-');

  it('proposes on the video, accepts, estimates within 10 % of the truth, and mixes with taps', async () => {
    const { context, page, manifest, errors } = await openCameraMode(camera.browser, camera.harness.baseUrl);
    const { width, height } = manifest.frames[0]!.camera.intrinsics;
    await page.locator('#auto').click();
    await waitForApi(
      page,
      "api.auto.state === 'offered' || (api.auto.state === 'idle' && api.auto.proposalCount > 0)",
      60_000,
    );
    const offered = await page.evaluate(
      () => JSON.parse(JSON.stringify(window.lumbra!.auto)) as { state: string; reason: string },
    );
    expect(offered.state, offered.reason).toBe('offered');
    await page.locator('#auto-accept').click();
    await waitForApi(
      page,
      "api.auto.state === 'on' && api.estimate.count >= 5 && api.estimate.hasEstimate",
      60_000,
    );
    const estimate = await readEstimate(page);
    const ratioG = estimate.sunIrradiance[1] / estimate.skyIrradiance[1];
    console.log(
      `camera mode, Auto: ${offered.reason}; E⊥sun/E⊥sky (green) ${ratioG.toFixed(3)} (truth 3.17), status ${estimate.raw.status}`,
    );
    expect(estimate.raw.status).toBe('ok');
    expect(ratioG).toBeGreaterThan(3.17 * 0.9);
    expect(ratioG).toBeLessThan(3.17 * 1.1);

    // Taps still work beside Auto: a tapped pair joins the automatic ones.
    const box = (await page.locator('#view').boundingBox())!;
    for (const id of ['lit-1', 'shadow-1']) {
      const [u, v] = patchCentrePx(manifest, id);
      await page.mouse.click(box.x + (u / width) * box.width, box.y + (v / height) * box.height);
    }
    await waitForApi(
      page,
      'api.estimate.hasEstimate && /from [2-9] pairs/.test(api.estimate.raw.reason)',
      60_000,
    ).catch(async (error: unknown) => {
      console.log(
        'after the taps:',
        JSON.stringify(await readEstimate(page)),
        await page.locator('#hint').textContent(),
      );
      throw error;
    });
    const both = await readEstimate(page);
    console.log(`camera mode, Auto + taps: ${both.raw.reason}`);
    const ratioBoth = both.sunIrradiance[1] / both.skyIrradiance[1];
    expect(ratioBoth).toBeGreaterThan(3.17 * 0.9);
    expect(ratioBoth).toBeLessThan(3.17 * 1.1);
    expect(errors).toEqual([]);
    await context.close();
  }, 180_000);
});
