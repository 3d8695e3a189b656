/**
 * Recording an AR session end to end, under the WebXR emulation of xrMode.test.ts (Meta's IWER,
 * emulated raw camera access; the device's pose and camera image driven by the bundled sample
 * recording, examples/sample-recording). The test calibrates the heading from a virtual pole's
 * shadow, taps the lit and the shadow patch at the sample's paving discs and the object, plays the
 * recording through the session, records about 2 s and stops. In Node: the core's zip reader and
 * validator accept the download; each recorded frame is matched to the sample frame it shows by
 * its pixels alone (mean absolute difference against every candidate), and its recorded pose and
 * intrinsics are checked against that sample frame's — the recording the emulator was driven by,
 * an outside reference; the patches lie where they were tapped; the command line estimates from
 * the zip and its sun/sky ratio is checked against the sample's ground truth. Without camera
 * access the Record button says why it cannot record.
 */
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parse } from 'csv-parse/sync';
import jpeg from 'jpeg-js';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { readRecording } from '../../../src/node/recordingFiles.js';
import { parseUtcTimeMs } from '../../../src/index.js';
import { lumbra } from '../../cli/cliHarness.js';
import { animationFrames, discCentreWorld, SAMPLE_DIR, sampleManifest, waitForApi } from '../appHarness.js';
import {
  useXrEmulation,
  openEmulatedApp,
  playRecording,
  shiftAnchors,
  tapAt,
  SAMPLE_XR_PATH,
  XR_VIEWPORT,
  enterXr,
} from './xrHarness.js';
import { CLOUD_START_S } from '../sampleCloud.js';

const SAMPLE = SAMPLE_DIR;
const OBJECT_AT: [number, number, number] = [0.3, 0, -2.954];
/** Every 5th pixel is enough to tell frames apart and keeps the search fast. */
const PIXEL_STEP = 5;
/**
 * The emulated tracker's correction while recording, metres: the file keeps the anchors' last
 * positions. Small enough that the 15 cm discs stay inside the sample's 20 cm paving discs.
 */
const ANCHOR_SHIFT_M = [0.01, 0, -0.01];

const manifest = sampleManifest();
const frame0 = manifest.frames[0]!;
const t0 = Date.parse(frame0.time_utc as string);
const centre = (id: string): [number, number, number] => discCentreWorld(manifest, id);

const sampleCache = new Map<number, Uint8Array>();
function sampleRgba(index: number): Uint8Array {
  let data = sampleCache.get(index);
  if (!data) {
    data = jpeg.decode(readFileSync(join(SAMPLE, manifest.frames[index]!.image!)), { useTArray: true }).data;
    sampleCache.set(index, data);
  }
  return data;
}

/** Mean absolute difference per channel, codes, over every PIXEL_STEP-th pixel. */
function meanDifference(a: Uint8Array, b: Uint8Array): number {
  let sum = 0;
  let n = 0;
  for (let i = 0; i < a.length; i += 4 * PIXEL_STEP) {
    sum += Math.abs(a[i]! - b[i]!) + Math.abs(a[i + 1]! - b[i + 1]!) + Math.abs(a[i + 2]! - b[i + 2]!);
    n += 3;
  }
  return sum / n;
}

describe('recording an AR session under WebXR emulation', () => {
  const xr = useXrEmulation();
  let dir: string;
  let zipFile: string;
  /** The page's message after saving: '' or the dropped-frames notice. */
  let savedNotice = '';
  /** The sample frame each recorded frame shows (by its pixels). */
  let matched: number[] = [];

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-xr-record-'));
  }, 180_000);

  afterAll(async () => {
    rmSync(dir, { recursive: true, force: true });
  });

  it('without camera access: the Record button is disabled and says there are no camera pixels', async () => {
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      { cameraAccess: false, lightEstimation: null, recordingUrl: '/examples/sample-recording/' },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    await enterXr(page);
    await waitForApi(page, "api.xr.status === 'no-camera-pixels'", 30_000);
    for (const point of [centre('paving-lit'), centre('paving-shadow')]) await tapAt(page, point);
    await waitForApi(page, 'api.xr.placed.length === 2', 30_000);
    const record = page.locator('#record');
    // Waits are generous (the page renders in software on two shared cores); the conditions are exact.
    await expect
      .poll(() => record.getAttribute('title'), { timeout: 30_000 })
      .toMatch(/^No camera pixels to record/);
    expect(await record.isVisible()).toBe(true);
    expect(await record.isDisabled()).toBe(true);
    expect(errors).toEqual([]);
    await context.close();
  }, 240_000);

  it('with camera access: records about 2 s after the taps and downloads lumbra-YYYYMMDD-HHMMSS.zip', async () => {
    const { context, page, errors } = await openEmulatedApp(
      xr.harness,
      xr.emulatorPath,
      { cameraAccess: true, lightEstimation: null, recordingUrl: '/examples/sample-recording/' },
      SAMPLE_XR_PATH,
      XR_VIEWPORT,
    );
    await enterXr(page);
    await waitForApi(page, 'api.xr.cameraFrames > 2', 60_000);
    const record = page.locator('#record');
    // Waits are generous (the page renders in software on two shared cores); the conditions are exact.
    await expect
      .poll(() => record.getAttribute('title'), { timeout: 30_000 })
      .toMatch(/^Tap a sunlit and a shadowed patch/);
    expect(await record.isDisabled()).toBe(true);
    // The heading from a 0.5 m pole's shadow under the recording's sun (as xrMode.test.ts).
    const sunWorld = frame0.sun_direction_world!;
    await page.evaluate(() => window.lumbra!.startHeadingCalibration());
    const t = 0.5 / sunWorld[1]!;
    await tapAt(page, OBJECT_AT);
    await tapAt(page, [OBJECT_AT[0] - t * sunWorld[0]!, 0, OBJECT_AT[2] - t * sunWorld[2]!]);
    await waitForApi(page, "api.xr.headingSource === 'shadow-tip'", 30_000);
    for (const point of [centre('paving-lit'), centre('paving-shadow'), OBJECT_AT]) await tapAt(page, point);
    await waitForApi(
      page,
      "api.xr.placed.length === 3 && api.xr.placed.every((p) => p.anchor === 'anchored')",
      30_000,
    );
    await page.waitForFunction(
      () => !(document.getElementById('record') as HTMLButtonElement).disabled,
      undefined,
      { timeout: 30_000 },
    );
    await playRecording(page);
    // Clicked as an event: IWER's emulated passthrough (its own layer holding the canvas) covers
    // the page here, where a phone's DOM overlay would be on top.
    await record.dispatchEvent('click');
    await waitForApi(page, "document.getElementById('record').textContent.startsWith('Stop')", 30_000);
    expect(await shiftAnchors(page, ANCHOR_SHIFT_M)).toBe(3);
    await animationFrames(page, 2);
    await page.waitForFunction(
      () => /^Stop · [3-9] s/.test(document.getElementById('record')!.textContent ?? ''),
      undefined,
      { timeout: 60_000, polling: 100 },
    );
    const download = page.waitForEvent('download', { timeout: 60_000 });
    await record.dispatchEvent('click');
    const saved = await download;
    expect(saved.suggestedFilename()).toBe('lumbra-20260621-103000.zip');
    zipFile = join(dir, saved.suggestedFilename());
    await saved.saveAs(zipFile);
    // Nothing to say, unless the encoder was busy when a frame came (software rendering on two
    // shared cores): then the page says how many frames it dropped, and the file records the same.
    savedNotice = await page.evaluate(() => window.lumbra!.message());
    if (savedNotice !== '')
      expect(savedNotice).toMatch(
        /^Saved lumbra-20260621-103000\.zip: \d+ frames \(\d+ dropped: \d+ found the encoder busy, 0 failed to encode, 0 changed size\)\.$/,
      );
    expect(errors).toEqual([]);
    await context.close();
  }, 300_000);

  it('holds a valid version 1 recording whose frames, poses and intrinsics are the sample’s', () => {
    const recording = readRecording(zipFile); // the core's zip reader and validator; throws if invalid
    const m = recording.manifest;
    const frames = m.frames;
    const times = frames.map((f) => parseUtcTimeMs(f.time_utc));
    console.log(
      `AR recording: ${frames.length} frames over ${((times.at(-1)! - times[0]!) / 1000).toFixed(2)} s; app: ${JSON.stringify(m.app)}`,
    );
    expect(m.version).toBe(1);
    expect(m.image_patches).toBeUndefined();
    const noticedDrops = /\((\d+) dropped/.exec(savedNotice);
    expect(Number(m.app?.['frames_dropped'] ?? 0)).toBe(noticedDrops ? Number(noticedDrops[1]) : 0);
    expect(m.app).toMatchObject({
      name: 'lumbra-app',
      mode: 'xr',
      reference_space: 'local-floor',
      location_source: 'url',
      heading_source: expect.stringMatching(/^the shadow-tip calibration/),
      frame_rate_limit_hz: 10,
    });
    expect(m.location).toEqual({
      latitude_deg: manifest.location.latitude_deg,
      longitude_deg: manifest.location.longitude_deg,
      elevation_m: 0,
    });
    // lumbra's SPA against the generator's sun: the calibrated yaw within 0.1° of the sample's.
    expect(Math.abs(m.world_yaw_deg - manifest.world_yaw_deg)).toBeLessThan(0.1);
    // The patches: discs at the taps moved by the tracker's correction, on y = 0.
    expect(m.patches.map((p) => [p.id, p.label, p.pair])).toEqual([
      ['lit-1', 'lit', 'pair-1'],
      ['shadow-1', 'shadow', 'pair-1'],
    ]);
    m.patches.forEach((p, i) => {
      const target = centre(i === 0 ? 'paving-lit' : 'paving-shadow');
      if (p.shape.type !== 'disc') throw new Error('disc expected');
      expect(p.shape.radius_m).toBe(0.15);
      console.log(
        `AR recording: ${p.id} disc at ${p.shape.center.join(', ')}, normal ${p.shape.normal.join(', ')}`,
      );
      // The hit test's surface normal (the pose's y axis, Float32, from @iwer/sem's plane).
      expect(Math.hypot(p.shape.normal[0], p.shape.normal[1] - 1, p.shape.normal[2])).toBeLessThan(1e-3);
      for (let c = 0; c < 3; c++)
        expect(Math.abs(p.shape.center[c]! - target[c]! - ANCHOR_SHIFT_M[c]!), `${p.id}[${c}]`).toBeLessThan(
          1e-3,
        );
    });
    // Times: from the URL's instant, ≥ 100 ms apart (the 10 fps cap), about 2 s in all.
    expect(times[0]! - t0).toBeGreaterThanOrEqual(0);
    for (let i = 1; i < times.length; i++) expect(times[i]! - times[i - 1]!).toBeGreaterThanOrEqual(99);
    expect(times.at(-1)! - times[0]!).toBeGreaterThanOrEqual(1900);
    expect(frames.length).toBeGreaterThanOrEqual(8);

    // Each frame's image names its sample frame: the best match over all sample frames from the
    // previous match on (the emulator shows them in order).
    let from = 0;
    let worstPose = 0;
    let worstK = 0;
    let worstImage = 0;
    let nearestOther = Infinity;
    matched = [];
    recording.archive!.media.forEach((entry, i) => {
      const image = jpeg.decode(recording.archive!.zip.read(entry), { useTArray: true });
      expect([image.width, image.height], `frame ${i}`).toEqual([480, 270]);
      let best = -1;
      let bestDiff = Infinity;
      const diffs = new Map<number, number>();
      for (let k = from; k < manifest.frames.length; k++) {
        const d = meanDifference(image.data, sampleRgba(k));
        diffs.set(k, d);
        if (d < bestDiff) [best, bestDiff] = [k, d];
        if (k > best + 30) break; // well past the best: the camera has moved on
      }
      // The next-best frame that is not a neighbour (neighbours are 33 ms apart and nearly alike).
      for (const [k, d] of diffs)
        if (Math.abs(k - best) > 1) nearestOther = Math.min(nearestOther, d - bestDiff);
      matched.push(best);
      from = best;
      worstImage = Math.max(worstImage, bestDiff);
      const sample = manifest.frames[best]!;
      const pose = frames[i]!.camera.world_from_camera;
      pose.forEach(
        (x, e) => (worstPose = Math.max(worstPose, Math.abs(x - sample.camera.world_from_camera[e]!))),
      );
      const k = frames[i]!.camera.intrinsics,
        ks = sample.camera.intrinsics;
      expect([k.width, k.height]).toEqual([ks.width, ks.height]);
      worstK = Math.max(
        worstK,
        Math.abs(k.fx - ks.fx),
        Math.abs(k.fy - ks.fy),
        Math.abs(k.cx - ks.cx),
        Math.abs(k.cy - ks.cy),
      );
    });
    console.log(
      `AR recording: frames matched to sample frames ${matched.join(' ')}; worst mean image difference ${worstImage.toFixed(2)} codes (nearest other frame +${nearestOther.toFixed(2)}); worst pose element difference ${worstPose.toExponential(2)}; worst intrinsics difference ${worstK.toExponential(2)} px`,
    );
    // Recorded JPEG (quality 0.92) of the sample's JPEG: within 2 codes on average; a frame read
    // upside down or off by one differs by far more.
    expect(worstImage).toBeLessThan(2);
    // WebXR hands poses over as Float32Array: 4.8e-7 per unit at these distances (< 8 m).
    expect(worstPose).toBeLessThan(1e-5);
    // The projection matrix is Float32 too: fx ≈ 370 px to ~3e-5 px.
    expect(worstK).toBeLessThan(1e-2);
  });

  it('gives the command line a sun/sky ratio within 15 % of the sample’s ground truth', async () => {
    const { code, stdout, stderr } = await lumbra(['estimate', '--recording', zipFile, '--raw']);
    expect(stderr).toBe('');
    expect(code).toBe(0);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    expect(rows.length).toBe(matched.length);
    let worst = 0;
    let clear = 0;
    rows.forEach((row, i) => {
      const f = manifest.frames[matched[i]!]!;
      if ((Date.parse(f.time_utc as string) - t0) / 1000 >= CLOUD_START_S) return; // the cloud's edge: the truth changes fast
      clear++;
      expect(row.sun_g, `row ${i}`).not.toBe('');
      const gt = f.ground_truth!;
      // The recording has no sky visibility: the command line takes V = 1 for both patches, so by
      // Eq. 6–7 E_sky' = V_s·E_sky and E_sun' = E_sun + (V_l − V_s)·E_sky/(n·ŝ) (as xrMode.test.ts).
      const visibility = gt['sky_visibility'] as Record<string, number>;
      const vl = visibility['paving-lit']!,
        vs = visibility['paving-shadow']!;
      const cos = f.sun_direction_world![1]! / Math.hypot(...f.sun_direction_world!);
      ['r', 'g', 'b'].forEach((c, k) => {
        const sky = gt.sky_irradiance![k]!;
        const predicted = (gt.sun_irradiance![k]! + ((vl - vs) * sky) / cos) / (vs * sky);
        worst = Math.max(worst, Math.abs(Number(row[`sun_${c}`]) / Number(row[`sky_${c}`]) / predicted - 1));
      });
    });
    console.log(
      `CLI on the AR recording: ${clear} clear frames, worst E⊥sun/E⊥sky error against the V = 1 prediction ${(100 * worst).toFixed(1)} %`,
    );
    expect(clear).toBeGreaterThanOrEqual(5);
    // ±15 %: the live AR path's tolerance (xrMode.test.ts; measured 3.5 % there), which the
    // recorder's JPEG re-encode moves by a few per cent more (docs/app.md, "Recording": +3–4 %).
    expect(worst).toBeLessThan(0.15);
  });
});
