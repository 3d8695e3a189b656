/**
 * Decodes a recording's frames a few ahead of playback, so a frame is ready when its time comes,
 * and frees each decoded frame once playback has moved past it (decoded frames are large: a
 * 1920 × 1080 RGBA frame is 8 MB, so the whole recording is never held).
 *
 * Image frames (JPEG, PNG) are decoded in a worker (frameDecoder.ts) to RGBA8 typed arrays, which
 * the page uploads as they are: the fastest upload a decoded frame has (an ImageBitmap upload
 * took 3× the main-thread time of a typed array's, bench/sampling.bench.ts). Pixels are decoded
 * without colour-space conversion or premultiplication: they reach the sampler and the renderer as
 * the file's own sRGB codes. A video-file recording's frames come as ImageBitmaps from one
 * `<video>` seeked frame by frame (videoFrames.ts), made when the first frame is asked for.
 */
import { FrameDecoder, type DecodedFrame } from './frameDecoder.js';
import type { RecordingSource } from './recordingSource.js';
import { VideoFrames } from './videoFrames.js';
import { markStartup } from '../startupMarks.js';

interface Entry {
  index: number;
  bitmap: ImageBitmap | null;
  pixels: DecodedFrame | null;
  error: string | null;
  /** Set when the entry was evicted before its decode finished: the bitmap is closed on arrival. */
  dropped: boolean;
}

/** A ready frame is either a decoded image's pixels or a video frame's bitmap (the other null). */
export type FrameState =
  | { ready: true; bitmap: ImageBitmap | null; pixels: DecodedFrame | null }
  | { ready: false; error: string | null };

const PENDING: FrameState = Object.freeze({ ready: false, error: null });

export class FramePrefetcher {
  private readonly entries = new Map<number, Entry>();
  private readonly readyState: { ready: true; bitmap: ImageBitmap | null; pixels: DecodedFrame | null } = {
    ready: true,
    bitmap: null,
    pixels: null,
  };
  private video: Promise<VideoFrames> | null = null;
  private decoder: FrameDecoder | null = null;
  private disposed = false;

  constructor(
    private readonly source: RecordingSource,
    /** Frames decoded ahead of the one asked for. */
    private readonly aheadCount = 6,
  ) {}

  /**
   * The state of frame `index`, and starts decoding it and the next `aheadCount` (wrapping at the
   * end, for looped playback). Frames behind `index` are freed. The returned object is reused.
   */
  get(index: number): FrameState {
    const count = this.source.manifest.frames.length;
    for (const [key, entry] of this.entries) {
      const ahead = (key - index + count) % count;
      if (ahead > this.aheadCount) this.evict(key, entry);
    }
    for (let k = 0; k <= this.aheadCount && k < count; k++) {
      const i = (index + k) % count;
      if (!this.entries.has(i)) this.start(i);
    }
    const entry = this.entries.get(index)!;
    if (entry.bitmap || entry.pixels) {
      this.readyState.bitmap = entry.bitmap;
      this.readyState.pixels = entry.pixels;
      return this.readyState;
    }
    return entry.error === null ? PENDING : { ready: false, error: entry.error };
  }

  /** Frees every decoded frame (and the video). */
  dispose(): void {
    this.disposed = true;
    for (const [key, entry] of this.entries) this.evict(key, entry);
    this.decoder?.dispose();
    void this.video?.then(
      (v) => v.dispose(),
      () => undefined,
    );
  }

  private decode(index: number, entry: Entry): Promise<ImageBitmap | DecodedFrame> {
    const { manifest } = this.source;
    const timeS = manifest.frames[index]!.video_time_s;
    if (manifest.video === undefined || timeS === undefined) {
      const decoder = (this.decoder ??= new FrameDecoder());
      return this.source.frameBlob(index).then((blob) => decoder.decode(blob));
    }
    this.video ??= this.source.videoBlob().then((blob) => {
      const frames = new VideoFrames(blob, `${this.source.name}: video.file ${manifest.video!.file}`);
      if (this.disposed) frames.dispose();
      return frames;
    });
    return this.video.then((v) => v.frameAt(timeS, () => !entry.dropped));
  }

  private start(index: number): void {
    const entry: Entry = { index, bitmap: null, pixels: null, error: null, dropped: false };
    this.entries.set(index, entry);
    const { width, height } = this.source.manifest.frames[index]!.camera.intrinsics;
    this.decode(index, entry)
      .then((decoded) => {
        const bitmap = decoded instanceof ImageBitmap ? decoded : null;
        if (entry.dropped) return bitmap?.close();
        if (decoded.width !== width || decoded.height !== height) {
          bitmap?.close();
          entry.error = `frames[${index}]: the image is ${decoded.width}×${decoded.height} pixels, the intrinsics say ${width}×${height}`;
          return;
        }
        if (bitmap) entry.bitmap = bitmap;
        else entry.pixels = decoded as DecodedFrame;
        markStartup('first-frame-decoded');
      })
      .catch((error: unknown) => {
        entry.error = `frames[${index}]: ${error instanceof Error ? error.message : String(error)}`;
      });
  }

  private evict(key: number, entry: Entry): void {
    entry.dropped = true;
    entry.bitmap?.close();
    entry.bitmap = null;
    entry.pixels = null;
    this.entries.delete(key);
  }
}
