/**
 * The committed ground-truth recordings — the still scene fixtures (test/fixtures/scenes/*) and
 * the bundled sample (examples/sample-recording) — still match the recording format: lumbra's
 * reader validates each manifest (JSON Schema and the checks beyond it) and decodes every frame at
 * its intrinsics' size. Beside that, what the generator promises about them: ground truth in every
 * frame, ray-traced sky visibilities in [0, 1], a lit patch in the sun and a shadow patch out of
 * it, and a sun direction that is lumbra's SPA for the frame's time and place (the generator asks
 * lumbra for it: bench/scenes/sunPosition.ts), to 1e-6.
 *
 * Regenerate them with `make sample` and `python -m lumbra_scenes fixtures` (bench/scenes/README.md).
 */
import { readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import { frameTimeMs } from '../../src/recording/manifest.js';
import { recordingSunDirectionWorld } from '../../src/recording/frameSun.js';
import { patchSkyVisibilityFromPlanes } from '../../src/recording/patchSkyVisibility.js';

const FIXTURES = 'test/fixtures/scenes';
const SAMPLE = 'examples/sample-recording';
const fixtureDirs = readdirSync(FIXTURES)
  .map((name) => join(FIXTURES, name))
  .filter((dir) => statSync(dir).isDirectory());

function folderBytes(dir: string): number {
  return readdirSync(dir, { withFileTypes: true }).reduce(
    (sum, e) => sum + (e.isDirectory() ? folderBytes(join(dir, e.name)) : statSync(join(dir, e.name)).size),
    0,
  );
}

async function checkRecording(dir: string, frameStep = 1): Promise<void> {
  const recording = readRecording(dir);
  const { manifest } = recording;
  for (let i = 0; i < manifest.frames.length; i += frameStep) {
    const frame = manifest.frames[i]!;
    const image = await readFrameImage(recording, i);
    expect(image.width).toBe(frame.camera.intrinsics.width);
    const truth = frame.ground_truth;
    expect(truth?.sun_irradiance).toHaveLength(3);
    expect(truth?.sky_irradiance).toHaveLength(3);
    // The sun direction is lumbra's apparent sun for the frame (1e-6: the JSON keeps 9 decimals).
    const expected = recordingSunDirectionWorld(manifest, frameTimeMs(frame));
    frame.sun_direction_world!.forEach((x, k) => expect(x).toBeCloseTo(expected[k]!, 6));
    const sunVisibility = truth?.sun_visibility as Record<string, number>;
    for (const patch of manifest.patches) {
      expect(patch.sky_visibility).toBeGreaterThan(0);
      expect(patch.sky_visibility).toBeLessThanOrEqual(1);
      expect(sunVisibility[patch.id]).toBe(patch.label === 'lit' ? 1 : 0);
    }
  }
}

describe('still scene fixtures', () => {
  it('has a few', () => {
    expect(fixtureDirs.length).toBeGreaterThanOrEqual(3);
  });
  for (const dir of fixtureDirs) {
    it(`${dir} is a valid recording with ground truth`, async () => {
      await checkRecording(dir);
      // "Small: tens of kB each."
      expect(folderBytes(dir)).toBeLessThan(100_000);
    });
  }
});

describe('the bundled sample recording', () => {
  it('is a valid recording of at least 10 s at 30 fps, within 15 MB', async () => {
    // Every 5th frame is decoded (all of them are validated as part of the manifest).
    await checkRecording(SAMPLE, 5);
    const { manifest } = readRecording(SAMPLE);
    const times = manifest.frames.map(frameTimeMs);
    const spanS = (times.at(-1)! - times[0]!) / 1000 + 1 / 30;
    expect(spanS).toBeGreaterThanOrEqual(10);
    const intervals = times.slice(1).map((t, i) => t - times[i]!);
    // 30 fps, the times written to the millisecond: every interval is 33 or 34 ms.
    for (const dt of intervals) expect(Math.abs(dt - 1000 / 30)).toBeLessThanOrEqual(1);
    expect(folderBytes(SAMPLE)).toBeLessThanOrEqual(15 * 1024 * 1024);
    // A cloud covers the sun and leaves again.
    const cover = manifest.frames.map((f) => f.ground_truth?.cloud_cover as number);
    expect(cover[0]).toBe(0);
    expect(Math.max(...cover)).toBe(1);
    expect(cover.at(-1)).toBe(0);
  });

  it("carries its courtyard's walls and boxes as planes that give each patch the renderer's V", () => {
    // Version 3: the generator's boxes as faces (lumbra_scenes.planes), what the app's Auto and
    // `estimate --recording --auto` use. They must be the rendered geometry: V from them in
    // closed form (src/geometry/planeSkyVisibility.ts) against Mitsuba's ray-traced V that each
    // patch carries (2048 rays × 256 points). Tolerance 0.01 (measured ≤ 0.005): the person and the lamp post are
    // cylinders and spheres, not planes, and the ray-traced V has ~0.005 Monte Carlo noise.
    const { manifest } = readRecording(SAMPLE);
    expect(manifest.version).toBe(3);
    const planes = manifest.planes ?? [];
    expect(planes.length).toBeGreaterThan(0);
    for (const patch of manifest.patches) {
      const fromPlanes = patchSkyVisibilityFromPlanes(patch.shape, manifest.ground_plane.normal, planes);
      expect(fromPlanes.skippedPlanes, patch.id).toEqual([]);
      expect(Math.abs(fromPlanes.skyVisibility - patch.sky_visibility!), patch.id).toBeLessThan(0.01);
    }
  });
});
