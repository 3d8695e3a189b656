/**
 * Each planar occluder's share of a point's hemisphere (src/geometry/occluderFormFactors.ts)
 * against closed forms that do not come from lumbra:
 * - Howell, Mengüç, Daun & Siegel, "A Catalog of Radiation Heat Transfer Configuration Factors"
 *   (www.thermalradiation.net): a plane element to a perpendicular rectangle with one edge in the
 *   element's plane, F = 1/(2π)·[atan(1/Y) − Y/√(X²+Y²)·atan(1/√(X²+Y²))], X = h/b, Y = d/b;
 * - the 2-D strip (Hottel's crossed strings, Howell: "differential element to infinitely long
 *   strip"): an infinitely long wall of height h at distance d covers (1 − d/√(d² + h²))/2 of a
 *   level point's hemisphere, so a taller wall h₂ at d₂ behind a wall h₁ at d₁ shows the point
 *   (d₁/√(d₁² + h₁²) − d₂/√(d₂² + h₂²))/2 above it.
 */
import { describe, expect, it } from 'vitest';
import type { Vec3 } from '../../src/math/vec3.js';
import { occluderFormFactors } from '../../src/geometry/occluderFormFactors.js';
import { skyVisibilityFromPlanes, type OccluderPolygon } from '../../src/geometry/planeSkyVisibility.js';

function perpendicularCorner(b: number, h: number, d: number): number {
  const X = h / b;
  const Y = d / b;
  const r = Math.sqrt(X * X + Y * Y);
  return (Math.atan(1 / Y) - (Y / r) * Math.atan(1 / r)) / (2 * Math.PI);
}

const strip = (d: number, h: number): number => (1 - d / Math.hypot(d, h)) / 2;
const rect = (corners: Vec3[], id?: string): OccluderPolygon => ({ pointsWorld: corners, ...(id && { id }) });
const wallAt = (d: number, h: number, L: number, id?: string): OccluderPolygon =>
  rect(
    [
      [-L, 0, d],
      [L, 0, d],
      [L, h, d],
      [-L, h, d],
    ],
    id,
  );
const ORIGIN: Vec3 = [0, 0, 0];
const UP: Vec3 = [0, 1, 0];

describe('occluderFormFactors', () => {
  it('a lone finite wall: the perpendicular-rectangle formula, exactly, and the side facing the point', () => {
    const [b, h, d] = [1.5, 2.5, 0.85];
    const wall = rect(
      [
        [0, 0, d],
        [b, 0, d],
        [b, h, d],
        [0, h, d],
      ],
      'wall',
    );
    const r = occluderFormFactors(ORIGIN, UP, [wall]);
    expect(r.status).toBe('ok');
    expect(r.split).toBe('exact');
    expect(r.occluders).toHaveLength(1);
    expect(r.occluders[0]!.id).toBe('wall');
    expect(r.occluders[0]!.formFactor).toBeCloseTo(perpendicularCorner(b, h, d), 12);
    expect(r.occluders[0]!.seenSideNormalWorld.map((c) => c + 0)).toEqual([0, 0, -1]);
    // Seen from the other side, the other normal; either winding.
    const back = occluderFormFactors([0, 0, 2 * d], UP, [rect([...wall.pointsWorld].reverse() as Vec3[])]);
    expect(back.occluders[0]!.seenSideNormalWorld.map((c) => c + 0)).toEqual([0, 0, 1]);
    expect(back.occluders[0]!.formFactor).toBeCloseTo(perpendicularCorner(b, h, d), 12);
  });

  it('an infinitely long wall strip: (1 − d/√(d² + h²))/2', () => {
    for (const [d, h] of [
      [0.85, 2.5],
      [2, 1],
    ] as const) {
      const r = occluderFormFactors(ORIGIN, UP, [wallAt(d, h, 1e6)]);
      expect(r.occluders[0]!.formFactor).toBeCloseTo(strip(d, h), 5);
    }
  });

  it('a wall behind a lower wall: the near one exact, the far one only above it (strip formulas)', () => {
    const [d1, h1, d2, h2] = [1, 1, 3, 6];
    const near = wallAt(d1, h1, 1e5, 'near');
    const far = wallAt(d2, h2, 1e5, 'far');
    const r = occluderFormFactors(ORIGIN, UP, [far, near]);
    expect(r.split).toBe('sampled');
    const byId = Object.fromEntries(r.occluders.map((o) => [o.id, o.formFactor]));
    // The sum is the exact union; the split is sampled on a 64² grid of directions.
    expect(r.blocked).toBeCloseTo(strip(d2, h2), 5);
    // Measured: 1.8e-4 off each.
    expect(Math.abs(byId.near! - strip(d1, h1))).toBeLessThan(1e-3);
    expect(Math.abs(byId.far! - (d1 / Math.hypot(d1, h1) - d2 / Math.hypot(d2, h2)) / 2)).toBeLessThan(1e-3);
  });

  it("sums to skyVisibilityFromPlanes' blocked for a box, and a box's hidden faces get nothing", () => {
    // A 0.2 m thick wall box 2.5 m high, 4 m long, 0.85 m from the point: six faces.
    const [x0, x1, y1, z0, z1] = [-2, 2, 2.5, 0.85, 1.05];
    const faces: OccluderPolygon[] = [
      rect(
        [
          [x0, 0, z0],
          [x1, 0, z0],
          [x1, y1, z0],
          [x0, y1, z0],
        ],
        'front',
      ),
      rect(
        [
          [x0, 0, z1],
          [x1, 0, z1],
          [x1, y1, z1],
          [x0, y1, z1],
        ],
        'back',
      ),
      rect(
        [
          [x0, y1, z0],
          [x1, y1, z0],
          [x1, y1, z1],
          [x0, y1, z1],
        ],
        'top',
      ),
      rect(
        [
          [x0, 0, z0],
          [x1, 0, z0],
          [x1, 0, z1],
          [x0, 0, z1],
        ],
        'bottom',
      ),
      rect(
        [
          [x0, 0, z0],
          [x0, y1, z0],
          [x0, y1, z1],
          [x0, 0, z1],
        ],
        'left',
      ),
      rect(
        [
          [x1, 0, z0],
          [x1, y1, z0],
          [x1, y1, z1],
          [x1, 0, z1],
        ],
        'right',
      ),
    ];
    const point: Vec3 = [0.3, 0, 0];
    const r = occluderFormFactors(point, UP, faces);
    expect(r.blocked).toBeCloseTo(skyVisibilityFromPlanes(point, UP, faces).blocked, 12);
    const ids = r.occluders.map((o) => o.id);
    expect(ids).not.toContain('back');
    expect(ids).not.toContain('top'); // seen from below its plane: behind the front face
    expect(ids).not.toContain('bottom'); // the ground the point stands on
    const front = r.occluders.find((o) => o.id === 'front')!;
    // The front face alone is the box's big share; the end faces are seen nearly edge-on.
    expect(front.formFactor / r.blocked).toBeGreaterThan(0.95);
  });

  it('no polygons, or polygons that hide nothing: nothing; bad input: a status, no NaN', () => {
    expect(occluderFormFactors(ORIGIN, UP, []).occluders).toEqual([]);
    const below = rect([
      [-1, -2, 1],
      [1, -2, 1],
      [1, -1, 1],
      [-1, -1, 1],
    ]);
    const r = occluderFormFactors(ORIGIN, UP, [below, { pointsWorld: [[0, 0, 0]] }]);
    expect(r.occluders).toEqual([]);
    expect(r.blocked).toBe(0);
    expect(r.skipped).toEqual([{ index: 1, reason: 'too-few-points' }]);
    expect(occluderFormFactors(ORIGIN, [0, 0, 0], [below]).status).toBe('invalid-normal');
    expect(occluderFormFactors([Number.NaN, 0, 0], UP, [below]).status).toBe('invalid-point');
  });
});
