/**
 * Whether a video element has a frame the page has not taken yet: `requestVideoFrameCallback`
 * says when the compositor presented one (a 30 fps camera under a 60 Hz loop gives 30 new frames
 * a second, so the other 30 animation frames upload nothing); where it is missing (older
 * browsers), a `currentTime` that moved — which for a live camera stream moves with the clock,
 * not per frame, so there it is only a fallback.
 *
 *   const frames = new PresentedFrames(video);
 *   // each animation frame:
 *   if (frames.takeNew()) upload(video);
 *   frames.dispose();
 */
type VideoWithFrameCallback = HTMLVideoElement & {
  requestVideoFrameCallback?(callback: () => void): number;
  cancelVideoFrameCallback?(handle: number): void;
};

export class PresentedFrames {
  private fresh = true;
  private lastTimeS = Number.NaN;
  private handle = -1;
  private readonly onPresented = (): void => {
    this.fresh = true;
    this.handle = (this.video as VideoWithFrameCallback).requestVideoFrameCallback!(this.onPresented);
  };

  constructor(readonly video: HTMLVideoElement) {
    const v = video as VideoWithFrameCallback;
    if (typeof v.requestVideoFrameCallback === 'function')
      this.handle = v.requestVideoFrameCallback(this.onPresented);
  }

  /** True when the browser says presented frames are known (requestVideoFrameCallback). */
  get exact(): boolean {
    return this.handle >= 0;
  }

  /**
   * True once per new frame (and for the first one), when the video has a frame to show
   * (HAVE_CURRENT_DATA, a size); false otherwise. Taking it marks it taken.
   */
  takeNew(): boolean {
    const video = this.video;
    if (video.readyState < 2 || video.videoWidth === 0 || video.videoHeight === 0) return false;
    if (this.handle >= 0) {
      if (!this.fresh) return false;
    } else if (video.currentTime === this.lastTimeS) return false;
    this.fresh = false;
    this.lastTimeS = video.currentTime;
    return true;
  }

  dispose(): void {
    if (this.handle >= 0) (this.video as VideoWithFrameCallback).cancelVideoFrameCallback?.(this.handle);
    this.handle = -1;
  }
}
