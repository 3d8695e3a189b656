/**
 * Camera mode, for browsers without WebXR AR (iOS Safari, desktops): the camera through
 * getUserMedia, patches tapped on the image and followed by lumbra/gpu's template tracking, the
 * sun from the place (geolocation or the URL) and the time (input/liveSun.ts), the heading from
 * the compass plus the magnetic declination or from a shadow (input/heading.ts, as in XR mode).
 *
 * There is no tracked pose here: the view assumes the phone 1.4 m above level ground, pitched
 * down by the device orientation's tilt (45° without one), with a nominal 65° horizontal field
 * of view. The estimate does not need the pose (level patches: n·ŝ is the sun's elevation alone);
 * only where the object stands and where its shadow falls does.
 *
 * Taps (input/tapSequence.ts, as in XR mode): the first two are a sunlit and a shadowed patch of
 * the same material; the third places the object; the next two add a pair; later ones move the
 * object; a heading calibration takes the next two.
 *
 * Auto (app/src/auto): proposals on the current camera frame become image patches (the rectangle
 * measured in each region), tracked like tapped ones and measured beside them.
 *
 * Recording (sessionRecorder.ts): each new camera frame with the pose assumed here (turned by the
 * compass since the start: assumedCameraPose.ts), the assumed intrinsics, the time, the compass
 * reading and GPS fixes (when the person allowed location), the tapped patches as image patches
 * and, per frame, where the tracker found them.
 */
import type { CameraIntrinsics, RecordingFrame, RecordingGps, Vec3 } from '../../../src/index.js';
import type { EstimateEvent, ImageSamplerPatch, SamplerFrame } from '../../../src/gpu/index.js';
import { PresentedFrames } from '../../../src/gpu/index.js';
import type { AppContext, AppMode } from '../appMode.js';
import type { AutoHost } from '../auto/autoPairs.js';
import { autoImagePatches } from '../auto/autoPatches.js';
import { assumedWorldFromCamera } from './assumedCameraPose.js';
import { Heading, type HeadingState } from '../input/heading.js';
import { LiveSun } from '../input/liveSun.js';
import {
  fixedTimeFromParams,
  gpsOf,
  placeFromParams,
  utcClock,
  type LivePlace,
} from '../input/placeAndTime.js';
import { TapSequence, type TapHints } from '../input/tapSequence.js';
import {
  tapsBlocker,
  type RecordableMode,
  type RecorderPatch,
  type RecordingMetadata,
  type SessionRecorder,
} from '../record/sessionRecorder.js';

export const CAMERA_HEIGHT_M = 1.4;
export const NOMINAL_HORIZONTAL_FOV_DEG = 65;
export const DEFAULT_PITCH_DOWN_DEG = 45;
/** A tapped patch's radius, as a share of the frame's width (at least 5 px). */
export const TAP_RADIUS_SHARE = 0.035;
const DEG = Math.PI / 180;

/** The tap sequence's hints, worded for tapping the picture. */
export const CAMERA_TAP_HINTS: TapHints = Object.freeze({
  lit: 'Tap a sunlit patch of ground, then a shadowed patch of the same ground.',
  shadow: 'Now tap a shadowed patch of the same ground.',
  object: 'Tap the ground to place the object.',
  'move-object': 'Tap to move the object.',
  foot: 'Heading: tap the foot of an upright object standing in the sun.',
  tip: 'Now tap the tip of its shadow.',
});

function discRegion(cx: number, cy: number, r: number, n = 16): number[] {
  const out: number[] = [];
  for (let k = 0; k < n; k++)
    out.push(cx + r * Math.cos((2 * Math.PI * k) / n), cy + r * Math.sin((2 * Math.PI * k) / n));
  return out;
}

export class CameraMode implements AppMode, RecordableMode {
  readonly kind = 'camera' as const;
  private readonly intrinsics: CameraIntrinsics;
  private readonly worldFromCamera = new Array<number>(16).fill(0);
  private readonly point: Vec3 = [0, 0, 0];
  /** New camera frames (requestVideoFrameCallback; currentTime where it is missing). */
  private readonly presented: PresentedFrames;
  private frameNumber = 0;
  private readonly startMs = performance.now();
  private pitchDownDeg = DEFAULT_PITCH_DOWN_DEG;
  private readonly sequence = new TapSequence(CAMERA_TAP_HINTS);
  /** The lit tap of the pair being tapped, pixels. */
  private readonly pendingLitPx: [number, number] = [0, 0];
  private patches: ImageSamplerPatch[] = [];
  /** Accepted automatic pairs, measured beside the tapped ones. */
  private autoPatches: ImageSamplerPatch[] = [];
  readonly auto: AutoHost = {
    autoFrame: () => {
      const { width, height } = this.intrinsics;
      if (this.video.readyState < 2 || this.video.videoWidth !== width || this.video.videoHeight !== height)
        return null;
      const sun = this.sun.directionWorld;
      return {
        source: this.video,
        width,
        height,
        sunDirectionWorld: [sun[0], sun[1], sun[2]],
        // The assumed pose (1.4 m up, the device's tilt): all this mode knows of the ground's view.
        groundView: {
          kind: 'camera',
          worldFromCamera: [...this.worldFromCamera],
          intrinsics: this.intrinsics,
          plane: { point: [0, 0, 0], normal: [0, 1, 0] },
        },
      };
    },
    setAutoPairs: (pairs) => {
      this.autoPatches = autoImagePatches(pairs, this.intrinsics.width, this.intrinsics.height);
      this.app.pipeline.setPatches([...this.patches, ...this.autoPatches]);
      this.recorder?.setPatches(this.recorderPatches());
    },
  };
  private readonly nowUtcMs: () => number;
  private readonly sun: LiveSun;
  /** ψ and where it came from (no page API publishes it in this mode). */
  private readonly headingState: HeadingState = {
    worldYawDeg: 0,
    headingSource: 'none',
    headingReason: 'no heading yet: the camera is assumed to face true north',
  };
  private readonly heading: Heading;
  private gps: RecordingGps | undefined;
  private recorder: SessionRecorder | null = null;
  private recordStartMs = 0;
  private recordHeadingDeg: number | null = null;
  private watchId: number | null = null;
  private readonly recordPose: number[] = new Array<number>(16).fill(0);
  private readonly onOrientation = (event: DeviceOrientationEvent): void => {
    // beta 90°: the phone upright, the camera level; beta 45°: looking 45° down.
    if (event.beta !== null && Number.isFinite(event.beta))
      this.pitchDownDeg = Math.min(89, Math.max(0, 90 - event.beta));
  };

  private constructor(
    private readonly app: AppContext,
    private readonly video: HTMLVideoElement,
    private readonly stream: MediaStream,
    private readonly location: LivePlace,
    private readonly fixedTimeMs: number | null,
  ) {
    this.gps = location.gps ?? undefined;
    this.presented = new PresentedFrames(video);
    this.nowUtcMs = utcClock(fixedTimeMs);
    const width = video.videoWidth;
    const height = video.videoHeight;
    const fx = width / 2 / Math.tan((NOMINAL_HORIZONTAL_FOV_DEG / 2) * DEG);
    this.intrinsics = { fx, fy: fx, cx: width / 2, cy: height / 2, width, height };
    app.pipeline.setPatches([]);
    app.view.setPatchOutlines([]);
    app.view.setGroundPlane({ point: [0, 0, 0], normal: [0, 1, 0] });
    app.view.camera.setIntrinsics(this.intrinsics);
    this.sun = new LiveSun(location, this.nowUtcMs);
    // Camera at (0, h, 0), yaw 0, looking along −z: the compass turns the world, not the camera.
    this.heading = new Heading(this.headingState, this.sun, location, this.nowUtcMs(), 'follow', () =>
      this.sun.invalidate(),
    );
    this.updatePose();
    app.fitCanvas(width, height);
    app.view.placeObject([0, 0, -CAMERA_HEIGHT_M]);
    app.hud.setHint(this.sequence.hint);
    window.addEventListener('deviceorientation', this.onOrientation);
  }

  /** Opens the camera (asks for permission) and the place. */
  static async open(app: AppContext, params: URLSearchParams): Promise<CameraMode> {
    if (!navigator.mediaDevices?.getUserMedia)
      throw new Error('this browser gives no camera access (getUserMedia); it needs https or localhost');
    const stream = await navigator.mediaDevices.getUserMedia({
      audio: false,
      video: { facingMode: { ideal: 'environment' }, width: { ideal: 1280 }, height: { ideal: 720 } },
    });
    const video = document.createElement('video');
    video.muted = true;
    video.playsInline = true;
    video.hidden = true;
    video.srcObject = stream;
    document.body.append(video);
    await video.play();
    while (video.videoWidth === 0) await new Promise((r) => setTimeout(r, 20));
    return new CameraMode(app, video, stream, await placeFromParams(params), fixedTimeFromParams(params));
  }

  private updatePose(): void {
    const pose = assumedWorldFromCamera(this.pitchDownDeg, 0, CAMERA_HEIGHT_M, this.worldFromCamera);
    this.app.view.camera.setWorldFromCamera(pose);
    this.heading.readView(pose);
  }

  frame(nowMs: number): SamplerFrame | null {
    const video = this.video;
    if (this.sun.update(nowMs, this.headingState.worldYawDeg)) {
      const d = this.sun.directionWorld;
      this.app.view.rig.setSunDirectionWorld(d[0], d[1], d[2]);
    }
    this.updatePose();
    // A new camera frame only (requestVideoFrameCallback): a live stream's currentTime moves with
    // the clock, so checking it re-uploaded the same frame on every animation frame in between.
    if (!this.presented.takeNew()) return null;
    const { width, height } = this.intrinsics;
    if (video.videoWidth !== width || video.videoHeight !== height) return null; // rotated: patches no longer fit
    // One upload for the picture and the measurement (the pipeline samples it once a pair is tapped).
    const measured = this.app.uploadFrame(video, width, height);
    measured.camera = null;
    measured.timeUtcMs = this.nowUtcMs();
    measured.tag = this.frameNumber;
    if (this.recorder) this.recordFrame(nowMs);
    this.app.api.frame = this.frameNumber++;
    return measured;
  }

  sunDirectionWorld(): Readonly<Vec3> {
    return this.sun.directionWorld;
  }

  private recordFrame(nowMs: number): void {
    // One world yaw for the whole recording: a heading that moved by Δ since the start turns the camera by −Δ.
    const trueHeading = this.heading.trueHeadingDeg;
    const turnDeg =
      trueHeading === null || this.recordHeadingDeg === null ? 0 : this.recordHeadingDeg - trueHeading;
    assumedWorldFromCamera(this.pitchDownDeg, turnDeg, CAMERA_HEIGHT_M, this.recordPose);
    const compass = this.heading.compass;
    const info = {
      tag: this.frameNumber,
      ...(this.gps && { gps: this.gps }),
      ...(compass && { compass }),
    };
    this.recorder!.addFrame(
      this.video,
      (nowMs - this.recordStartMs) / 1000,
      this.recordPose,
      this.intrinsics,
      info,
    );
  }

  recordingBlocker(): string {
    return tapsBlocker(this.sequence.calibrating, this.patches.length + this.autoPatches.length);
  }

  recordingMetadata(): RecordingMetadata {
    this.recordStartMs = performance.now(); // frame times count from here; startUtcMs is the same instant
    // After a calibration the compass no longer turns the view, nor the recorded camera.
    const calibrated = this.heading.calibrated;
    this.recordHeadingDeg = calibrated ? null : this.heading.trueHeadingDeg;
    const turned = this.recordHeadingDeg !== null;
    const fixed = this.fixedTimeMs !== null;
    const fixAltitude = this.location.gps?.altitude_m;
    return {
      startUtcMs: this.nowUtcMs(),
      location: {
        latitude_deg: this.location.latitudeDeg,
        longitude_deg: this.location.longitudeDeg,
        elevation_m: fixAltitude !== undefined ? Math.min(20000, Math.max(-1000, fixAltitude)) : 0,
      },
      worldYawDeg: this.headingState.worldYawDeg,
      description:
        'lumbra app, camera mode: image patches tapped on the camera picture, pose and intrinsics assumed (no tracking).',
      app: {
        version: this.app.api.version,
        mode: 'camera',
        location_source: this.location.source,
        elevation_source: fixAltitude !== undefined ? 'geolocation altitude' : 'none (0 m assumed)',
        time_source: fixed ? "the page URL's time= (frames count on from it)" : 'the device clock',
        heading_source: calibrated
          ? "the shadow-tip calibration (an upright object's foot and its shadow's tip)"
          : turned
            ? 'compass plus the WMM declination'
            : 'none: the camera is assumed to face true north',
        magnetic_declination_deg: Number(this.heading.declinationDeg.toFixed(3)),
        pose: `assumed, not tracked: ${CAMERA_HEIGHT_M} m above level ground, pitched down by the device tilt (${DEFAULT_PITCH_DOWN_DEG}° without one)${turned ? ', turned by the compass since the start' : ''}`,
        intrinsics: `assumed pinhole, centred, ${NOMINAL_HORIZONTAL_FOV_DEG}° horizontal field of view`,
      },
    };
  }

  attachRecorder(recorder: SessionRecorder | null): void {
    this.app.pipeline.removeEventListener('estimate', this.onEstimate);
    if (this.watchId !== null) navigator.geolocation.clearWatch(this.watchId);
    this.watchId = null;
    this.recorder = recorder;
    if (!recorder) return;
    recorder.setPatches(this.recorderPatches());
    this.app.pipeline.addEventListener('estimate', this.onEstimate);
    if (this.location.source === 'geolocation')
      this.watchId = navigator.geolocation.watchPosition(
        (p) => (this.gps = gpsOf(p)),
        () => undefined,
        { maximumAge: 5000 },
      );
  }

  /** After each estimate while recording: where the tracker found each patch in the frame measured. */
  private readonly onEstimate = (event: EstimateEvent): void => {
    if (!this.recorder) return;
    for (const patch of event.result.patches)
      this.recorder.setPatchOffset(
        event.tag,
        patch.id,
        patch.visibility === 'tracking-lost' ? null : patch.trackedOffsetPx,
      );
  };

  private recorderPatches(): RecorderPatch[] {
    return [...this.patches, ...this.autoPatches].map((p) => ({
      id: p.id,
      label: p.label,
      pair: p.pair,
      outlinePx: Array.from(
        { length: p.regionPx.length / 2 },
        (_, k) => [p.regionPx[2 * k]!, p.regionPx[2 * k + 1]!] as const,
      ),
    }));
  }

  frameTimeS(): number {
    return (performance.now() - this.startMs) / 1000;
  }

  truthFrame(): RecordingFrame | null {
    return null;
  }

  frameLabel(): string {
    return `camera ${this.intrinsics.width}×${this.intrinsics.height} · ${this.location.latitudeDeg.toFixed(2)}°, ${this.location.longitudeDeg.toFixed(2)}°`;
  }

  /**
   * The next two taps: the foot of an upright object and the tip of its shadow, on the ground
   * under the assumed pose (level ground 1.4 m below, the device's tilt): the yaw from them is as
   * good as that pose, and it replaces the compass's.
   */
  startHeadingCalibration(): void {
    // A recording keeps one world yaw: a calibration would turn the world under it.
    if (this.recorder) return this.app.hud.setHint('Stop the recording before calibrating the heading.');
    this.sequence.startCalibration();
    this.app.hud.setHint(this.sequence.hint);
  }

  tap(u: number, v: number): void {
    const { width, height } = this.intrinsics;
    const next = this.sequence.next;
    const onGround = next === 'lit' || next === 'shadow' ? null : this.groundPoint(u, v);
    if ((next === 'foot' || next === 'tip') && !onGround)
      return void this.app.hud.setHint('That is not on the ground: tap lower in the image.');
    const role = this.sequence.take();
    if (role === 'foot') this.heading.setFoot(onGround!);
    else if (role === 'tip') {
      const result = this.heading.setTip(onGround!);
      return void this.app.hud.setHint(
        result.status === 'ok'
          ? `Heading set from the shadow: ${result.reason}.`
          : `No heading: ${result.reason}.`,
      );
    } else if (role === 'object' || role === 'move-object') {
      if (onGround) this.app.view.placeObject(onGround);
    } else if (role === 'lit') {
      this.pendingLitPx[0] = u * width;
      this.pendingLitPx[1] = v * height;
    } else this.addPair(u * width, v * height);
    this.app.hud.setHint(this.sequence.hint);
  }

  private groundPoint(u: number, v: number): Vec3 | null {
    const { width, height } = this.intrinsics;
    return this.app.view.groundPointAtPixel(u * width, v * height, width, height, this.point);
  }

  /** The pending lit tap and this shadow tap become a pair of image patches (discs). */
  private addPair(shadowX: number, shadowY: number): void {
    const { width, height } = this.intrinsics;
    const r = Math.max(5, TAP_RADIUS_SHARE * width);
    const n = (this.patches.length >> 1) + 1;
    const disc = (x: number, y: number): number[] =>
      discRegion(Math.min(width - r, Math.max(r, x)), Math.min(height - r, Math.max(r, y)), r);
    const pair = { pair: `pair-${n}`, imageWidth: width, imageHeight: height };
    this.patches = [
      ...this.patches,
      { id: `lit-${n}`, label: 'lit', regionPx: disc(this.pendingLitPx[0], this.pendingLitPx[1]), ...pair },
      { id: `shadow-${n}`, label: 'shadow', regionPx: disc(shadowX, shadowY), ...pair },
    ];
    this.app.pipeline.setPatches([...this.patches, ...this.autoPatches]);
    this.recorder?.setPatches(this.recorderPatches());
  }

  play(): void {
    void this.video.play();
  }

  pause(): void {
    this.video.pause();
  }

  seek(): void {}

  dispose(): void {
    this.attachRecorder(null);
    this.heading.dispose();
    this.presented.dispose();
    window.removeEventListener('deviceorientation', this.onOrientation);
    for (const track of this.stream.getTracks()) track.stop();
    this.video.remove();
  }
}
