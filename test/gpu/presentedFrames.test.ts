/**
 * PresentedFrames (what VideoFrameSource and camera mode upload by): on a video whose frames the
 * page makes one at a time, `takeNew()` is true once after each presented frame (and for the
 * first), and false on every animation frame in between — the same frame is never taken twice,
 * whatever the loop's rate (a live stream's currentTime moves with the clock, so it cannot tell).
 */
import { describe, expect, it } from 'vitest';
import type { PresentedFramesLog } from './pages/presentedFramesScenes.js';
import { gpuTestPage, runScenario } from './gpuTestTools.js';

const page = gpuTestPage();

describe('PresentedFrames', () => {
  it('takes each presented frame once, and nothing between frames', async () => {
    const log = await runScenario<PresentedFramesLog>(page(), 'presentedFrames');
    expect(log.exact).toBe(true);
    // Step 0: the first frame (there is one to show); then one frame, none, two (one new
    // frame to take: the newest), one.
    const expected = [
      [true, false, false, false],
      [true, false, false, false],
      [false, false, false, false],
      [true, false, false, false],
      [true, false, false, false],
    ];
    expect(log.steps.map((s) => s.taken)).toEqual(expected);
  }, 120_000);
});
