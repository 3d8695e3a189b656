/**
 * The sampling benchmarks' scene (bench/sampling.bench.ts, bench/sampling-profile.ts): the tiny
 * fixture recording's first camera and patches, its intrinsics scaled to width × height (the
 * principal point centred).
 */
import { readFileSync } from 'node:fs';
import type { RecordingManifest } from '../../src/recording/manifest.js';
import type { SamplingBenchArgs } from './samplingPage.js';

export function fixtureSamplingArgs(width: number, height: number): SamplingBenchArgs {
  const manifest = JSON.parse(
    readFileSync(new URL('../../test/fixtures/recordings/tiny/recording.json', import.meta.url), 'utf8'),
  ) as RecordingManifest;
  const camera = manifest.frames[0]!.camera;
  const scale = width / camera.intrinsics.width;
  return {
    width,
    height,
    camera: {
      world_from_camera: camera.world_from_camera,
      intrinsics: {
        fx: camera.intrinsics.fx * scale,
        fy: camera.intrinsics.fy * scale,
        cx: width / 2,
        cy: height / 2,
        width,
        height,
      },
    },
    patches: manifest.patches,
  };
}
