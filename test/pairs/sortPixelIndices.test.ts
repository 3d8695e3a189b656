/**
 * sortPixelIndices (the ensemble vote's radix sort of pixel indices) against Array.prototype.sort
 * with a numeric comparison, for sizes of image that need one, two and three 11-bit passes.
 */
import { describe, expect, it } from 'vitest';
import { sortPixelIndices } from '../../src/pairs/ensemble.js';
import { seededRandom } from '../seededRandom.js';

describe('sortPixelIndices', () => {
  it('sorts ascending, as a numeric sort does, below any limit', () => {
    const random = seededRandom(3);
    for (const limit of [1, 7, 2048, 2049, 68160, 1 << 22, (1 << 22) + 5, 2 ** 32 - 1]) {
      for (const length of [0, 1, 2, 300, 5000]) {
        const values = Uint32Array.from({ length }, () => Math.floor(random() * limit));
        const got = sortPixelIndices(values, limit);
        expect(Array.from(got)).toEqual(Array.from(values).sort((a, b) => a - b));
      }
    }
  });
});
