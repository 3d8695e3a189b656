/**
 * The demo on the bundled sample (examples/sample-recording: Mitsuba 3 renders of a courtyard
 * through the default camera emulation, with per-frame ground truth; bench/scenes/lumbra_scenes/
 * sample.py): it loads and plays; over the whole pass the estimate stays within tolerance of the
 * ground truth; and in the cloud-free part the virtual shadow on the real ground has the colour
 * the estimate predicts, while under the cloud it is fainter.
 *
 * Tolerances, and why:
 * - E⊥sun/E⊥sky per channel, ±15 % of the truth's ratio: the estimator's ratio does not depend on
 *   exposure or on ρ̄; docs/accuracy.md measures 4–8 % for this camera (JPEG 90, noise) on single
 *   frames, and the sample is JPEG 85; the GPU sampler adds nothing measurable (test/gpu).
 * - Chromaticity of E⊥sun and E⊥sky within 3° of the truth's (docs/accuracy.md: ≤ 1.8° per frame).
 * - The absolute scale: Eq. 10 takes the scene's mean albedo ρ̄ as 0.25 and the courtyard's own is
 *   not (docs/accuracy.md: ρ̄ alone moves the scale by ~36 %), so estimate/truth of the sky's
 *   luminance is one constant factor (ρ̄_true/0.25; exposure changes cancel through Ȳ): every
 *   clear frame's factor within 15 % of the median factor (auto-exposure lags the light; 10.8 %
 *   measured), and that within [0.4, 2.5].
 * - Under the full cloud, E⊥sun below 15 % of its clear value (the cloud lets 0–10 % through).
 * - The frames within 0.5 s after each cloud edge are skipped: the filter needs a few frames to
 *   confirm a step (its design), and the truth moves during the 0.6 s edges.
 * - The shadow's colour: (ratio_r/ratio_g, ratio_b/ratio_g) of the rendered shadow's core within
 *   5 % of Eq. 15's prediction from the estimate (the object's sky occlusion V cancels between
 *   channels); 8-bit output quantises the dark core by ~2 %. Its depth is only bounded above by
 *   the V = 1 prediction: the core is the contact shadow, where the apple hides most of the sky.
 * - Under the cloud, fainter: the core's ratio at least 0.2 higher than in the sun, and under half
 *   as many pixels darkened by more than 70 %.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { frameTimeMs, type RecordingManifest } from '../../../src/index.js';
import { srgb8ToLinear, startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import {
  animationFrames,
  APP_VIEWPORT,
  appPath,
  canvasPixels,
  collectedEstimates,
  collectEstimates,
  type LumbraEstimate,
  readEstimate,
  sampleManifest,
  waitForApi,
} from '../appHarness.js';
import { angleDeg, cloudPhase, luminance } from '../sampleCloud.js';

/**
 * The rendered shadow against the same frame without the object: per pixel, linear ratio
 * (shadow-only picture) / (no object). Returns the core's (darkest fifth's) ratios and the count
 * of pixels the shadow darkens by more than 70 %.
 */
async function shadowRatios(page: Page): Promise<{
  coreR: number;
  coreG: number;
  coreB: number;
  rOverG: number;
  bOverG: number;
  deepPixels: number;
  pixels: number;
}> {
  // Enough frames for the shadow maps to finish re-baking after each change, also under load.
  await page.evaluate(() => window.lumbra!.setObjectDrawn(false));
  await animationFrames(page, 16);
  const withShadow = await canvasPixels(page);
  await page.evaluate(() => window.lumbra!.setObjectPresent(false));
  await animationFrames(page, 16);
  const without = await canvasPixels(page);
  await page.evaluate(() => {
    window.lumbra!.setObjectPresent(true);
    window.lumbra!.setObjectDrawn(true);
  });
  const ratios: [number, number, number][] = [];
  let deepPixels = 0;
  for (let i = 0; i < without.data.length; i += 4) {
    const g0 = srgb8ToLinear(without.data[i + 1]!);
    if (g0 < 0.02) continue; // too dark to divide
    const r = srgb8ToLinear(withShadow.data[i]!) / srgb8ToLinear(without.data[i]!);
    const g = srgb8ToLinear(withShadow.data[i + 1]!) / g0;
    const b = srgb8ToLinear(withShadow.data[i + 2]!) / srgb8ToLinear(without.data[i + 2]!);
    if (g < 0.3) deepPixels++;
    if (g < 0.97) ratios.push([r, g, b]);
  }
  ratios.sort((a, b) => a[1] - b[1]);
  const core = ratios.slice(0, Math.max(1, Math.floor(ratios.length / 5)));
  const median = (values: number[]): number => values.sort((a, b) => a - b)[values.length >> 1]!;
  return {
    coreR: median(core.map((c) => c[0])),
    coreG: median(core.map((c) => c[1])),
    coreB: median(core.map((c) => c[2])),
    rOverG: median(core.map((c) => c[0] / c[1])),
    bOverG: median(core.map((c) => c[2] / c[1])),
    deepPixels,
    pixels: ratios.length,
  };
}

/** Eq. 15 in a full sun shadow on level open ground: E⊥sky / ((n·ŝ)E⊥sun + E⊥sky) per channel. */
function predictedShadowRatio(e: LumbraEstimate): [number, number, number] {
  const ns = Math.max(0, e.sunDirectionWorld[1]);
  return [0, 1, 2].map((c) => e.skyIrradiance[c]! / (ns * e.sunIrradiance[c]! + e.skyIrradiance[c]!)) as [
    number,
    number,
    number,
  ];
}

/** Plays from `from` (every frame) until frame `until` has been measured, then pauses there. */
async function playTo(page: Page, from: number, until: number): Promise<LumbraEstimate> {
  await page.evaluate((f) => {
    window.lumbra!.seek(f);
    window.lumbra!.play();
  }, from);
  await waitForApi(page, `api.estimate.frame >= ${until}`, 120_000);
  await page.evaluate(() => window.lumbra!.pause());
  await animationFrames(page, 6); // results in flight land; the shadows finish re-baking
  return readEstimate(page);
}

describe('the demo on the bundled sample', () => {
  let harness: BrowserHarness;
  let page: Page;
  let manifest: RecordingManifest;
  const errors: string[] = [];

  beforeAll(async () => {
    manifest = sampleManifest();
    harness = await startBrowserHarness();
    page = await harness.openPage(appPath({ pace: 'every-frame', sky: '8' }), APP_VIEWPORT);
    page.on('pageerror', (error) => errors.push(error.message));
  }, 180_000);

  afterAll(async () => harness?.close());

  it('loads the sample by default and plays it, every frame, within tolerance of its ground truth', async () => {
    await waitForApi(page, "api.mode === 'playback'");
    await collectEstimates(page);
    const last = manifest.frames.length - 1;
    await waitForApi(page, `window.__estimates.some((e) => e.frame === ${last})`, 150_000);
    await page.evaluate(() => window.lumbra!.pause());
    const estimates = (await collectedEstimates(page)).filter((e) => e.groundTruth !== null);
    const t0 = frameTimeMs(manifest.frames[0]!);
    const seen = new Set(estimates.map((e) => e.frame));
    expect(seen.size).toBeGreaterThan(0.95 * manifest.frames.length); // every frame, a few in flight aside
    let worstRatio = 0;
    let worstChroma = 0;
    const skyFactors: number[] = [];
    let covered = 0;
    let clear = 0;
    const clearSunLuminance = luminance(manifest.frames[0]!.ground_truth!.sun_irradiance!);
    for (const e of estimates) {
      const timeS = (frameTimeMs(manifest.frames[e.frame]!) - t0) / 1000;
      const truth = e.groundTruth!;
      const p = cloudPhase(timeS);
      if (p === 'edge') continue;
      expect(e.hasEstimate, `frame ${e.frame}: ${e.reason}`).toBe(true);
      if (p === 'covered') {
        covered++;
        expect(luminance(e.sunIrradiance), `frame ${e.frame} sun under the cloud`).toBeLessThan(
          0.15 * clearSunLuminance,
        );
        continue;
      }
      clear++;
      for (let c = 0; c < 3; c++) {
        const ratio =
          e.sunIrradiance[c]! / e.skyIrradiance[c]! / (truth.sunIrradiance[c]! / truth.skyIrradiance[c]!);
        worstRatio = Math.max(worstRatio, Math.abs(ratio - 1));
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
      `sample: ${estimates.length} estimates (${clear} clear, ${covered} covered); worst sun/sky ratio error ${(100 * worstRatio).toFixed(1)} %, chromaticity ${worstChroma.toFixed(2)}°, sky scale ${factor.toFixed(3)} (ρ̄), worst frame ${(100 * worstFactor).toFixed(1)} % off it`,
    );
    expect(clear).toBeGreaterThan(100);
    expect(covered).toBeGreaterThan(40);
    expect(worstRatio).toBeLessThan(0.15);
    expect(worstChroma).toBeLessThan(3);
    expect(worstFactor).toBeLessThan(0.15);
    expect(factor).toBeGreaterThan(0.4);
    expect(factor).toBeLessThan(2.5);
    expect(errors).toEqual([]);
  }, 240_000);

  it('shows the virtual shadow with the predicted colour in the sun, and fainter under the cloud', async () => {
    const sunny = await playTo(page, 30, 60);
    expect(sunny.status).not.toBe('held');
    // The app's catcher adds the apple's reflected light (its casterAlbedo, the apple's red):
    // taken out here, the catcher is the plain Eq. 15 one whose colour the prediction is. The
    // courtyard's walls' light (the planes' occluderIrradiance) is not there: the sample says its
    // frames hold direct light only (app.light_transport), so its real shadows have none.
    const apple = await page.evaluate(() => window.lumbra!.casterAlbedo());
    expect(apple).not.toBeNull();
    expect(await page.evaluate(() => window.lumbra!.occluderIrradiance())).toBeNull();
    await page.evaluate(() => window.lumbra!.setCasterAlbedo(null));
    const inSun = await shadowRatios(page);
    const predicted = predictedShadowRatio(sunny);
    console.log(
      `shadow in the sun (frame ${sunny.frame}): core ${inSun.coreR.toFixed(3)} ${inSun.coreG.toFixed(3)} ${inSun.coreB.toFixed(3)}, predicted (V = 1) ${predicted.map((x) => x.toFixed(3)).join(' ')}; r/g ${inSun.rOverG.toFixed(3)} vs ${(predicted[0] / predicted[1]).toFixed(3)}, b/g ${inSun.bOverG.toFixed(3)} vs ${(predicted[2] / predicted[1]).toFixed(3)}; ${inSun.pixels} shadow pixels`,
    );
    expect(inSun.pixels).toBeGreaterThan(100);
    expect(Math.abs(inSun.rOverG / (predicted[0] / predicted[1]) - 1)).toBeLessThan(0.05);
    expect(Math.abs(inSun.bOverG / (predicted[2] / predicted[1]) - 1)).toBeLessThan(0.05);
    // The object also hides sky from its shadow (V < 1): never lighter than V = 1 predicts.
    expect(inSun.coreG).toBeLessThan(predicted[1] + 0.03);
    // With the apple's albedo back, its red light reddens the core (the contact shadow, where it
    // hides most of the sky); it reflects almost no green or blue, so b/g stays.
    await page.evaluate((albedo) => window.lumbra!.setCasterAlbedo(albedo), apple);
    const withBounce = await shadowRatios(page);
    console.log(
      `shadow in the sun with the apple's bounce (casterAlbedo ${apple!.map((c) => c.toFixed(4)).join(' ')}): core ${withBounce.coreR.toFixed(3)} ${withBounce.coreG.toFixed(3)} ${withBounce.coreB.toFixed(3)}; r/g ${withBounce.rOverG.toFixed(3)}, b/g ${withBounce.bOverG.toFixed(3)}`,
    );
    expect(withBounce.rOverG).toBeGreaterThan(1.2 * inSun.rOverG);
    expect(Math.abs(withBounce.bOverG / inSun.bOverG - 1)).toBeLessThan(0.05);
    await page.evaluate(() => window.lumbra!.setCasterAlbedo(null));

    const cloudy = await playTo(page, 130, 160);
    const underCloud = await shadowRatios(page);
    console.log(
      `shadow under the cloud (frame ${cloudy.frame}): core ${underCloud.coreG.toFixed(3)} vs ${inSun.coreG.toFixed(3)} in the sun; ${underCloud.deepPixels} pixels darkened by more than 70 % vs ${inSun.deepPixels}`,
    );
    // Fainter: only the sky's occlusion is left, no sun shadow; what stays dark is under the
    // apple's overhang, where little sky reaches (measured: core 0.59 vs 0.05, 354 vs ~1000 pixels).
    expect(underCloud.deepPixels).toBeLessThan(0.5 * inSun.deepPixels);
    expect(underCloud.coreG).toBeGreaterThan(inSun.coreG + 0.2);
    expect(errors).toEqual([]);
  }, 240_000);
});
