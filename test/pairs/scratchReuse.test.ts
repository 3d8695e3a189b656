/**
 * proposePairs reuses scratch buffers from call to call (src/pairs/scratchBuffers.ts): a call must
 * give the same result whatever ran before it. Images A, C (another size) and B (A's size, other
 * materials and shadow), then A again, in one module instance: each result equals, in every field,
 * that of a fresh module instance (an empty pool) given the image first. A and B each have a
 * near-black patch of their own, so the pixels that are no measurement differ between them too.
 */
import { describe, expect, it, vi } from 'vitest';
import { CONCRETE, ellipseDistance, RED_BRICK, renderScene } from './syntheticGround.js';

const scene = (width: number, height: number, cx: number, brickFrom: number, seed: number) =>
  renderScene(
    {
      width,
      height,
      materialAt: (x) => (x >= brickFrom ? RED_BRICK : CONCRETE),
      shadowDistancePx: ellipseDistance(cx, height / 2, width / 5, height / 5),
      penumbraPx: 4,
      exposure: 3.8,
      seed,
    },
    [CONCRETE, RED_BRICK],
  ).image;

/** Sets a rectangle of the image to black (no measurement: below the near-black level). */
function blackOut(image: ReturnType<typeof scene>, x0: number, y0: number, x1: number, y1: number) {
  for (let y = y0; y < y1; y++) image.data.fill(0, (y * image.width + x0) * 3, (y * image.width + x1) * 3);
  return image;
}

describe('proposePairs with reused scratch buffers', () => {
  it('gives each image the same result as a fresh module does, whatever was proposed before', async () => {
    const a = blackOut(scene(480, 320, 200, 10_000, 1), 20, 20, 80, 70);
    const b = blackOut(scene(480, 320, 300, 240, 2), 400, 140, 440, 180);
    const c = scene(300, 200, 150, 150, 3);
    // A fresh module instance per reference: its scratch pool starts empty.
    const fresh = async () => {
      vi.resetModules();
      return (await import('../../src/pairs/proposePairs.js')).proposePairs;
    };
    const wantA = (await fresh())({ image: a });
    const wantB = (await fresh())({ image: b });
    const reused = await fresh();
    const gotA = reused({ image: a });
    reused({ image: c });
    const gotB = reused({ image: b });
    const gotAAgain = reused({ image: a });
    expect(wantA.status).toBe('ok');
    expect(wantB.status).toBe('ok');
    expect(gotA).toEqual(wantA);
    expect(gotB).toEqual(wantB);
    expect(gotAAgain).toEqual(wantA);
  });
});
