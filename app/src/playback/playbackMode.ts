/**
 * Playback of a recording, frame-accurate: each shown frame is drawn with its own pose and
 * intrinsics, measured with the recording's patches (world shapes, projected per frame) and its
 * own sun direction. The object is placed where the recording's `app.virtual_object_world` says
 * (the bundled sample names a free sunlit spot), else where the first frame's centre meets the
 * ground; a tap moves it.
 *
 * Auto (app/src/auto): proposals on the frame shown become world patches on the recording's ground
 * plane (cast through that frame's camera), measured like the recording's own in every frame after;
 * with `patches=none` in the URL the recording's own are left out, so only automatic pairs count.
 *
 * The recording's planes (version 3) light the ground around the object: the catcher takes
 * their light at its foot (AugmentedView.setPlanes); without planes it is the plain catcher.
 *
 * Image patches (format version 2, camera mode's recordings) are tracked by the sampler as they
 * were live, from their outlines on the first frame; whenever playback jumps back (the loop, a
 * seek) their templates are taken again.
 */
import {
  frameSunDirectionWorld,
  frameTimeMs,
  recordingIsDirectLightOnly,
  type RecordingFrame,
  type RecordingManifest,
  type Vec3,
} from '../../../src/index.js';
import type { SamplerCamera, SamplerFrame, SamplerPatch } from '../../../src/gpu/index.js';
import type { AppContext, AppMode } from '../appMode.js';
import type { AutoFrame, AutoHost, AutoProposal } from '../auto/autoPairs.js';
import { autoWorldPatches } from '../auto/autoPatches.js';
import type { DecodedFrame } from './frameDecoder.js';
import { FramePrefetcher } from './framePrefetcher.js';
import { showMessage } from '../view/messageBox.js';
import { PlaybackClock, type PlaybackPace } from './playbackClock.js';
import type { RecordingSource } from './recordingSource.js';
import { markStartup, startupMarked } from '../startupMarks.js';

/** `app.virtual_object_world` as three numbers, or null (it is a free-form string of ≤ 1024 chars). */
export function objectPointOf(manifest: RecordingManifest): Vec3 | null {
  const text = manifest.app?.['virtual_object_world'];
  if (typeof text !== 'string') return null;
  const numbers = text
    .replace(/[[\]\s]/g, '')
    .split(',')
    .map(Number);
  return numbers.length === 3 && numbers.every(Number.isFinite)
    ? [numbers[0]!, numbers[1]!, numbers[2]!]
    : null;
}

export class PlaybackMode implements AppMode {
  readonly kind = 'playback' as const;
  readonly clock: PlaybackClock;
  private readonly prefetcher: FramePrefetcher;
  private readonly manifest: RecordingManifest;
  private readonly camera: SamplerCamera;
  /** The shown frame's sun (the rig's), and the measured frame's (the pipeline's, asked later). */
  private readonly sun: Vec3 = [0, 1, 0];
  private readonly measuredSun: Vec3 = [0, 1, 0];
  private readonly frameTimesUtcMs: Float64Array;
  private readonly point: Vec3 = [0, 0, 0];
  private reportedError = -1;
  private readonly samplerPatches: SamplerPatch[];
  private readonly hasImagePatches: boolean;
  /** The recording's patches (none with `recordingPatches: false`) and the accepted automatic ones. */
  private ownPatches: SamplerPatch[];
  private autoPatches: SamplerPatch[] = [];
  /** The frame on screen, for Auto: a video frame's bitmap or a decoded image's pixels. */
  private shownBitmap: ImageBitmap | null = null;
  private shownPixels: DecodedFrame | null = null;
  private wasPlaying = false;
  readonly auto: AutoHost = {
    autoFrame: () => this.autoFrame(),
    setAutoPairs: (pairs) => this.setAutoPairs(pairs),
    setOffering: (offering) => {
      // Outlines on a moving picture go stale: hold the frame while the person looks at them.
      if (offering) this.wasPlaying = this.clock.playing;
      this.clock.playing = offering ? false : this.wasPlaying;
    },
  };

  constructor(
    private readonly app: AppContext,
    readonly source: RecordingSource,
    pace: PlaybackPace,
    options: { recordingPatches?: boolean } = {},
  ) {
    const manifest = (this.manifest = source.manifest);
    this.clock = new PlaybackClock(manifest, pace);
    this.prefetcher = new FramePrefetcher(source);
    // The first frames start decoding now, not at the first animation frame.
    this.prefetcher.get(0);
    this.frameTimesUtcMs = Float64Array.from(manifest.frames, frameTimeMs);
    const first = manifest.frames[0]!;
    this.camera = { worldFromCamera: first.camera.world_from_camera, intrinsics: first.camera.intrinsics };
    const { width: frameWidth, height: frameHeight } = first.camera.intrinsics;
    const sky = (v: number | undefined): { skyVisibility?: number } =>
      v === undefined ? {} : { skyVisibility: v };
    this.samplerPatches = [
      ...manifest.patches.map((p) => ({
        id: p.id,
        label: p.label,
        pair: p.pair,
        shape: p.shape,
        ...sky(p.sky_visibility),
      })),
      ...(manifest.image_patches ?? []).map((p) => ({
        id: p.id,
        label: p.label,
        pair: p.pair,
        regionPx: p.outline_px.flat(),
        imageWidth: frameWidth,
        imageHeight: frameHeight,
        ...sky(p.sky_visibility),
      })),
    ];
    const own = options.recordingPatches ?? true;
    this.ownPatches = own ? this.samplerPatches : [];
    this.hasImagePatches = own && (manifest.image_patches?.length ?? 0) > 0;
    app.pipeline.setPatches(this.ownPatches);
    const { view } = app;
    view.setGroundPlane(manifest.ground_plane);
    // A version 3 recording's planes (walls, boxes, a bank): their light on the catcher, unless
    // the recording says its frames hold direct light only (the bundled sample's renders): that
    // light is not in their real shadows, so the virtual one would be lighter than those.
    view.setPlanes(recordingIsDirectLightOnly(manifest) ? null : (manifest.planes ?? null));
    view.setPatchOutlines(own ? manifest.patches : []);
    view.camera.setIntrinsics(first.camera.intrinsics).setWorldFromCamera(first.camera.world_from_camera);
    app.fitCanvas(first.camera.intrinsics.width, first.camera.intrinsics.height);
    const { width, height } = first.camera.intrinsics;
    const at =
      objectPointOf(manifest) ??
      view.groundPointAtPixel(0.5 * width, 0.6 * height, width, height, this.point);
    if (at) view.placeObject(at);
    app.hud.setHint('Playing a recording: tap the ground to move the object.');
  }

  frame(nowMs: number): SamplerFrame | null {
    const { pipeline } = this.app;
    // Every frame measured (automation): the next one waits while the pipeline paces itself.
    if (this.clock.pace === 'every-frame' && pipeline.pairCount > 0 && !pipeline.wantsFrame) return null;
    const wanted = this.clock.wantedFrame(nowMs);
    if (wanted === this.clock.shownFrame) return null;
    const state = this.prefetcher.get(wanted);
    if (!startupMarked('first-frame-shown')) markStartup('first-frame-asked');
    if (!state.ready) {
      if (state.error !== null) {
        // One unreadable frame does not stop the others: say so once, and move on.
        if (this.reportedError !== wanted) showMessage(`${this.source.name}: ${state.error}`);
        this.reportedError = wanted;
        this.clock.markShown(wanted);
      }
      return null;
    }
    const frame = this.manifest.frames[wanted]!;
    const { view } = this.app;
    const { intrinsics } = frame.camera;
    view.camera.setIntrinsics(intrinsics).setWorldFromCamera(frame.camera.world_from_camera);
    this.camera.worldFromCamera = frame.camera.world_from_camera;
    this.camera.intrinsics = intrinsics;
    frameSunDirectionWorld(this.manifest, frame, this.sun);
    view.rig.setSunDirectionWorld(this.sun[0], this.sun[1], this.sun[2]);
    // A jump back: tracked image patches start again from their outlines (setPatches retakes them).
    if (this.hasImagePatches && wanted < this.clock.shownFrame)
      pipeline.setPatches([...this.ownPatches, ...this.autoPatches]);
    this.shownBitmap = state.bitmap;
    this.shownPixels = state.pixels;
    const measured = state.pixels
      ? this.app.uploadPixels(state.pixels.pixels, intrinsics.width, intrinsics.height)
      : this.app.uploadFrame(state.bitmap!, intrinsics.width, intrinsics.height);
    measured.camera = this.camera;
    measured.timeUtcMs = this.frameTimesUtcMs[wanted]!;
    measured.tag = wanted;
    this.clock.markShown(wanted);
    this.app.api.frame = wanted;
    markStartup('first-frame-shown');
    return measured;
  }

  sunDirectionWorld(_timeUtcMs: number, tag: number): Readonly<Vec3> {
    const frame = this.manifest.frames[tag];
    return frame ? frameSunDirectionWorld(this.manifest, frame, this.measuredSun) : this.sun;
  }

  private autoFrame(): AutoFrame | null {
    const frame = this.manifest.frames[this.clock.shownFrame];
    const shown = this.shownPixels;
    // Auto asks rarely (on a press, at most every 3 s): an ImageData view of the pixels, no copy.
    const source =
      this.shownBitmap ??
      (shown
        ? new ImageData(new Uint8ClampedArray(shown.pixels.buffer as ArrayBuffer), shown.width, shown.height)
        : null);
    if (!source || !frame) return null;
    const { world_from_camera: worldFromCamera, intrinsics } = frame.camera;
    return {
      source,
      width: intrinsics.width,
      height: intrinsics.height,
      sunDirectionWorld: [this.sun[0], this.sun[1], this.sun[2]],
      groundView: { kind: 'camera', worldFromCamera, intrinsics, plane: this.manifest.ground_plane },
      // A version 3 recording's planes (walls, boxes, a bank): what they cover is not ground.
      planesWorld: this.manifest.planes ?? null,
    };
  }

  /** Accepted proposals: world quads cast through the camera of the frame they were made on. */
  private setAutoPairs(pairs: readonly AutoProposal[]): void {
    const frame = this.manifest.frames[Math.max(0, this.clock.shownFrame)]!;
    const world = autoWorldPatches(
      pairs,
      frame.camera.world_from_camera,
      frame.camera.intrinsics,
      this.manifest.ground_plane,
      this.manifest.planes,
    );
    this.autoPatches = world;
    this.app.pipeline.setPatches([...this.ownPatches, ...world]);
    this.app.view.setPatchOutlines([...(this.ownPatches.length > 0 ? this.manifest.patches : []), ...world]);
  }

  frameTimeS(tag: number): number {
    return this.clock.offsetSeconds(tag);
  }

  truthFrame(tag: number): RecordingFrame | null {
    return this.manifest.frames[tag] ?? null;
  }

  frameLabel(): string {
    const shown = this.clock.shownFrame;
    return `frame ${shown + 1}/${this.clock.frameCount} · ${this.clock.offsetSeconds(Math.max(0, shown)).toFixed(2)} s`;
  }

  tap(u: number, v: number): void {
    const { width, height } = this.camera.intrinsics;
    const hit = this.app.view.groundPointAtPixel(u * width, v * height, width, height, this.point);
    if (hit) this.app.view.placeObject(hit);
  }

  play(): void {
    this.clock.playing = true;
  }

  pause(): void {
    this.clock.playing = false;
  }

  seek(index: number): void {
    this.clock.seek(index);
    this.app.pipeline.filter.reset();
  }

  dispose(): void {
    this.prefetcher.dispose();
  }
}
