/**
 * WebXR `immersive-ar` (Chrome on Android): the phone's own tracking gives every frame's pose, so
 * the patches are discs in the world, on the ground the hit test finds, kept by anchors.
 *
 * - Hit test: a viewer-space source (the screen's centre ray) finds the ground; the reticle shows
 *   where. A tap (the session's `select`) is the input's ray (a screen tap's passes through the
 *   finger) meeting that ground; taps on the DOM overlay's controls are not taps (`beforexrselect`).
 * - Anchors: each tapped point is anchored, by `XRHitTestResult.createAnchor` when the tap is the
 *   reticle's ray, else by `XRFrame.createAnchor` at the tapped pose, else (no anchors) kept fixed;
 *   every frame the patches (`PatchSampler.setWorldPatchOffset`) and the object follow their anchors.
 * - Camera access: the view's camera image (a texture valid only in this frame) is what lumbra
 *   measures, with the view's pose and projection as the frame's camera (xrCameraFrame.ts), and it
 *   is drawn behind the scene so the shadow catcher can darken it (Eq. 15). Without it the page
 *   gets no pixels: the status says so, the object is lit by the browser's light estimate (or the
 *   last estimate), and the passthrough shows through a transparent background.
 * - Lighting estimation: the browser's estimate is shown beside lumbra's (xrLightEstimate.ts).
 * - Plane detection (optional): walls and tables the session reports set each patch's sky
 *   visibility V_s (xrPlanes.ts), shown in the HUD beside the patch ids, and their light on the
 *   shadow catcher at the object's foot (AugmentedView.setPlanes); without it V_s is the
 *   unoccluded sky of the patch's tilt.
 * - Heading: the session's space has no north. The compass plus the WMM declination set the world
 *   yaw over the first seconds; the shadow-tip calibration (two taps) replaces it exactly.
 * - Auto (xrAutoPairs.ts): proposals on the camera image become anchored discs on the hit-tested
 *   ground beside the tapped ones (kept after them in `patches`).
 * - Recording (xrRecording.ts): the camera image, the view's pose and projection, the anchored
 *   patches, the yaw in use and the place, once a pair is tapped and there are camera pixels.
 */
import type { PatchLabel, PatchShape, RecordingFrame, Vec3 } from '../../../src/index.js';
import type { SamplerFrame, WorldSamplerPatch } from '../../../src/gpu/index.js';
import type { AppContext, AppMode } from '../appMode.js';
import { Heading } from '../input/heading.js';
import { LiveSun } from '../input/liveSun.js';
import { fixedTimeFromParams, placeFromParams, utcClock, type LivePlace } from '../input/placeAndTime.js';
import type { RecordableMode, RecordingMetadata, SessionRecorder } from '../record/sessionRecorder.js';
import { TapSequence } from '../input/tapSequence.js';
import { XrAnchoredPoint } from './xrAnchoredPoint.js';
import { XrAutoPairs } from './xrAutoPairs.js';
import type { AutoHost } from '../auto/autoPairs.js';
import { XrCameraFrame } from './xrCameraFrame.js';
import { XrLightReader } from './xrLightEstimate.js';
import { XrPlanes } from './xrPlanes.js';
import { XrReticle } from './xrReticle.js';
import { XrRecording } from './xrRecording.js';
import { createXrState, NO_CAMERA_PIXELS_REASON, type LumbraXrState, type PlacedPoint } from './xrState.js';
import { xrStatusText } from './xrStatusText.js';
import { featureEnabled } from './xrTypes.js';
import { XrTaps, type AnchoredBy } from './xrTaps.js';

/** Tapped patches' radius, metres (the bundled sample's are 0.18–0.2 m). */
export const XR_PATCH_RADIUS_M = 0.15;

interface XrParts {
  session: XRSession;
  hitTestSource: XRHitTestSource;
  light: XrLightReader | null;
  location: LivePlace;
  fixedTimeMs: number | null;
}

/** True where the browser could start an `immersive-ar` session. */
export async function xrSupported(): Promise<boolean> {
  const xr = navigator.xr;
  if (!xr) return false;
  try {
    return await xr.isSessionSupported('immersive-ar');
  } catch {
    return false;
  }
}

export class XrMode implements AppMode, RecordableMode {
  readonly kind = 'xr' as const;
  readonly state: LumbraXrState = createXrState();
  private readonly reticle = new XrReticle();
  private readonly taps: XrTaps;
  private readonly sequence = new TapSequence();
  private readonly cameraFrame = new XrCameraFrame();
  private readonly planes = new XrPlanes();
  private readonly patchPoints: XrAnchoredPoint[] = [];
  private patches: WorldSamplerPatch[] = [];
  /** The last `autoCount` of `patches` (and of `patchPoints`) are Auto's. */
  private autoCount = 0;
  private readonly xrAuto: XrAutoPairs;
  readonly auto: AutoHost;
  private objectPoint: XrAnchoredPoint | null = null;
  private readonly nowUtcMs: () => number;
  private readonly sun: LiveSun;
  private frameNumber = 0;
  private readonly startMs = performance.now();
  private cameraShown = false;
  private ended = false;
  private readonly groundPoint: Vec3 = [0, 0, 0];
  private readonly groundNormal: Vec3 = [0, 1, 0];
  private hit: XRHitTestResult | null = null;
  /** The viewer's forward axis this frame, world (for telling taps at the reticle). */
  private readonly viewerForward: Vec3 = [0, 0, -1];
  private readonly overlayControls: HTMLElement[];
  private readonly heading: Heading;
  private readonly recording: XrRecording;
  private readonly onBeforeSelect = (event: Event): void => event.preventDefault();
  private readonly onEnd = (): void => {
    this.ended = true;
    this.state.status = 'ended';
    this.state.reason = 'the AR session ended';
    this.onEnded();
  };

  private constructor(
    private readonly app: AppContext,
    private readonly parts: XrParts,
    private readonly onEnded: () => void,
  ) {
    const { session } = parts;
    const { view } = app;
    const state = this.state;
    state.features.cameraAccess = featureEnabled(session, 'camera-access');
    state.features.anchors = featureEnabled(session, 'anchors');
    state.features.planeDetection = featureEnabled(session, 'plane-detection');
    state.features.lightEstimation = parts.light !== null;
    state.features.domOverlay = session.domOverlayState ? true : featureEnabled(session, 'dom-overlay');
    state.referenceSpace = featureEnabled(session, 'local-floor') ? 'local-floor' : 'local';
    state.lightEstimate = parts.light?.estimate ?? null;
    app.api.xr = state;
    app.pipeline.setPatches([]);
    view.setPatchOutlines([]);
    view.scene.add(this.reticle);
    view.setBackdrop('passthrough'); // until camera pixels arrive
    this.taps = new XrTaps(session, () => app.renderer.xr.getReferenceSpace());
    this.xrAuto = new XrAutoPairs(app.view.gl, (patches, points) => this.setAutoPatches(patches, points));
    this.auto = this.xrAuto.host;
    session.addEventListener('end', this.onEnd);
    this.overlayControls = ['controls', 'hud', 'message']
      .map((id) => document.getElementById(id))
      .filter((e): e is HTMLElement => e !== null);
    for (const e of this.overlayControls) e.addEventListener('beforexrselect', this.onBeforeSelect);
    this.nowUtcMs = utcClock(parts.fixedTimeMs);
    this.sun = new LiveSun(parts.location, this.nowUtcMs);
    // The tracked world stays put as the phone turns: the compass's first seconds set ψ, then it is kept.
    this.heading = new Heading(state, this.sun, parts.location, this.nowUtcMs(), 'settle', () =>
      this.sun.invalidate(),
    );
    this.recording = new XrRecording(app.renderer.getContext() as WebGL2RenderingContext, parts.location);
    app.hud.setHint(this.sequence.hint);
    document.body.classList.add('xr');
  }

  /** Asks for the session (call from the AR button's click: browsers want a user gesture). */
  static async start(app: AppContext, params: URLSearchParams, onEnded: () => void): Promise<XrMode> {
    const xr = navigator.xr;
    if (!xr) throw new Error('this browser has no WebXR (navigator.xr); use Camera mode');
    if (!(await xrSupported()))
      throw new Error('this browser or device cannot start an immersive-ar session; use Camera mode');
    const session = await xr.requestSession('immersive-ar', {
      requiredFeatures: ['hit-test'],
      optionalFeatures: [
        'anchors',
        'camera-access',
        'dom-overlay',
        'light-estimation',
        'local-floor',
        'plane-detection',
      ],
      domOverlay: { root: document.body },
    });
    const renderer = app.renderer;
    try {
      renderer.xr.enabled = true;
      renderer.xr.setReferenceSpaceType(featureEnabled(session, 'local-floor') ? 'local-floor' : 'local');
      await renderer.xr.setSession(session);
      const viewer = await session.requestReferenceSpace('viewer');
      const hitTestSource = await session.requestHitTestSource?.({ space: viewer });
      if (!hitTestSource)
        throw new Error('the session has no hit test, which AR mode needs to find the ground');
      const light =
        featureEnabled(session, 'light-estimation') === false
          ? null
          : (await XrLightReader.open(session)).reader;
      const location = await placeFromParams(params);
      return new XrMode(
        app,
        { session, hitTestSource, light, location, fixedTimeMs: fixedTimeFromParams(params) },
        onEnded,
      );
    } catch (error) {
      await session.end().catch(() => undefined);
      renderer.xr.enabled = false;
      throw error;
    }
  }

  frame(nowMs: number, xrFrame?: XRFrame): SamplerFrame | null {
    if (!xrFrame || this.ended) return null;
    const referenceSpace = this.app.renderer.xr.getReferenceSpace();
    if (!referenceSpace) return null;
    if (this.sun.update(nowMs, this.state.worldYawDeg)) {
      const d = this.sun.directionWorld;
      this.app.view.rig.setSunDirectionWorld(d[0], d[1], d[2]);
    }
    this.readHit(xrFrame, referenceSpace);
    for (let ray = this.taps.next(); ray !== undefined; ray = this.taps.next())
      this.place(ray, xrFrame, referenceSpace);
    this.followAnchors(xrFrame, referenceSpace);
    if (this.planes.read(nowMs, xrFrame, referenceSpace)) this.updateSkyVisibility();
    this.parts.light?.read(xrFrame, referenceSpace);
    const view = xrFrame.getViewerPose(referenceSpace)?.views[0];
    if (!view) return null;
    this.readViewerForward(view.transform.matrix);
    this.heading.readView(view.transform.matrix);
    let measured: SamplerFrame | null = null;
    const pixels = this.cameraFrame.read(this.app.renderer, view, this.nowUtcMs(), this.frameNumber);
    this.xrAuto.frame(
      xrFrame,
      referenceSpace,
      pixels ? this.cameraFrame : null,
      this.state.groundFound,
      this.groundPoint,
      this.groundNormal,
      this.sun.directionWorld,
      this.planes.planes,
    );
    if (pixels) {
      this.recording.frame(nowMs, this.cameraFrame, this.frameNumber);
      measured = this.measure();
    } else this.withoutPixels();
    this.showStatus();
    return measured;
  }

  sunDirectionWorld(): Readonly<Vec3> {
    return this.sun.directionWorld;
  }

  private readHit(xrFrame: XRFrame, referenceSpace: XRReferenceSpace): void {
    let results: readonly XRHitTestResult[] = [];
    try {
      results = xrFrame.getHitTestResults(this.parts.hitTestSource);
    } catch {
      // A source made during this frame has no results until the next.
    }
    const hit = results[0] ?? null;
    const pose = hit?.getPose(referenceSpace) ?? null;
    this.hit = pose ? hit : null;
    this.state.groundFound = pose !== null;
    this.reticle.setPose(pose ? pose.transform.matrix : null);
    if (!pose) return;
    const m = pose.transform.matrix;
    this.groundPoint[0] = this.state.reticleWorld[0] = m[12]!;
    this.groundPoint[1] = this.state.reticleWorld[1] = m[13]!;
    this.groundPoint[2] = this.state.reticleWorld[2] = m[14]!;
    // The hit pose's y axis is the surface's normal (WebXR Hit Test, "hit test result").
    this.groundNormal[0] = m[4]!;
    this.groundNormal[1] = m[5]!;
    this.groundNormal[2] = m[6]!;
  }

  /** A tap: where its ray meets the ground, anchored, given the role the sequence says. */
  private place(ray: XRRigidTransform | null, xrFrame: XRFrame, referenceSpace: XRReferenceSpace): void {
    if (!this.state.groundFound) return; // no ground yet: the hint says to look for it
    const point = this.taps.groundPoint(ray, this.groundPoint, this.groundNormal);
    if (!point) return;
    const anchor = this.taps.anchor(
      ray,
      point,
      this.groundNormal,
      this.hit,
      xrFrame,
      referenceSpace,
      this.viewerForward,
    );
    const role = this.sequence.take();
    if (role === 'foot' || role === 'tip') {
      anchor.promise?.then(
        (a) => a.delete(),
        () => undefined,
      );
      if (role === 'foot') this.heading.setFoot(point);
      else this.heading.setTip(point);
    } else if (role === 'object' || role === 'move-object') {
      this.objectPoint?.dispose();
      this.objectPoint = new XrAnchoredPoint(point, anchor.promise, anchor.by);
      this.app.view.setGroundPlane({ point, normal: [...this.groundNormal] });
      this.app.view.placeObject(point);
      this.publishPlaced();
    } else {
      this.addPatch(role, point, anchor);
    }
    this.app.hud.setHint(this.sequence.hint);
  }

  private addPatch(
    label: PatchLabel,
    point: Vec3,
    anchor: { promise: Promise<XRAnchor> | null; by: AnchoredBy },
  ): void {
    // Taps alternate lit, shadow: patches 0 and 1 are pair 1, 2 and 3 pair 2 (Auto's come after).
    const tapped = this.patches.length - this.autoCount;
    const pair = `pair-${(tapped >> 1) + 1}`;
    const shape: PatchShape = {
      type: 'disc',
      center: point,
      normal: [...this.groundNormal],
      radius_m: XR_PATCH_RADIUS_M,
    };
    this.patches = [
      ...this.patches.slice(0, tapped),
      { id: `${label}-${(tapped >> 1) + 1}`, label, pair, shape },
      ...this.patches.slice(tapped),
    ];
    this.patchPoints.splice(tapped, 0, new XrAnchoredPoint(point, anchor.promise, anchor.by));
    this.patchesChanged();
  }

  /** Auto's accepted pairs replace its previous ones; tapped patches stay first. */
  private setAutoPatches(patches: WorldSamplerPatch[], points: XrAnchoredPoint[]): void {
    const tapped = this.patches.length - this.autoCount;
    for (const old of this.patchPoints.splice(tapped)) old.dispose();
    this.patches = [...this.patches.slice(0, tapped), ...patches];
    this.patchPoints.push(...points);
    this.autoCount = patches.length;
    this.patchesChanged();
  }

  /** After a tap or Auto changed `patches`: the pipeline, outlines, recorder, state and V follow. */
  private patchesChanged(): void {
    this.app.pipeline.setPatches(this.patches);
    this.app.view.setPatchOutlines(this.patches);
    this.recording.setPatches(this.patches, this.patchPoints);
    this.publishPlaced();
    this.updateSkyVisibility();
  }

  /**
   * Every patch's V_s from the detected planes (their tilt's unoccluded sky without planes), into
   * the sampler without resetting the pairs or the filter. On a tap or when the planes change.
   */
  private updateSkyVisibility(): void {
    this.state.planeCount = this.planes.planes.length;
    this.recording.setPlanes(this.planes.planes);
    // Their light on the catcher at the object's foot (recomputed only when they changed).
    this.app.view.setPlanes(this.planes.planes);
    this.state.patchSkyVisibility = this.patches.map((patch, i) => {
      const shape = patch.shape;
      const at = this.patchPoints[i]!.positionWorld; // where its anchor holds it now
      const moved: PatchShape = shape.type === 'disc' ? { ...shape, center: [...at] } : shape;
      const normal = shape.type === 'disc' ? shape.normal : this.groundNormal;
      const v = this.planes.skyVisibility(moved, normal);
      this.app.pipeline.sampler.setPatchSkyVisibility(i, v.skyVisibility);
      return { id: patch.id, ...v };
    });
  }

  private publishPlaced(): void {
    const entry = (role: PlacedPoint['role'], id: string, point: XrAnchoredPoint): PlacedPoint => ({
      role,
      id,
      positionWorld: point.positionWorld,
      anchor: point.state,
      anchoredBy: point.anchoredBy,
    });
    const placed = this.patches.map((p, i) => entry(p.label, p.id, this.patchPoints[i]!));
    if (this.objectPoint) placed.push(entry('object', 'object', this.objectPoint));
    this.state.placed = placed;
  }

  private followAnchors(xrFrame: XRFrame, referenceSpace: XRReferenceSpace): void {
    const { pipeline, view } = this.app;
    let moved = false;
    for (let i = 0; i < this.patchPoints.length; i++) {
      const point = this.patchPoints[i]!;
      if (point.update(xrFrame, referenceSpace)) {
        pipeline.sampler.setWorldPatchOffset(i, point.offsetWorld);
        view.setPatchOutlineOffset(i, point.offsetWorld);
        moved = true;
      }
      this.state.placed[i]!.anchor = point.state;
    }
    if (moved) {
      // Rare: a tracker's correction.
      this.recording.setPatches(this.patches, this.patchPoints);
      this.updateSkyVisibility();
    }
    const object = this.objectPoint;
    if (object) {
      if (object.update(xrFrame, referenceSpace)) view.placeObject(object.positionWorld);
      this.state.placed[this.patchPoints.length]!.anchor = object.state;
    }
  }

  /** This frame's camera image, for the pipeline (its tag and UTC time set by the camera frame). */
  private measure(): SamplerFrame {
    const { view, api } = this.app;
    if (!this.cameraShown && this.cameraFrame.texture) {
      // Camera pixels: drawn behind the scene (opaque) and read by the catcher, from the first on.
      view.setBackdrop(this.cameraFrame.texture);
      this.cameraShown = true;
    }
    api.frame = this.frameNumber++;
    this.state.cameraFrames = this.frameNumber;
    return this.cameraFrame.frame;
  }

  private withoutPixels(): void {
    const light = this.parts.light?.estimate;
    if (light?.hasEstimate) {
      // The browser's light, in its own units: the only light there is without pixels.
      this.app.view.rig.setDaylight({
        sunIrradiance: light.primaryIntensity,
        skyIrradiance: light.ambientIrradianceUp,
        hasEstimate: true,
      });
    }
  }

  private showStatus(): void {
    const state = this.state;
    const noPixels = this.frameNumber === 0 && state.features.cameraAccess !== true;
    if (noPixels) {
      state.status = 'no-camera-pixels';
      state.reason = NO_CAMERA_PIXELS_REASON;
    } else if (!state.groundFound && this.patches.length === 0) {
      state.status = 'looking-for-ground';
      state.reason = 'move the phone slowly over the ground until the ring appears';
    } else if (this.app.pipeline.pairCount === 0) {
      state.status = 'placing';
      state.reason = this.sequence.hint;
    } else {
      state.status = 'measuring';
      state.reason = 'lumbra measures the camera image';
    }
  }

  private readViewerForward(m: Float32Array): void {
    this.viewerForward[0] = -m[8]!;
    this.viewerForward[1] = -m[9]!;
    this.viewerForward[2] = -m[10]!;
  }

  startHeadingCalibration(): void {
    // A recording keeps one world yaw: a calibration would turn the world under it.
    if (this.recording.recorder)
      return this.app.hud.setHint('Stop the recording before calibrating the heading.');
    this.sequence.startCalibration();
    this.app.hud.setHint(this.sequence.hint);
  }

  recordingBlocker(): string {
    const next = this.sequence.next;
    return this.recording.blocker(this.state, this.patches.length, next === 'foot' || next === 'tip');
  }

  recordingMetadata(): RecordingMetadata {
    const first = this.patches[0]?.shape;
    const point = this.patchPoints[0]?.positionWorld ?? this.groundPoint;
    const normal = first?.type === 'disc' ? first.normal : this.groundNormal;
    return this.recording.metadata(
      this.state,
      this.nowUtcMs(),
      this.parts.fixedTimeMs !== null,
      point,
      normal,
      this.app.api.version,
    );
  }

  attachRecorder(recorder: SessionRecorder | null): void {
    this.recording.recorder = recorder;
    this.heading.hold(recorder !== null);
    this.recording.setPatches(this.patches, this.patchPoints);
    this.recording.setPlanes(this.planes.planes);
  }

  frameTimeS(): number {
    return (performance.now() - this.startMs) / 1000;
  }

  truthFrame(): RecordingFrame | null {
    return null;
  }

  /** Called at the HUD's rate: the frame label, and XR's own lines beside it. */
  frameLabel(): string {
    const s = this.state;
    this.app.hud.setXrStatus(xrStatusText(s, this.sun.directionWorld, this.parts.light !== null));
    return `AR · ${s.cameraFrames} camera frames`;
  }

  tap(): void {
    // In a session, taps arrive as the session's select events (xrTaps.ts).
  }

  play(): void {}

  pause(): void {}

  seek(): void {}

  dispose(): void {
    const { app } = this;
    const { view } = app;
    this.heading.dispose();
    this.attachRecorder(null); // the record control saves what was recorded when it sees the mode gone
    this.recording.dispose();
    this.xrAuto.dispose();
    for (const e of this.overlayControls) e.removeEventListener('beforexrselect', this.onBeforeSelect);
    this.parts.session.removeEventListener('end', this.onEnd);
    this.taps.dispose();
    this.parts.hitTestSource.cancel();
    for (const point of [...this.patchPoints, ...(this.objectPoint ? [this.objectPoint] : [])])
      point.dispose();
    this.reticle.dispose();
    app.pipeline.setPatches([]);
    view.setPatchOutlines([]);
    view.setBackdrop('frames');
    app.hud.setXrStatus('');
    document.body.classList.remove('xr');
    this.state.status = 'ended';
    app.api.xr = null;
    if (!this.ended) void this.parts.session.end().catch(() => undefined);
    // three.js ends its side on the session's 'end'; the renderer draws to the canvas again after.
    app.renderer.xr.enabled = false;
  }
}
