/**
 * Recording an AR session (sessionRecorder.ts): per camera frame, at the recorder's rate cap, the
 * camera image read back inside the XR frame (xrCameraReadout.ts), the view's pose as
 * `world_from_camera` (WebXR's view space is the format's camera: x right, y up, looking down −z;
 * the session's `local-floor` space is the recording's world, turned by the world yaw in use) and
 * the intrinsics from the view's projection (xrCameraFrame.ts: principal point from the top-left,
 * v downward, so the read-back image is written top-down). The patches are version 1 world
 * patches: discs where their anchors are now (given again whenever an anchor moves, so the file
 * keeps the last correction), without a `sky_visibility`: the session's detected planes go into
 * the file as version 3 `planes` (the last ones read), from which a reader (the command line)
 * computes each patch's V with the same function the app used. One world yaw for the whole recording: the compass is held and a
 * calibration refused while recording.
 */
import type { PatchShape, RecordingGps, RecordingPlane, Vec3 } from '../../../src/index.js';
import type { WorldSamplerPatch } from '../../../src/gpu/index.js';
import type { LivePlace } from '../input/placeAndTime.js';
import {
  tapsBlocker,
  type RecorderPatch,
  type RecordingMetadata,
  type SessionRecorder,
} from '../record/sessionRecorder.js';
import type { XrAnchoredPoint } from './xrAnchoredPoint.js';
import type { XrCameraFrame } from './xrCameraFrame.js';
import { XrCameraReadout } from './xrCameraReadout.js';
import type { LumbraXrState } from './xrState.js';

export const NO_PIXELS_TO_RECORD =
  'No camera pixels to record: this browser gives the page no camera image (WebXR raw camera access), so an AR session cannot be recorded here.';

const HEADING_SOURCE: Record<LumbraXrState['headingSource'], string> = {
  none: "none: the session's −z is taken as true north",
  compass: 'compass plus the WMM declination, over the first 2 s of readings',
  'shadow-tip': "the shadow-tip calibration (an upright object's foot and its shadow's tip)",
};

export class XrRecording {
  recorder: SessionRecorder | null = null;
  private readonly readout: XrCameraReadout;
  private startMs = 0;
  private probed = false;
  private gpsPending: RecordingGps | undefined;

  constructor(
    gl: WebGL2RenderingContext,
    private readonly place: LivePlace,
  ) {
    this.readout = new XrCameraReadout(gl);
  }

  /** Why recording cannot start ('' when it can). */
  blocker(state: LumbraXrState, patchCount: number, calibrating: boolean): string {
    if (state.cameraFrames === 0)
      return state.features.cameraAccess === true
        ? 'Waiting for the first camera image.'
        : NO_PIXELS_TO_RECORD;
    if (this.readout.problem !== '') return `Cannot record: ${this.readout.problem}.`;
    return tapsBlocker(calibrating, patchCount);
  }

  metadata(
    state: LumbraXrState,
    startUtcMs: number,
    fixedTime: boolean,
    groundPoint: Readonly<Vec3>,
    groundNormal: Readonly<Vec3>,
    appVersion: string,
  ): RecordingMetadata {
    this.startMs = performance.now(); // frame times count from here; startUtcMs is the same instant
    this.gpsPending = this.place.gps ?? undefined;
    const altitude = this.place.gps?.altitude_m;
    return {
      startUtcMs,
      location: {
        latitude_deg: this.place.latitudeDeg,
        longitude_deg: this.place.longitudeDeg,
        elevation_m: altitude !== undefined ? Math.min(20000, Math.max(-1000, altitude)) : 0,
      },
      worldYawDeg: state.worldYawDeg > 180 ? state.worldYawDeg - 360 : state.worldYawDeg,
      groundPlane: { point: [...groundPoint], normal: [...groundNormal] },
      description:
        "lumbra app, AR mode (WebXR immersive-ar): the browser's tracked pose and camera image, world patches anchored where they were tapped.",
      app: {
        version: appVersion,
        mode: 'xr',
        reference_space: state.referenceSpace,
        location_source: this.place.source,
        elevation_source: altitude !== undefined ? 'geolocation altitude' : 'none (0 m assumed)',
        time_source: fixedTime ? "the page URL's time= (frames count on from it)" : 'the device clock',
        heading_source: HEADING_SOURCE[state.headingSource],
        heading_reason: state.headingReason.slice(0, 1024),
        pose: "tracked: the WebXR view's pose in the session's reference space",
        intrinsics: "from the WebXR view's projection matrix and the camera image's size",
        anchors:
          state.features.anchors === true
            ? 'patches at their anchors (the last position while recording)'
            : 'no anchors: patches where they were tapped',
      },
    };
  }

  /** The detected planes now (world metres), for the recording's `planes`. */
  setPlanes(planes: readonly RecordingPlane[]): void {
    this.recorder?.setPlanes(planes);
  }

  /** The complete pairs as world discs, at their anchors now. */
  setPatches(patches: readonly WorldSamplerPatch[], points: readonly XrAnchoredPoint[]): void {
    if (!this.recorder) return;
    const given: RecorderPatch[] = [];
    for (let i = 0; i + 1 < patches.length; i += 2) {
      for (const k of [i, i + 1]) {
        const p = patches[k]!;
        const shape = p.shape as Extract<PatchShape, { type: 'disc' }>;
        given.push({
          id: p.id,
          label: p.label,
          pair: p.pair,
          shape: { ...shape, center: [...points[k]!.positionWorld] },
        });
      }
    }
    this.recorder.setPatches(given);
  }

  /** Per camera frame, inside the XR frame: offers it to the recorder when the recorder would take it. */
  frame(nowMs: number, camera: XrCameraFrame, tag: number): void {
    const source = camera.frame.texture;
    if (!this.probed && source) {
      this.probed = true; // one read-back up front, so the Record button can say if there will be none
      this.readout.read(source, camera.frame.width, camera.frame.height);
    }
    const recorder = this.recorder;
    const timeS = (nowMs - this.startMs) / 1000;
    if (!recorder || !source || !recorder.wantsFrame(timeS)) return;
    const image = this.readout.read(source, camera.frame.width, camera.frame.height);
    if (!image) return;
    // The encoder's createImageBitmap takes the VideoFrame when called (HTML: the bitmap data is
    // set from the source in the call), so the readout may close it and read again next frame.
    const gps = this.gpsPending; // the fix goes on the first frame kept
    if (
      recorder.addFrame(image, timeS, camera.camera.worldFromCamera, camera.camera.intrinsics, {
        tag,
        ...(gps && { gps }),
      })
    )
      this.gpsPending = undefined;
  }

  dispose(): void {
    this.readout.dispose();
  }
}
