/**
 * erodeClasses (both classes of a labelling eroded in one pass pair) against the definition it
 * replaces: per class, erode() of that class's mask — on random labellings with runs of every
 * length, holes of no measurement, and radii 0–3; and into buffers passed in that hold another
 * labelling's result (how findPairs reuses them), the same.
 */
import { describe, expect, it } from 'vitest';
import { erode, erodeClasses } from '../../src/pairs/regionMasks.js';
import { seededRandom } from '../seededRandom.js';

describe('erodeClasses', () => {
  it('equals erode() of each class mask, pixel for pixel', () => {
    const random = seededRandom(11);
    for (let trial = 0; trial < 40; trial++) {
      const width = 5 + Math.floor(random() * 40);
      const height = 5 + Math.floor(random() * 30);
      const classOf = new Uint8Array(width * height);
      // Blobs: each row copies the row above with a few changes, so runs of both classes and of 0
      // have every length in both directions.
      for (let x = 0; x < width; x++) classOf[x] = Math.floor(random() * 3);
      for (let p = width; p < classOf.length; p++)
        classOf[p] = random() < 0.15 ? Math.floor(random() * 3) : classOf[p - width]!;
      const radius = trial % 4;
      const both = erodeClasses(classOf, width, height, radius);
      const dirty = Uint8Array.from(classOf, () => Math.floor(random() * 3));
      const reused = erodeClasses(
        classOf,
        width,
        height,
        radius,
        dirty,
        dirty.map((v) => 2 - v),
      );
      expect(reused).toBe(dirty);
      expect(Array.from(reused)).toEqual(Array.from(both));
      for (const c of [1, 2]) {
        const mask = classOf.map((v) => (v === c ? 1 : 0));
        const one = erode(mask, width, height, radius);
        for (let p = 0; p < mask.length; p++) if (classOf[p] === c) expect(both[p]).toBe(one[p]);
      }
      for (let p = 0; p < classOf.length; p++) if (classOf[p] === 0) expect(both[p]).toBe(0);
    }
  });
});
