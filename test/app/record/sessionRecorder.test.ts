/**
 * The session recorder (app/src/record/sessionRecorder.ts) driven directly in the page, as a mode would
 * drive it, on canvases of known colour: the encoded frames decode to those colours (PNG exactly,
 * JPEG within a few codes), a busy encoder drops frames and the manifest says how many, the
 * duration and size limits stop the recording and say which, a world-patch session (what WebXR
 * will record) is saved as version 1, and a session that cannot be saved says why. Every zip is
 * read back in Node with the core's zip reader and validator.
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import jpeg from 'jpeg-js';
import pngjs from 'pngjs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { readRecording, type Recording } from '../../../src/node/recordingFiles.js';
import { startBrowserHarness, type BrowserHarness } from '../../browser/harness.js';
import { APP_VIEWPORT, appPath, waitForApi } from '../appHarness.js';

/** What the page hands back: the saved zip (base64) and the recorder's counts, or the error. */
interface Outcome {
  zip?: string;
  fileName?: string;
  error?: string;
  limits: string[];
  taken: number;
}

/** The scenario, run in the page: options for the recorder and how frames are fed. */
interface Scenario {
  type: 'image/jpeg' | 'image/png';
  limits: Record<string, number>;
  maxPending: number;
  frames: number;
  stepS: number;
  /** ms to wait between frames (0: all in one go). */
  waitMs: number;
  patches: 'image' | 'world' | 'none';
  /** After the first frame, wait until a limit has fired before offering the others. */
  awaitLimit?: boolean;
}

const BASE: Scenario = {
  type: 'image/png',
  limits: {},
  maxPending: 16,
  frames: 5,
  stepS: 0.2,
  waitMs: 40,
  patches: 'image',
};
/** The colour drawn on frame k: distinct per frame, away from the codec's clipping. */
const colourOf = (k: number): [number, number, number] => [40 + 20 * k, 200 - 10 * k, 90];

async function run(page: Page, scenario: Scenario): Promise<Outcome> {
  return page.evaluate(async (s) => {
    // Through Function: a literal import() here would be rewritten by vitest's module runner.
    const load = new Function('url', 'return import(url)') as (
      url: string,
    ) => Promise<typeof import('../../../app/src/record/sessionRecorder.js')>;
    const { SessionRecorder } = await load('/app/src/record/sessionRecorder.ts');
    const recorder = new SessionRecorder(s.limits, { type: s.type, maxPending: s.maxPending });
    const limits: string[] = [];
    recorder.onlimit = (limit) => limits.push(limit);
    recorder.start({
      startUtcMs: Date.parse('2024-06-21T14:00:00Z'),
      location: { latitude_deg: 57.05, longitude_deg: 9.92, elevation_m: 5 },
      worldYawDeg: 12.5,
      app: { mode: 'test' },
    });
    if (s.patches === 'image') {
      recorder.setPatches([
        {
          id: 'lit-1',
          label: 'lit',
          pair: 'p',
          outlinePx: [
            [4, 4],
            [20, 4],
            [20, 20],
            [4, 20],
          ],
        },
        {
          id: 'shadow-1',
          label: 'shadow',
          pair: 'p',
          outlinePx: [
            [40, 4],
            [56, 4],
            [56, 20],
            [40, 20],
          ],
        },
      ]);
    } else if (s.patches === 'world') {
      recorder.setPatches([
        {
          id: 'lit-1',
          label: 'lit',
          pair: 'p',
          shape: { type: 'disc', center: [0, 0, -1], normal: [0, 1, 0], radius_m: 0.1 },
        },
        {
          id: 'shadow-1',
          label: 'shadow',
          pair: 'p',
          shape: { type: 'disc', center: [0.5, 0, -1], normal: [0, 1, 0], radius_m: 0.1 },
        },
      ]);
    }
    const canvas = document.createElement('canvas');
    canvas.width = 64;
    canvas.height = 48;
    const g = canvas.getContext('2d')!;
    const pose = [1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 1.5, 0, 1];
    const intrinsics = { fx: 50, fy: 50, cx: 32, cy: 24, width: 64, height: 48 };
    let taken = 0;
    for (let k = 0; k < s.frames; k++) {
      const [r, gr, b] = [40 + 20 * k, 200 - 10 * k, 90];
      g.fillStyle = `rgb(${r}, ${gr}, ${b})`;
      g.fillRect(0, 0, 64, 48);
      if (recorder.addFrame(canvas, k * s.stepS, pose, intrinsics, { tag: k })) taken++;
      recorder.setPatchOffset(k, 'lit-1', [k, 0]);
      recorder.setPatchOffset(k, 'shadow-1', k === 1 ? null : [0, -k]);
      if (s.waitMs > 0) await new Promise((done) => setTimeout(done, s.waitMs));
      // The encoder's first frame takes a variable time (the worker starts): wait for the limit itself.
      while (s.awaitLimit === true && k === 0 && limits.length === 0)
        await new Promise((done) => setTimeout(done, 10));
    }
    try {
      const saved = await recorder.stop();
      const bytes = new Uint8Array(await saved.blob.arrayBuffer());
      let binary = '';
      for (let i = 0; i < bytes.length; i += 0x8000)
        binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
      return { zip: btoa(binary), fileName: saved.fileName, limits, taken };
    } catch (error) {
      return { error: (error as Error).message, limits, taken };
    }
  }, scenario);
}

describe('the session recorder in the browser', () => {
  let harness: BrowserHarness;
  let page: Page;
  let dir: string;
  let count = 0;

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-recorder-'));
    harness = await startBrowserHarness();
    page = await harness.openPage(
      appPath({ sky: '4', recording: '/test/fixtures/recordings/tiny/' }),
      APP_VIEWPORT,
    );
    await waitForApi(page, "api.mode === 'playback'");
  }, 180_000);

  afterAll(async () => {
    await harness?.close();
    rmSync(dir, { recursive: true, force: true });
  });

  /** The outcome's zip, read and validated by the core (throws if invalid). */
  function saved(outcome: Outcome): Recording {
    if (!outcome.zip) throw new Error(`not saved: ${outcome.error}`);
    const file = join(dir, `${count++}-${outcome.fileName}`);
    writeFileSync(file, Buffer.from(outcome.zip, 'base64'));
    return readRecording(file);
  }

  function pixel(recording: Recording, frame: number): number[] {
    const bytes = recording.archive!.zip.read(recording.archive!.media[frame]!);
    const data = recording.manifest.frames[frame]!.image!.endsWith('.png')
      ? pngjs.PNG.sync.read(Buffer.from(bytes)).data
      : jpeg.decode(bytes, { useTArray: true }).data;
    const i = 4 * (24 * 64 + 32);
    return [data[i]!, data[i + 1]!, data[i + 2]!];
  }

  it('saves every frame offered, PNG frames exactly as drawn, times and offsets as given', async () => {
    const outcome = await run(page, BASE);
    expect(outcome.fileName).toBe('lumbra-20240621-140000.zip');
    const r = saved(outcome);
    const m = r.manifest;
    expect(m.version).toBe(2);
    expect(m.frames).toHaveLength(5);
    expect(m.frames.map((f) => f.time_utc)).toEqual(
      [0, 200, 400, 600, 800].map((ms) => new Date(Date.parse('2024-06-21T14:00:00Z') + ms).toISOString()),
    );
    for (let k = 0; k < 5; k++) expect(pixel(r, k)).toEqual(colourOf(k));
    expect(m.world_yaw_deg).toBe(12.5);
    expect(m.app).toMatchObject({ name: 'lumbra-app', mode: 'test', frames_dropped: 0 });
    // Offsets from where each patch was first found (frame 0 here): lit moved k px right, shadow k px up.
    expect(m.frames.map((f) => f.patch_offsets_px)).toEqual(
      [0, 1, 2, 3, 4].map((k) => ({ 'lit-1': [k, 0], 'shadow-1': k === 1 ? null : [0, k === 0 ? 0 : -k] })),
    );
    expect(m.image_patches![0]!.outline_px).toEqual([
      [4, 4],
      [20, 4],
      [20, 20],
      [4, 20],
    ]);
  });

  it('keeps JPEG frames within a few codes of what was drawn', async () => {
    const r = saved(await run(page, { ...BASE, type: 'image/jpeg' }));
    expect(r.manifest.frames[0]!.image).toBe('frames/000000.jpg');
    for (let k = 0; k < 5; k++)
      pixel(r, k).forEach((v, c) => expect(Math.abs(v - colourOf(k)[c]!)).toBeLessThanOrEqual(3));
  });

  it('drops what a busy encoder cannot take, and says how many in the manifest', async () => {
    const outcome = await run(page, { ...BASE, frames: 12, waitMs: 0, maxPending: 2, stepS: 0.2 });
    const m = saved(outcome).manifest;
    expect(outcome.taken).toBe(2);
    expect(m.frames).toHaveLength(2);
    expect(m.app).toMatchObject({
      frames_dropped: 10,
      frames_dropped_why: '10 found the encoder busy, 0 failed to encode, 0 changed size',
    });
  });

  it('keeps at most maxFrameRateHz frames per second', async () => {
    const outcome = await run(page, { ...BASE, frames: 10, stepS: 0.05, limits: { maxFrameRateHz: 10 } });
    const m = saved(outcome).manifest;
    // Offered at 0, 0.05, …, 0.45 s: taken at 0.1 s intervals, 0, 0.1, …, 0.4.
    expect(m.frames).toHaveLength(5);
    expect(m.app).toMatchObject({ frames_dropped: 0, frame_rate_limit_hz: 10 });
  });

  it('stops at the duration limit and at the size limit, and says which', async () => {
    const long = await run(page, { ...BASE, frames: 10, stepS: 0.25, limits: { maxDurationS: 1 } });
    expect(long.limits).toEqual(['duration']);
    const lm = saved(long).manifest;
    expect(lm.frames).toHaveLength(5); // 0, 0.25, …, 1 s
    expect(lm.app!['stopped_by_limit']).toBe('duration');
    // One byte: the first encoded frame reaches it. The other five are offered once the limit has
    // fired (the worker's start makes the first encode take a variable time), and none is taken.
    const big = await run(page, { ...BASE, frames: 6, waitMs: 0, awaitLimit: true, limits: { maxBytes: 1 } });
    expect(big.limits).toEqual(['bytes']);
    const bm = saved(big).manifest;
    expect(big.taken).toBe(1);
    expect(bm.frames).toHaveLength(big.taken);
    expect(bm.app!['stopped_by_limit']).toBe('bytes');
  });

  it('saves a world-patch session (no image patches) as version 1', async () => {
    const m = saved(await run(page, { ...BASE, patches: 'world' })).manifest;
    expect(m.version).toBe(1);
    expect(m.patches.map((p) => p.shape.type)).toEqual(['disc', 'disc']);
    expect(m.image_patches).toBeUndefined();
    expect(m.frames[0]!.patch_offsets_px).toBeUndefined();
  });

  it('says why a session cannot be saved: no patches, no frames', async () => {
    const none = await run(page, { ...BASE, patches: 'none' });
    expect(none.error).toBe(
      'no patches were given: a recording needs at least one pair of a lit and a shadow patch',
    );
    const empty = await run(page, { ...BASE, frames: 0 });
    expect(empty.error).toBe('no frame was recorded');
  });
});
