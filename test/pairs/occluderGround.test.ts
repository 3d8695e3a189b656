/**
 * Known surfaces that are not the ground (proposePairs' `occludersWorld`, groundMask.ts): a pixel
 * whose ray meets one of them before the ground plane sees that surface, and is not proposed.
 *
 * The scene: the synthetic ground (syntheticGround.ts) seen by a camera 1.5 m up looking straight
 * down (test/recording/exampleManifest.ts's pose), f = 300 px, principal point (240, 160), so the
 * ray through pixel (u, v) meets a horizontal plane at height h at
 * ((1.5 − h)·(u − cx)/f, h, (1.5 − h)·(v − cy)/f). A table top 1 m below the camera (h = 0.5 m)
 * spanning x ∈ [−0.6, −0.1333], z ∈ [−0.4, 0.4] is therefore seen, exactly, by the pixels with
 * u ∈ [60, 200] and v ∈ [40, 280] (analytic; no lumbra code behind it). A shadow lies on it (a
 * parasol's, say: a sun shadow on a surface that is not the ground), larger than the ground's own
 * shadow beside it, so without the planes the table's is the best pair.
 */
import { describe, expect, it } from 'vitest';
import { autoFramePairs } from '../../src/cli/recordingAutoPairs.js';
import { groundMask, prepareOccluders } from '../../src/pairs/groundMask.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import type { GroundView } from '../../src/pairs/proposal.js';
import { exampleManifest, LOOK_DOWN_FROM_1_5_M } from '../recording/exampleManifest.js';
import { CONCRETE, ellipseDistance, renderScene } from './syntheticGround.js';

const W = 480;
const H = 320;
const F = 300;
const view: Extract<GroundView, { kind: 'camera' }> = {
  kind: 'camera',
  worldFromCamera: LOOK_DOWN_FROM_1_5_M,
  intrinsics: { fx: F, fy: F, cx: W / 2, cy: H / 2, width: W, height: H },
  plane: { point: [0, 0, 0], normal: [0, 1, 0] },
};
const TOP_H = 0.5;
const X0 = (60 - 240) / F;
const X1 = (200 - 240) / F;
const Z0 = (40 - 160) / F;
const Z1 = (280 - 160) / F;
const tableTop = {
  id: 'table-top',
  pointsWorld: [
    [X0, TOP_H, Z0],
    [X1, TOP_H, Z0],
    [X1, TOP_H, Z1],
    [X0, TOP_H, Z1],
  ] as [number, number, number][],
};
/** Full-resolution pixel (x, y) is on the table top (its centre's ray meets it). */
const onTable = (x: number, y: number) => x + 0.5 >= 60 && x + 0.5 <= 200 && y + 0.5 >= 40 && y + 0.5 <= 280;

const table = ellipseDistance(130, 160, 50, 95);
const ground = ellipseDistance(360, 160, 40, 60);
const scene = renderScene(
  {
    width: W,
    height: H,
    materialAt: () => CONCRETE,
    shadowDistancePx: (x, y) => Math.min(table(x, y), ground(x, y)),
    penumbraPx: 3,
    exposure: 3.8,
    seed: 21,
  },
  [CONCRETE],
);
const sun: [number, number, number] = [0.3, 0.8, 0.2];

/** Share of a region's analysis pixels whose block centre lies on the table top. */
function shareOnTable(indices: Uint32Array, width: number, blockPx: number): number {
  let on = 0;
  for (const a of indices) {
    const ax = a % width;
    const ay = (a - ax) / width;
    if (onTable((ax + 0.5) * blockPx - 0.5, (ay + 0.5) * blockPx - 0.5)) on++;
  }
  return on / indices.length;
}

describe('proposePairs: known surfaces are not the ground', () => {
  it('groundMask drops exactly the pixels whose ray meets the table top before the ground', () => {
    const prepared = prepareOccluders([tableTop]);
    if (typeof prepared === 'string') throw new Error(prepared);
    const mask = groundMask(view, W, H, 1, W, H, prepared)!;
    let wrong = 0;
    for (let y = 0; y < H; y++)
      for (let x = 0; x < W; x++) if (mask[y * W + x] !== (onTable(x, y) ? 0 : 1)) wrong++;
    expect(wrong).toBe(0);
    // The same polygon lowered into the ground plane, or 3 cm above it (a floor that AR places a
    // little off: it is the ground), or lifted above the camera, hides nothing.
    for (const h of [0, 0.03, 2]) {
      const flat = prepareOccluders(
        [{ pointsWorld: tableTop.pointsWorld.map(([x, , z]) => [x, h, z] as [number, number, number]) }],
        view.plane,
      );
      if (typeof flat === 'string') throw new Error(flat);
      expect(groundMask(view, W, H, 1, W, H, flat)!.every((v) => v === 1)).toBe(true);
    }
  });

  it('without the table the best pair lies on it; with it, every pair lies on the ground', () => {
    const without = proposePairs({ image: scene.image, sunDirectionWorld: sun, groundView: view });
    expect(without.status).toBe('ok');
    const { width, blockPx } = without.analysis;
    expect(shareOnTable(without.proposals[0]!.shadow.analysisPixelIndices, width, blockPx)).toBeGreaterThan(
      0.9,
    );

    const withTable = proposePairs({
      image: scene.image,
      sunDirectionWorld: sun,
      groundView: view,
      occludersWorld: [tableTop],
    });
    expect(withTable.status).toBe('ok');
    for (const p of withTable.proposals) {
      expect(shareOnTable(p.shadow.analysisPixelIndices, width, blockPx)).toBe(0);
      expect(shareOnTable(p.lit.analysisPixelIndices, width, blockPx)).toBe(0);
    }
    // The shadow mask leaves the table top out too.
    let masked = 0;
    for (let a = 0; a < withTable.shadowMask.length; a++) {
      const ax = a % width;
      const ay = (a - ax) / width;
      if (withTable.shadowMask[a] && onTable((ax + 0.5) * blockPx - 0.5, (ay + 0.5) * blockPx - 0.5))
        masked++;
    }
    expect(masked).toBe(0);
  });

  it('malformed occluders, or occluders with a homography view, give invalid-input', () => {
    const bad = [
      [
        {
          pointsWorld: [
            [0, 0, 0],
            [1, 0, 0],
          ],
        },
      ],
      [
        {
          pointsWorld: [
            [0, 0, 0],
            [1, Number.NaN, 0],
            [1, 1, 0],
          ],
        },
      ],
    ] as never[];
    for (const occludersWorld of bad) {
      const r = proposePairs({
        image: scene.image,
        sunDirectionWorld: sun,
        groundView: view,
        occludersWorld,
      });
      expect(r.status).toBe('invalid-input');
      expect(r.reason).toMatch(/occluder/);
    }
    const homography = proposePairs({
      image: scene.image,
      groundView: { kind: 'homography', pixelFromGround: [F, 240, 0, 0, 160, F, 0, 1, 0] },
      occludersWorld: [tableTop],
    });
    expect(homography.status).toBe('invalid-input');
    expect(homography.reason).toMatch(/camera ground view/);
  });

  it("estimate --recording --auto passes a version 3 recording's planes: no pair on the table", () => {
    const m = exampleManifest();
    m.frames = [m.frames[0]!];
    m.frames[0]!.camera.intrinsics = { ...view.intrinsics };
    const plain = autoFramePairs(scene.image, m, m.frames[0]!, sun);
    const { width, blockPx } = plain.result.analysis;
    expect(
      shareOnTable(plain.result.proposals[0]!.shadow.analysisPixelIndices, width, blockPx),
    ).toBeGreaterThan(0.9);
    m.version = 3;
    m.planes = [
      { id: 'table-top', orientation: 'horizontal', source: 'test', polygon: tableTop.pointsWorld },
    ];
    const withPlanes = autoFramePairs(scene.image, m, m.frames[0]!, sun);
    expect(withPlanes.result.status).toBe('ok');
    for (const p of withPlanes.result.proposals) {
      expect(shareOnTable(p.shadow.analysisPixelIndices, width, blockPx)).toBe(0);
      expect(shareOnTable(p.lit.analysisPixelIndices, width, blockPx)).toBe(0);
    }
  });
});
