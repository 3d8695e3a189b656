/**
 * Auto in playback, end to end, on the bundled sample (examples/sample-recording; Mitsuba renders
 * with per-frame ground truth): the page opens with `patches=none`, so the recording's own patches
 * are left out and there is no estimate; **Auto** proposes pairs on the frame shown (in the worker),
 * they are outlined, one is tapped away where there are several, **Accept** makes the rest world
 * patches, and playback then runs every frame to the end on them alone.
 *
 * Tolerances: those of test/app/playback/demoPlayback.test.ts (which says why), with one change
 * the physics forces. The recording's patches carry their ray-traced sky visibility V; automatic
 * pairs cannot know it and take V = 1 (as AR does, test/app/xr/xrMode.test.ts), so by Eq. 6–7 the
 * app estimates E_sky' = V_s·E_sky and E_sun' = E_sun + (V_l − V_s)·E_sky/(n·ŝ). The predicted
 * ratio E_sun'/E_sky' uses the V of the recording's paving pair (V_l 0.618, V_s 0.585: the same
 * courtyard floor, the same south wall's shadow); the automatic regions lie elsewhere on that floor,
 * where V differs by a few hundredths (each 0.01 of V_s moves the ratio by ~1.7 %), yet the ratio
 * is held to the tapped test's 15 % (measured 12.6 %); the chromaticity (V cancels in it) within 3° of the truth
 * as there; the sky's scale (ρ̄'s factor) after dividing out V_s, since the estimate is V_s·E_sky.
 * A pair can leave the view on the handheld pass; then Auto proposes again by itself,
 * and the filter restarts, so 90 % of the clear and covered frames (not all) must have an estimate.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { frameTimeMs, type RecordingManifest } from '../../../src/index.js';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import {
  APP_VIEWPORT,
  appPath,
  collectedEstimates,
  collectEstimates,
  readEstimate,
  sampleManifest,
  waitForApi,
} from '../appHarness.js';
import { angleDeg, cloudPhase, luminance } from '../sampleCloud.js';

const START_FRAME = 5;

interface AutoApi {
  state: string;
  reason: string;
  proposals: { id: string; confidence: number; rejected: boolean }[];
  proposalCount: number;
  reproposalCount: number;
  lastWorkerMs: number;
  lastTotalMs: number;
}

const readAuto = (page: Page): Promise<AutoApi> =>
  page.evaluate(
    () => JSON.parse(JSON.stringify((window.lumbra as unknown as { auto: AutoApi }).auto)) as AutoApi,
  );

describe('Auto in playback on the bundled sample', () => {
  let harness: BrowserHarness;
  let page: Page;
  let manifest: RecordingManifest;
  const errors: string[] = [];

  beforeAll(async () => {
    manifest = sampleManifest();
    harness = await startBrowserHarness();
    page = await harness.openPage(appPath({ pace: 'every-frame', sky: '8', patches: 'none' }), APP_VIEWPORT);
    page.on('pageerror', (error) => errors.push(error.message));
  }, 180_000);

  afterAll(async () => harness?.close());

  it('proposes, outlines, takes one away, accepts, and estimates within tolerance of the truth', async () => {
    await waitForApi(page, "api.mode === 'playback' && api.frame >= 0");
    await page.evaluate((f) => {
      window.lumbra!.pause();
      window.lumbra!.seek(f);
    }, START_FRAME);
    await waitForApi(page, `api.frame === ${START_FRAME}`);
    // Without the recording's patches there is nothing to measure.
    expect((await readEstimate(page)).hasEstimate).toBe(false);
    expect(await page.locator('#auto').isVisible()).toBe(true);

    await page.locator('#auto').click();
    await waitForApi(
      page,
      "api.auto.state === 'offered' || (api.auto.state === 'idle' && api.auto.proposalCount > 0)",
      120_000,
    );
    const offered = await readAuto(page);
    console.log(
      `Auto offered: ${offered.reason}; ${offered.proposals.map((p) => `${p.id} ${p.confidence.toFixed(2)}`).join(', ')}; worker ${offered.lastWorkerMs.toFixed(0)} ms, request to result ${offered.lastTotalMs.toFixed(0)} ms`,
    );
    expect(offered.state, offered.reason).toBe('offered');
    expect(offered.proposals.length).toBeGreaterThan(0);
    // Outlined: one group per proposal, over the canvas; Accept shown.
    expect(await page.locator('#auto-proposals g[data-pair]').count()).toBe(offered.proposals.length);
    expect(await page.locator('#auto-accept').isVisible()).toBe(true);
    const tapProposal = (id: string): Promise<void> =>
      page.evaluate((pair) => {
        document
          .querySelector(`#auto-proposals g[data-pair="${pair}"] rect`)!
          .dispatchEvent(new MouseEvent('click', { bubbles: true }));
      }, id);
    // A tap takes a proposal away (drawn dashed), a second brings it back.
    const first = offered.proposals[0]!.id;
    await tapProposal(first);
    expect((await readAuto(page)).proposals.find((p) => p.id === first)!.rejected).toBe(true);
    expect(
      await page.locator(`#auto-proposals g[data-pair="${first}"] polygon[stroke-dasharray]`).count(),
    ).toBe(2);
    await tapProposal(first);
    expect((await readAuto(page)).proposals.find((p) => p.id === first)!.rejected).toBe(false);
    let kept = offered.proposals.length;
    if (offered.proposals.length > 1) {
      await tapProposal(offered.proposals.at(-1)!.id);
      kept--;
    }
    await page.locator('#auto-accept').click();
    const accepted = await readAuto(page);
    expect(accepted.state).toBe('on');
    expect(accepted.proposals).toHaveLength(kept);
    expect(await page.locator('#auto-proposals g[data-pair]').count()).toBe(0);

    await collectEstimates(page);
    await page.evaluate(() => window.lumbra!.play());
    const last = manifest.frames.length - 1;
    await waitForApi(page, `window.__estimates.some((e) => e.frame === ${last})`, 200_000);
    await page.evaluate(() => window.lumbra!.pause());
    const estimates = (await collectedEstimates(page)).filter(
      (e) => e.groundTruth !== null && e.frame >= START_FRAME,
    );
    const auto = await readAuto(page);
    const t0 = frameTimeMs(manifest.frames[0]!);
    const vLit = 0.618107; // the recording's paving pair (patches[].sky_visibility)
    const vShadow = 0.585087;
    let worstRatio = 0;
    let worstChroma = 0;
    const skyFactors: number[] = [];
    let wanted = 0;
    let withEstimate = 0;
    let covered = 0;
    let clear = 0;
    const clearSunLuminance = luminance(manifest.frames[0]!.ground_truth!.sun_irradiance!);
    for (const e of estimates) {
      const frame = manifest.frames[e.frame]!;
      const p = cloudPhase((frameTimeMs(frame) - t0) / 1000);
      if (p === 'edge') continue;
      wanted++;
      if (!e.hasEstimate) continue;
      withEstimate++;
      const truth = e.groundTruth!;
      if (p === 'covered') {
        covered++;
        expect(luminance(e.sunIrradiance), `frame ${e.frame} sun under the cloud`).toBeLessThan(
          0.15 * clearSunLuminance,
        );
        continue;
      }
      clear++;
      const ns = Math.cos(((frame.ground_truth!.sun_apparent_zenith_deg as number) * Math.PI) / 180);
      for (let c = 0; c < 3; c++) {
        const sky = truth.skyIrradiance[c]!;
        const predicted = (truth.sunIrradiance[c]! + ((vLit - vShadow) * sky) / ns) / (vShadow * sky); // Eq. 6–7, V = 1 assumed
        worstRatio = Math.max(
          worstRatio,
          Math.abs(e.sunIrradiance[c]! / e.skyIrradiance[c]! / predicted - 1),
        );
      }
      worstChroma = Math.max(
        worstChroma,
        angleDeg(e.sunIrradiance, truth.sunIrradiance),
        angleDeg(e.skyIrradiance, truth.skyIrradiance),
      );
      // With V = 1 assumed the sky estimate is V_s·E_sky (above): ρ̄'s factor alone once V_s is divided out.
      skyFactors.push(luminance(e.skyIrradiance) / (vShadow * luminance(truth.skyIrradiance)));
    }
    const factor = [...skyFactors].sort((a, b) => a - b)[skyFactors.length >> 1]!;
    const worstFactor = Math.max(...skyFactors.map((f) => Math.abs(f / factor - 1)));
    console.log(
      `Auto on the sample: ${withEstimate} of ${wanted} clear/covered frames estimated (${clear} clear, ${covered} covered); ${auto.proposalCount} proposals (${auto.reproposalCount} by Auto itself); worst sun/sky ratio error ${(100 * worstRatio).toFixed(1)} % (against V-corrected truth), chromaticity ${worstChroma.toFixed(2)}°, sky scale ${factor.toFixed(3)}, worst frame ${(100 * worstFactor).toFixed(1)} % off it`,
    );
    expect(withEstimate).toBeGreaterThanOrEqual(0.9 * wanted);
    expect(clear).toBeGreaterThan(100);
    expect(covered).toBeGreaterThan(40);
    expect(worstRatio).toBeLessThan(0.15);
    expect(worstChroma).toBeLessThan(3);
    expect(worstFactor).toBeLessThan(0.15);
    expect(factor).toBeGreaterThan(0.4);
    expect(factor).toBeLessThan(2.5);
    expect(errors).toEqual([]);
  }, 400_000);
});
