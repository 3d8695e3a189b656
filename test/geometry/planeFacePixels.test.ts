/**
 * The pixels that show one side of a plane (src/geometry/planeFacePixels.ts), against the pinhole
 * projection worked by hand: a camera at the origin looking down −z (fx = fy = 100 px, 64 × 64,
 * principal point at the centre) sees a square of side 0.4 m at z = −2 as u, v ∈ [22, 42] px —
 * 20 × 20 pixel centres, 18 × 18 once eroded by one pixel; a nearer square hides what it covers.
 */
import { describe, expect, it } from 'vitest';
import type { PinholeCamera } from '../../src/geometry/camera.js';
import { firstHitPolygonMap, planeFacePixels } from '../../src/geometry/planeFacePixels.js';
import type { OccluderPolygon } from '../../src/geometry/planeSkyVisibility.js';
import type { Vec3 } from '../../src/math/vec3.js';

const CAMERA: PinholeCamera = {
  worldFromCamera: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
  intrinsics: { fx: 100, fy: 100, cx: 32, cy: 32, width: 64, height: 64 },
};
const square = (half: number, z: number, x0 = 0, y0 = 0): OccluderPolygon => ({
  pointsWorld: [
    [x0 - half, y0 - half, z],
    [x0 + half, y0 - half, z],
    [x0 + half, y0 + half, z],
    [x0 - half, y0 + half, z],
  ] as Vec3[],
});

describe('planeFacePixels', () => {
  it('a square facing the camera: its 20 × 20 pixel centres, 18 × 18 eroded; none from its back side', () => {
    const polygons = [square(0.2, -2)];
    const map = firstHitPolygonMap(CAMERA, polygons);
    expect(map.reduce((n, h) => n + (h === 0 ? 1 : 0), 0)).toBe(400);
    const pixels = planeFacePixels(CAMERA, polygons, 0, [0, 0, 1]);
    expect(pixels).toHaveLength(18 * 18);
    for (const p of pixels) {
      const [u, v] = [(p % 64) + 0.5, Math.floor(p / 64) + 0.5];
      expect(u > 23 && u < 41 && v > 23 && v < 41).toBe(true);
    }
    expect(planeFacePixels(CAMERA, polygons, 0, [0, 0, -1])).toEqual([]);
  });

  it('a nearer square hides what it covers; invalid polygons hit nothing', () => {
    // 0.1 m half-side at z = −1, offset to cover the far square's right half: u ∈ [32, 52].
    const polygons = [square(0.2, -2), square(0.1, -1, 0.1), { pointsWorld: [[0, 0, -1]] as Vec3[] }];
    const far = planeFacePixels(CAMERA, polygons, 0, [0, 0, 1]);
    // Left of u = 32 only (columns 22…31), eroded: columns 23…30 and rows 23…40.
    expect(far).toHaveLength(8 * 18);
    expect(planeFacePixels(CAMERA, polygons, 2, [0, 0, 1])).toEqual([]);
  });
});
