/**
 * Auto in AR under WebXR emulation (test/app/xr/emulator.ts: IWER for the session, hit test on the
 * level ground y = 0, anchors, raw camera access fed by the bundled sample recording; real: the app,
 * the worker, WebGL2 on SwiftShader, the recording's pixels and ground truth). No tap: **Auto**
 * proposes on the camera image of the next XR frame, **Accept** makes anchored discs on the
 * hit-tested ground, and the recording then plays through the session on them alone.
 *
 * Checks, and why: the discs lie on the hit-tested plane (|y| < 1 mm: they are cast onto it) and are
 * anchored (`XRFrame.createAnchor`, as a tapped point off the ring); the estimate within the
 * tolerances of the tapped AR test (test/app/xr/xrMode.test.ts): E_sun'/E_sky' within 15 % of the
 * V = 1 prediction from the truth, V taken from the recording's paving pair (the automatic regions
 * lie on the same floor: see test/app/auto/autoPlayback.test.ts), the sun under 15 % of its clear
 * value under the cloud; 90 % of the clear and covered camera frames estimated (a pair may leave the
 * view and be proposed again); the session ends with the GPU objects freed.
 */
import { describe, expect, it } from 'vitest';
import { collectedEstimates, collectEstimates, sampleManifest, waitForApi } from '../appHarness.js';
import {
  useXrEmulation,
  emulationProgress,
  endSessionAndExpectFreed,
  openEmulatedApp,
  playRecording,
  pavingRatioWithUnitV,
  SAMPLE_XR_PATH,
  XR_VIEWPORT,
  enterXr,
} from '../xr/xrHarness.js';
import type { LumbraXrState } from '../../../app/src/xr/xrState.js';
import { cloudPhase, luminance } from '../sampleCloud.js';

const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
describe('Auto in AR under WebXR emulation', () => {
  const xr = useXrEmulation();

  it('proposes on the camera image, anchors the accepted pairs on the ground, and estimates within tolerance', async () => {
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      { cameraAccess: true, lightEstimation: null, recordingUrl: '/examples/sample-recording/' },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    const before = await enterXr(
      page,
      "api.mode === 'xr' && api.xr?.groundFound === true && api.xr.cameraFrames > 2",
    );
    expect(await page.locator('#auto').isVisible()).toBe(true);

    // In a session the page's own animation frames stop, so playwright's click (which waits for
    // two of them) cannot be used: the buttons are clicked as DOM elements.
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
          proposals: unknown[];
        },
    );
    console.log(`Auto in AR: ${offered.reason}`);
    expect(offered.state, offered.reason).toBe('offered');
    expect(await page.locator('#auto-proposals g[data-pair]').count()).toBe(offered.proposals.length);
    await page.evaluate(() => document.getElementById('auto-accept')!.click());
    await waitForApi(
      page,
      "api.auto.state === 'on' && api.xr.placed.length > 0 && api.xr.placed.every((p) => p.anchor === 'anchored')",
      30_000,
    );
    const placed = (await page.evaluate(() => JSON.parse(JSON.stringify(window.lumbra!.xr)) as LumbraXrState))
      .placed;
    expect(placed.length).toBe(2 * offered.proposals.length);
    expect(placed.filter((p) => p.role === 'lit')).toHaveLength(offered.proposals.length);
    for (const p of placed) {
      expect(p.id).toMatch(/^auto-\d+-(lit|shadow)$/);
      expect(p.anchoredBy).toBe('pose');
      expect(Math.abs(p.positionWorld[1]!)).toBeLessThan(1e-3); // on the hit-tested ground y = 0
    }

    await collectEstimates(page);
    await playRecording(page);
    await waitForApi(
      page,
      'window.__xrEmulation.driver.index === window.__xrEmulation.driver.frames.length - 1',
      240_000,
    );
    // The estimates first: the camera log read after them covers every frame they name.
    const estimates = await collectedEstimates(page);
    const progress = await emulationProgress(page);
    const auto = await page.evaluate(
      () =>
        JSON.parse(JSON.stringify(window.lumbra!.auto)) as { proposalCount: number; reproposalCount: number },
    );
    const t0 = Date.parse(frame0.time_utc as string);
    const clearSun = luminance(frame0.ground_truth!.sun_irradiance!);
    let worst = 0;
    let wanted = 0;
    let withEstimate = 0;
    let clear = 0;
    let covered = 0;
    for (const e of estimates) {
      const index = progress.cameraLog[e.frame]!;
      const f = manifest.frames[index]!;
      const p = cloudPhase((Date.parse(f.time_utc as string) - t0) / 1000);
      if (p === 'edge' || index === 0) continue;
      wanted++;
      if (!e.hasEstimate) continue;
      withEstimate++;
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
      `Auto in AR (emulated): ${withEstimate} of ${wanted} clear/covered camera frames estimated (${clear} clear, ${covered} covered); ${auto.proposalCount} proposals (${auto.reproposalCount} by Auto itself); worst E⊥sun/E⊥sky error against the V = 1 prediction ${(100 * worst).toFixed(1)} %`,
    );
    expect(withEstimate).toBeGreaterThanOrEqual(0.9 * wanted);
    expect(clear).toBeGreaterThan(100);
    expect(covered).toBeGreaterThan(40);
    expect(worst).toBeLessThan(0.15);

    await endSessionAndExpectFreed(page, before, errors);
    await context.close();
  }, 480_000);
});
