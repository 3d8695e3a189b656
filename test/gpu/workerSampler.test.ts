/**
 * WorkerPatchSampler (the sampler in a worker, on an OffscreenCanvas context of its own) gives
 * PatchSampler's results on the page for the same frames, in headless Chromium (real WebGL2 on
 * SwiftShader in both threads, no mocks): the three frames of the tiny fixture recording as
 * VideoFrames of bitmaps, then two VideoFrames of a playing video element showing frame 0 (the
 * camera path: `new VideoFrame(video)`, YUV, uploaded in the worker). Both threads run the same
 * shaders on the same pixels, so the figures must agree to float32 rounding (1e-6 relative);
 * the patches' visibility, the frames' order, tags and times must be identical, and the worker
 * paced itself (no result waited for the GPU, none overwritten). A DaylightPipeline with a
 * `workerSampler` gives the page pipeline's estimates (raw and filtered) for the same frames; on its
 * own loop with a WorkerVideoSource (a playing video of frame 0, no upload on the page) it
 * estimates the fixture's truth: E⊥sun/E⊥sky = 4.275/1.35 = 3.17 in green (the fixture was
 * rendered with Eq. 6–7 from them; ±10 % as camera mode's video path: 8-bit video in between).
 * A worker that cannot start gives a clear reason, takes no frame and leaves no image open.
 */
import { describe, expect, it } from 'vitest';
import type { SampleResult } from '../../src/gpu/sampleResult.js';
import type {
  BothWaysArgs,
  BothWaysResult,
  PipelineEstimateLog,
  FailingWorkerLog,
  WorkerLoopArgs,
} from './pages/workerScenes.js';
import { gpuTestPage, loadTinyFixture, runScenario, toBase64 } from './gpuTestTools.js';

const { manifest, images, patches } = loadTinyFixture();
const page = gpuTestPage();
const RELATIVE = 1e-6;

function expectClose(worker: number, inPage: number, label: string): void {
  if (Number.isNaN(inPage)) {
    expect(worker, label).toBeNaN();
    return;
  }
  expect(Math.abs(worker - inPage), `${label}: worker ${worker}, page ${inPage}`).toBeLessThanOrEqual(
    RELATIVE * Math.max(1e-3, Math.abs(inPage)),
  );
}

function compare(worker: SampleResult, inPage: SampleResult): void {
  const at = `frame ${inPage.frame}`;
  expect(worker.frame, at).toBe(inPage.frame);
  expect(worker.tag, at).toBe(inPage.tag);
  expect(worker.timeUtcMs, at).toBe(inPage.timeUtcMs);
  expectClose(worker.frameMeanLuminance, inPage.frameMeanLuminance, `${at} Ȳ`);
  expect(worker.framePixelCount, at).toBe(inPage.framePixelCount);
  expectClose(worker.exposureChange, inPage.exposureChange, `${at} exposure change`);
  inPage.patches.forEach((p, i) => {
    const w = worker.patches[i]!;
    const label = `${at} ${p.id}`;
    expect(w.visibility, label).toBe(p.visibility);
    expect(w.usable, label).toBe(p.usable);
    expectClose(w.medianLuminance, p.medianLuminance, `${label} median`);
    expectClose(w.madLuminance, p.madLuminance, `${label} MAD`);
    const s = w.statistics,
      t = p.statistics;
    expect(s.pixelCount, label).toBe(t.pixelCount);
    expect(s.validPixelCount, label).toBe(t.validPixelCount);
    expect(s.robustPixelCount, label).toBe(t.robustPixelCount);
    expectClose(s.clippedFraction, t.clippedFraction, `${label} clipped`);
    for (let c = 0; c < 3; c++) {
      expectClose(s.mean[c]!, t.mean[c]!, `${label} mean[${c}]`);
      expectClose(s.robustMean[c]!, t.robustMean[c]!, `${label} robustMean[${c}]`);
    }
  });
}

describe('WorkerPatchSampler', () => {
  it('gives the page sampler’s results for the same VideoFrames (bitmaps and a playing video)', async () => {
    const args: BothWaysArgs = {
      patches,
      frames: manifest.frames.map((f, i) => ({
        width: images[i]!.width,
        height: images[i]!.height,
        pixels: toBase64(images[i]!.data),
        camera: { worldFromCamera: f.camera.world_from_camera, intrinsics: f.camera.intrinsics },
      })),
      videoFrames: 2,
    };
    const out = await runScenario<BothWaysResult>(page(), 'sampleBothWays', args);
    const frames = manifest.frames.length + 2;
    expect(out.page).toHaveLength(frames);
    expect(out.worker).toHaveLength(frames);
    expect(out.workerRenderer).toMatch(/SwiftShader|ANGLE/);
    // The fixture's frames are measured (not all off screen): the comparison compares something.
    expect(out.page[0]!.patches.every((p) => p.usable)).toBe(true);
    expect(out.page[0]!.patches[0]!.statistics.validPixelCount).toBeGreaterThan(50);
    expect(out.page[manifest.frames.length]!.patches.every((p) => p.usable)).toBe(true);
    for (let i = 0; i < frames; i++) compare(out.worker[i]!, out.page[i]!);
    expect(out.workerWaited).toBe(0);
    expect(out.workerDropped).toBe(0);
  }, 180_000);

  it('drives a DaylightPipeline to the page pipeline’s estimates', async () => {
    const args: BothWaysArgs = {
      patches,
      frames: manifest.frames.map((f, i) => ({
        width: images[i]!.width,
        height: images[i]!.height,
        pixels: toBase64(images[i]!.data),
        camera: { worldFromCamera: f.camera.world_from_camera, intrinsics: f.camera.intrinsics },
      })),
      videoFrames: 0,
    };
    const out = await runScenario<{ page: PipelineEstimateLog[]; worker: PipelineEstimateLog[] }>(
      page(),
      'pipelineBothWays',
      args,
    );
    expect(out.page).toHaveLength(manifest.frames.length);
    expect(out.worker.map((e) => [e.tag, e.status])).toEqual(out.page.map((e) => [e.tag, e.status]));
    expect(out.page[0]!.status).toBe('ok');
    out.page.forEach((p, i) => {
      const w = out.worker[i]!;
      for (const key of ['sunIrradiance', 'skyIrradiance', 'filteredSun', 'filteredSky'] as const) {
        expect(w[key]).toHaveLength(p[key].length);
        p[key].forEach((v, c) => expectClose(w[key][c]!, v, `frame ${p.tag} ${key}[${c}]`));
      }
    });
  }, 180_000);

  it('runs its own loop on a video (WorkerVideoSource) to the fixture’s sun/sky ratio', async () => {
    const frame0 = manifest.frames[0]!;
    const args: WorkerLoopArgs = {
      frame: {
        width: images[0]!.width,
        height: images[0]!.height,
        pixels: toBase64(images[0]!.data),
        camera: { worldFromCamera: frame0.camera.world_from_camera, intrinsics: frame0.camera.intrinsics },
      },
      patches,
      sunDirectionWorld: frame0.sun_direction_world as [number, number, number],
      estimates: 3,
    };
    const out = await runScenario<{ estimates: PipelineEstimateLog[]; submitted: number }>(
      page(),
      'workerLoop',
      args,
    );
    // At least 3: results already in flight may arrive in the same poll as the third.
    expect(out.estimates.length).toBeGreaterThanOrEqual(3);
    for (const e of out.estimates) {
      expect(e.status).toBe('ok');
      const ratioG = e.sunIrradiance[1]! / e.skyIrradiance[1]!;
      console.log(`worker loop: green sun/sky ${ratioG.toFixed(4)} (truth 3.1667)`);
      expect(ratioG).toBeGreaterThan(4.275 / 1.35 / 1.1);
      expect(ratioG).toBeLessThan((4.275 / 1.35) * 1.1);
    }
  }, 180_000);

  it('says why when its worker cannot start, and takes no frame', async () => {
    const out = await runScenario<FailingWorkerLog>(page(), 'failingWorker');
    expect(out.rejected).toMatch(/sampler's worker failed/);
    expect(out.problem).toBe(out.rejected);
    expect(out.status).toBe('failed');
    expect(out.submitted).toBe(-1);
    expect(out.imageClosed).toBe(true);
    expect(out.outcome).toBe('context-lost');
  }, 120_000);
});
