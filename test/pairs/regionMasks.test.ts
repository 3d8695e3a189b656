/**
 * erodeRegionClasses (both classes of a labelling of regions eroded in one pass pair, the class
 * read from the region labels, only the rows asked for) against the definition it replaces: per
 * class, erode() of that class's pixel mask — on random region labellings with runs of every
 * length, holes of no measurement (region −1), neighbouring regions of one class, radii 0–3 and
 * random row ranges; into buffers passed in that hold another labelling's result (how findPairs
 * reuses them), the same.
 */
import { describe, expect, it } from 'vitest';
import { erode, erodeRegionClasses } from '../../src/pairs/regionMasks.js';
import { seededRandom } from '../seededRandom.js';

describe('erodeRegionClasses', () => {
  it('equals erode() of each class mask, pixel for pixel, on the rows asked for', () => {
    const random = seededRandom(11);
    for (let trial = 0; trial < 60; trial++) {
      const width = 5 + Math.floor(random() * 40);
      const height = 5 + Math.floor(random() * 30);
      const regions = 1 + Math.floor(random() * 12);
      const labels = new Int32Array(width * height);
      // Blobs: each row copies the row above with a few changes, so runs of every region, of
      // regions of one class side by side and of −1 have every length in both directions.
      const pick = () => (random() < 0.1 ? -1 : Math.floor(random() * regions));
      for (let x = 0; x < width; x++) labels[x] = pick();
      for (let p = width; p < labels.length; p++) labels[p] = random() < 0.15 ? pick() : labels[p - width]!;
      const shadowOfRegion = Uint8Array.from({ length: regions }, () => (random() < 0.5 ? 1 : 0));
      const classOf = Uint8Array.from(labels, (l) => (l < 0 ? 0 : shadowOfRegion[l] ? 2 : 1));
      const radius = trial % 4;
      const rowFrom = trial % 3 === 0 ? 0 : Math.floor(random() * height);
      const rowTo = trial % 3 === 0 ? height - 1 : rowFrom + Math.floor(random() * (height - rowFrom));
      const fresh = erodeRegionClasses(labels, shadowOfRegion, width, height, radius, rowFrom, rowTo);
      const dirty = Uint8Array.from(classOf, () => Math.floor(random() * 3));
      const reused = erodeRegionClasses(
        labels,
        shadowOfRegion,
        width,
        height,
        radius,
        rowFrom,
        rowTo,
        dirty,
        dirty.map((v) => 2 - v),
      );
      expect(reused).toBe(dirty);
      const eroded = [1, 2].map((c) =>
        erode(
          classOf.map((v) => (v === c ? 1 : 0)),
          width,
          height,
          radius,
        ),
      );
      for (let p = rowFrom * width; p < (rowTo + 1) * width; p++) {
        const c = classOf[p]!;
        const want = c === 0 ? 0 : eroded[c - 1]![p]! ? c : 0;
        expect(fresh[p]).toBe(want);
        expect(reused[p]).toBe(want);
      }
    }
  });
});
