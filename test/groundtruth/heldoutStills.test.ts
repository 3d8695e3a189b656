// The held-out stills of bench/auto/heldout (bench/scenes/heldout_stills.py; scored by
// bench/auto/fusionAblation.ts): valid version 3 recordings whose planes include every box face
// and bank of the scene, whose sun is lumbra's apparent sun for their time and place (1e-6: the
// JSON keeps 9 decimals), whose patches are lit and shadowed as labelled, with the generator's
// shadow mask beside each (one byte a pixel: 255 shadowed ground, 0 lit ground, 128 not ground).
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import pngjs from 'pngjs';
import { describe, expect, it } from 'vitest';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import { frameTimeMs } from '../../src/recording/manifest.js';
import { recordingSunDirectionWorld } from '../../src/recording/frameSun.js';

const ROOT = 'bench/auto/heldout';
const dirs = readdirSync(ROOT)
  .map((name) => join(ROOT, name))
  .filter((dir) => statSync(dir).isDirectory());

describe('held-out stills', () => {
  it('has the 14 the docs score', () => {
    expect(dirs.length).toBe(14);
  });
  for (const dir of dirs) {
    it(`${dir} is a valid version 3 still with its planes and shadow mask`, async () => {
      const recording = readRecording(dir);
      const { manifest } = recording;
      expect(manifest.version).toBe(3);
      const planes = manifest.planes ?? [];
      // A canopy or wall is one box (6 faces); a bank adds its rectangle.
      expect(planes.length).toBe(dir.includes('slope') ? 7 : 6);
      expect(manifest.frames).toHaveLength(1);
      const frame = manifest.frames[0]!;
      const image = await readFrameImage(recording, 0);
      const expected = recordingSunDirectionWorld(manifest, frameTimeMs(frame));
      frame.sun_direction_world!.forEach((x, k) => expect(x).toBeCloseTo(expected[k]!, 6));
      const sunVisibility = frame.ground_truth?.sun_visibility as Record<string, number>;
      for (const patch of manifest.patches)
        expect(sunVisibility[patch.id]).toBe(patch.label === 'lit' ? 1 : 0);
      const png = pngjs.PNG.sync.read(readFileSync(join(dir, 'mask.png')));
      expect([png.width, png.height]).toEqual([image.width, image.height]);
      const counts = new Map<number, number>();
      for (let p = 0; p < png.width * png.height; p++)
        counts.set(png.data[4 * p]!, (counts.get(png.data[4 * p]!) ?? 0) + 1);
      expect([...counts.keys()].every((v) => v === 0 || v === 128 || v === 255)).toBe(true);
      expect(counts.get(255) ?? 0).toBeGreaterThan(1000); // a sun shadow on the ground in view
      expect(counts.get(0) ?? 0).toBeGreaterThan(1000); // and lit ground
    });
  }
});
