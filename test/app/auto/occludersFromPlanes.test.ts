/**
 * (Node) The planes Auto sends the worker (pairProposer.ts `occludersFromPlanes`): a plane the
 * sky-visibility code skips is left out, so one bad plane of a recording costs that plane and not
 * the proposal (proposePairs refuses a malformed occluder as invalid input).
 */
import { describe, expect, it } from 'vitest';
import { occludersFromPlanes } from '../../../app/src/auto/pairProposer.js';
import { proposePairs, type RecordingPlane, type Vec3 } from '../../../src/index.js';

const wall: Vec3[] = [
  [-1, 0, -3],
  [1, 0, -3],
  [1, 2, -3],
  [-1, 2, -3],
];

describe('occludersFromPlanes', () => {
  it('keeps the planar outlines with an area, under their ids, and leaves the others out', () => {
    const planes: RecordingPlane[] = [
      { id: 'wall', polygon: wall },
      {
        id: 'collinear',
        polygon: [
          [0, 0, 0],
          [1, 1, 1],
          [2, 2, 2],
        ],
      },
      {
        id: 'two-points',
        polygon: [
          [0, 0, 0],
          [1, 0, 0],
        ],
      },
      {
        id: 'not-finite',
        polygon: [
          [0, 0, 0],
          [1, 0, 0],
          [0, Number.NaN, 1],
        ],
      },
      {
        id: 'bent',
        polygon: [
          [0, 0, 0],
          [1, 0, 0],
          [1, 1, 0],
          [0, 1, 1],
        ],
      },
    ];
    expect(occludersFromPlanes(planes)).toEqual([{ id: 'wall', pointsWorld: wall }]);
    expect(occludersFromPlanes([])).toEqual([]);
  });

  it('gives proposePairs occluders it accepts where the raw planes would be refused', () => {
    const image = {
      width: 64,
      height: 48,
      data: new Float32Array(64 * 48 * 3).fill(0.2),
      clipThresholdLinear: 0.99,
    };
    const groundView = {
      kind: 'camera' as const,
      // 1.5 m up, looking down −z (identity rotation).
      worldFromCamera: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 1.5, 0, 1],
      intrinsics: { fx: 50, fy: 50, cx: 32, cy: 24, width: 64, height: 48 },
      plane: { point: [0, 0, 0] as Vec3, normal: [0, 1, 0] as Vec3 },
    };
    const planes: RecordingPlane[] = [
      { id: 'wall', polygon: wall },
      {
        id: 'two-points',
        polygon: [
          [0, 0, 0],
          [1, 0, 0],
        ],
      },
    ];
    const raw = proposePairs({
      image,
      groundView,
      occludersWorld: planes.map((p) => ({ id: p.id, pointsWorld: p.polygon })),
    });
    expect(raw.status).toBe('invalid-input');
    expect(raw.reason).toContain('two-points');
    const kept = proposePairs({ image, groundView, occludersWorld: occludersFromPlanes(planes) });
    // A uniform image: nothing to find, but the input is taken.
    expect(kept.status, kept.reason).toBe('no-shadow-found');
  });
});
