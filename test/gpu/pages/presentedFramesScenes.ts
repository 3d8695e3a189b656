/**
 * PresentedFrames on a video whose frames the page makes one at a time (a canvas captured with
 * captureStream(0): a frame only when `requestFrame()` is called), for
 * test/gpu/presentedFrames.test.ts. Waits are for conditions: a presented frame, animation frames.
 */
import { PresentedFrames } from '../../../src/gpu/presentedFrames.js';
import { nextFrame } from './gpuPageTools.js';

export interface PresentedFramesLog {
  /** Per step: new frames requested before it, and takeNew() on each of its animation frames. */
  steps: { requested: number; taken: boolean[] }[];
  exact: boolean;
}

async function presentedFrames(): Promise<PresentedFramesLog> {
  const canvas = document.createElement('canvas');
  canvas.width = 64;
  canvas.height = 48;
  const context = canvas.getContext('2d')!;
  const stream = canvas.captureStream(0);
  const track = stream.getVideoTracks()[0] as MediaStreamTrack & { requestFrame(): void };
  const video = document.createElement('video');
  video.muted = true;
  video.srcObject = stream;
  const presentedOnce = (): Promise<void> =>
    new Promise((resolve) => video.requestVideoFrameCallback(() => resolve()));
  let shade = 0;
  const newFrame = async (): Promise<void> => {
    const presented = presentedOnce();
    context.fillStyle = `rgb(${(shade += 40) % 256}, 80, 120)`;
    context.fillRect(0, 0, 64, 48);
    track.requestFrame();
    await presented;
  };
  const playing = video.play();
  await newFrame();
  await playing;
  const frames = new PresentedFrames(video);
  const log: PresentedFramesLog = { steps: [], exact: frames.exact };
  try {
    for (const requested of [0, 1, 0, 2, 1]) {
      for (let i = 0; i < requested; i++) await newFrame();
      const taken: boolean[] = [];
      for (let i = 0; i < 4; i++) {
        taken.push(frames.takeNew());
        await nextFrame();
      }
      log.steps.push({ requested, taken });
    }
  } finally {
    frames.dispose();
    video.pause();
    track.stop();
  }
  return log;
}

export const PRESENTED_FRAMES_SCENARIOS = { presentedFrames };
