/**
 * Auto in playback, end to end, on the bundled sample (examples/sample-recording; Mitsuba renders
 * with per-frame ground truth): the page opens with `patches=none`, so the recording's own patches
 * are left out and there is no estimate; **Auto** proposes pairs on the frame shown (in the worker),
 * they are outlined, one is tapped away where there are several, **Accept** makes the rest world
 * patches, and playback then runs every frame to the end on them alone.
 *
 * Tolerances: those of test/app/playback/demoPlayback.test.ts (which says why). The sample is a
 * version 3 recording: its courtyard's walls and boxes are `planes` (the generator's geometry,
 * test/groundtruth/recordings.test.ts checks they give each tapped patch the renderer's V within
 * 0.01), so each accepted pair's world patches carry V_s from them (app/src/auto/autoPatches.ts)
 * and the estimate is held to the renderer's own E⊥sun/E⊥sky: the ratio within the tapped
 * test's 15 %, the chromaticity within 3°, and the sky's scale (ρ̄'s factor, Eq. 10) steady
 * within 15 % from frame to frame. No V of the recording's tapped patches enters.
 * A pair can leave the view on the handheld pass; then Auto proposes again by itself,
 * and the filter restarts, so 90 % of the clear and covered frames (not all) must have an estimate.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { frameTimeMs, type RecordingManifest } from '../../../src/index.js';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import {
  APP_VIEWPORT,
  animationFrames,
  appPath,
  canvasPixels,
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

  /** Pixels of the paused view (sRGB codes, any channel by more than 2) that taking the object away changes. */
  async function objectPixelsChanged(): Promise<number> {
    await animationFrames(page, 16); // results in flight land, the shadow maps settle
    const present = await canvasPixels(page);
    await page.evaluate(() => window.lumbra!.setObjectPresent(false));
    await animationFrames(page, 16);
    const absent = await canvasPixels(page);
    await page.evaluate(() => window.lumbra!.setObjectPresent(true));
    let changed = 0;
    for (let i = 0; i < present.data.length; i += 4)
      for (let c = 0; c < 3; c++)
        if (Math.abs(present.data[i + c]! - absent.data[i + c]!) > 2) {
          changed++;
          break;
        }
    return changed;
  }

  it('proposes, outlines, takes one away, accepts, and estimates within tolerance of the truth', async () => {
    await waitForApi(page, "api.mode === 'playback' && api.frame >= 0");
    await page.evaluate((f) => {
      window.lumbra!.pause();
      window.lumbra!.seek(f);
    }, START_FRAME);
    await waitForApi(page, `api.frame === ${START_FRAME}`);
    // Without the recording's patches there is nothing to measure.
    expect((await readEstimate(page)).hasEstimate).toBe(false);
    // Nor is the object drawn: with no light measured yet it would be black (the rig's light before
    // an estimate). The paused frame looks the same with the object present and taken away.
    const beforeLight = await objectPixelsChanged();
    expect(beforeLight, 'pixels the object changes before any estimate').toBe(0);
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
    // With the light measured the object is drawn (the same comparison now finds it).
    const afterLight = await objectPixelsChanged();
    console.log(
      `Auto on the sample: the object changes ${beforeLight} pixels before the first estimate, ${afterLight} after`,
    );
    expect(afterLight).toBeGreaterThan(500);
    const estimates = (await collectedEstimates(page)).filter(
      (e) => e.groundTruth !== null && e.frame >= START_FRAME,
    );
    const auto = await readAuto(page);
    const t0 = frameTimeMs(manifest.frames[0]!);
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
      for (let c = 0; c < 3; c++) {
        const predicted = truth.sunIrradiance[c]! / truth.skyIrradiance[c]!;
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
      skyFactors.push(luminance(e.skyIrradiance) / luminance(truth.skyIrradiance));
    }
    const factor = [...skyFactors].sort((a, b) => a - b)[skyFactors.length >> 1]!;
    const worstFactor = Math.max(...skyFactors.map((f) => Math.abs(f / factor - 1)));
    console.log(
      `Auto on the sample: ${withEstimate} of ${wanted} clear/covered frames estimated (${clear} clear, ${covered} covered); ${auto.proposalCount} proposals (${auto.reproposalCount} by Auto itself); worst sun/sky ratio error ${(100 * worstRatio).toFixed(1)} % (against the renderer's truth, V from the planes), chromaticity ${worstChroma.toFixed(2)}°, sky scale ${factor.toFixed(3)}, worst frame ${(100 * worstFactor).toFixed(1)} % off it`,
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
