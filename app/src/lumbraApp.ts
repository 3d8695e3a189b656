/**
 * The app: one view, one estimation pipeline (lumbra/gpu's DaylightPipeline, on the renderer's
 * own WebGL2 context), one HUD, one mode at a time, one render loop.
 *
 * Per animation frame: the mode shows a frame and hands it over → the pipeline samples it and
 * delivers the results that are in (up to two frames late, each with its own frame's tag and
 * sun) as estimates and filtered estimates → the rig takes the filtered irradiance → shadows
 * update → render. The DOM is updated a few times a second, not per frame.
 */
import type { WebGLRenderer } from 'three';
import { GROUND_ALBEDO_RANGE, type SurfaceLight, type Vec3 } from '../../src/index.js';
import {
  createSamplerFrame,
  DaylightPipeline,
  FrameUploader,
  type EstimateEvent,
  type SamplerFrame,
} from '../../src/gpu/index.js';
import type { AppContext, AppMode } from './appMode.js';
import { AugmentedView } from './view/augmentedView.js';
import { Hud } from './view/hud.js';
import { AutoControl } from './auto/autoControl.js';
import { createEstimateSnapshot, updateEstimateSnapshot, type LumbraPageApi } from './lumbraApi.js';
import { currentMessage } from './view/messageBox.js';
import { createObject, type ObjectKind } from './view/sceneObject.js';
import { markStartup, startupMarked } from './startupMarks.js';

export const APP_VERSION = '0.1.0';
const UP: Readonly<Vec3> = [0, 1, 0];
/** Portrait: the frame takes at most this fraction of the screen's height (the rest: readout, controls). */
export const PORTRAIT_FRAME_HEIGHT_FRACTION = 0.45;

export interface LumbraAppOptions {
  skyLightCount: number;
  meanAlbedo?: number;
  objectKind: ObjectKind;
  /** The object is shown this many times its natural size (the demo's 480 × 270 frames are small). */
  objectScale: number;
}

export class LumbraApp implements AppContext {
  readonly view: AugmentedView;
  readonly pipeline: DaylightPipeline;
  readonly hud = new Hud();
  readonly auto: AutoControl;
  readonly api: LumbraPageApi;
  private mode: AppMode | null = null;
  private readonly estimateEvent = new Event('estimate');
  private objectPresent = true;
  /**
   * Whether the rig has a light to draw with. Before the first estimate (or, in AR without camera
   * pixels, the browser's light) it holds none and would draw the object black (daylightRig.ts):
   * the object is not shown until then (the HUD says why).
   */
  private rigLit = false;
  private frameWidth = 0;
  private frameHeight = 0;
  private readonly uploader: FrameUploader;
  private readonly samplerFrame = createSamplerFrame();
  /** The light the planes' faces are modelled under: views of the page's snapshot (updated in place). */
  private surfaceLight!: SurfaceLight;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly options: LumbraAppOptions,
  ) {
    this.view = new AugmentedView(canvas, { skyLightCount: options.skyLightCount });
    this.view.object.visible = false; // until the rig has a light (rigLit)
    this.pipeline = new DaylightPipeline({
      gl: this.view.gl,
      patches: [],
      sunDirectionWorld: (timeUtcMs, tag) => this.mode?.sunDirectionWorld(timeUtcMs, tag) ?? UP,
      // Up to 4 frames in flight: a slow GPU stays busy (the next pair queues behind the one
      // being measured) instead of idling until each result is in; every result carries its own
      // frame's tag and sun, so a later result is still paired with its own frame.
      sampler: { maxLatencyFrames: 4 },
      ...(options.meanAlbedo !== undefined && { estimate: { meanAlbedo: options.meanAlbedo } }),
    });
    this.pipeline.addEventListener('estimate', this.onEstimate);
    this.uploader = new FrameUploader(this.view.gl);
    this.setObject(options.objectKind);
    this.auto = new AutoControl(
      document.getElementById('auto') as HTMLButtonElement,
      document.getElementById('auto-accept') as HTMLButtonElement,
      document.body,
      (text) => this.hud.setHint(text),
    );
    this.api = this.createApi();
    const e = this.api.estimate;
    this.surfaceLight = {
      sunIrradiance: e.sunIrradiance,
      skyIrradiance: e.skyIrradiance,
      sunDirectionWorld: e.sunDirectionWorld,
      groundRadianceLit: e.groundRadianceLit,
      groundRadianceShadow: e.groundRadianceShadow,
    };
    this.view.renderer.setAnimationLoop((now, xrFrame) => this.onAnimationFrame(now, xrFrame));
  }

  get renderer(): WebGLRenderer {
    return this.view.renderer;
  }

  get currentMode(): AppMode | null {
    return this.mode;
  }

  /** Ends the current mode and starts `mode` (made by `make`, which may throw: then none runs). */
  setMode(make: (app: LumbraApp) => AppMode): void {
    this.mode?.dispose();
    this.mode = null;
    this.api.mode = 'starting';
    this.api.estimate.count = 0;
    this.api.estimate.groundRadianceLit.fill(0);
    this.api.estimate.groundRadianceShadow.fill(0);
    this.hud.plot.reset();
    this.auto.setHost(null, () => this.canvas.getBoundingClientRect());
    // No planes until the mode says which (playback of a version 3 recording, AR's detected ones).
    this.view.setPlanes(null);
    this.view.setSurfaceLight(null);
    this.mode = make(this);
    this.api.mode = this.mode.kind;
    // The proposals' outlines lie over the canvas; in AR the camera image is the whole screen.
    this.auto.setHost(this.mode.auto ?? null, () =>
      this.mode?.kind === 'xr'
        ? new DOMRect(0, 0, window.innerWidth, window.innerHeight)
        : this.canvas.getBoundingClientRect(),
    );
    this.hud.setCalibrationOffered(this.mode.startHeadingCalibration !== undefined);
  }

  setObject(kind: ObjectKind): void {
    this.view.setObjectContent(createObject(kind), this.options.objectScale);
  }

  fitCanvas(width: number, height: number): void {
    this.frameWidth = width;
    this.frameHeight = height;
    // Portrait (a phone held upright): the frame fills the width and leaves the lower part of the
    // screen to the readout and the controls (app.css); otherwise it fills the window.
    const portrait = window.matchMedia('(orientation: portrait)').matches;
    const heightForFrame = portrait
      ? PORTRAIT_FRAME_HEIGHT_FRACTION * window.innerHeight
      : window.innerHeight;
    const scale = Math.min(window.innerWidth / width, heightForFrame / height);
    const w = Math.max(1, Math.floor(width * scale));
    const h = Math.max(1, Math.floor(height * scale));
    this.view.setSize(w, h);
  }

  /** Fits the canvas again (the window was resized). */
  refit(): void {
    if (this.frameWidth > 0) this.fitCanvas(this.frameWidth, this.frameHeight);
  }

  /**
   * Uploads a frame once, for the picture and the measurement both: the view draws the
   * uploader's texture (setFrameTexture) and the returned frame points at it.
   */
  uploadFrame(source: TexImageSource, width: number, height: number): SamplerFrame {
    const frame = this.uploader.upload(source, width, height, this.samplerFrame);
    this.view.setFrameTexture(frame.texture);
    return frame;
  }

  uploadPixels(pixels: Uint8Array, width: number, height: number): SamplerFrame {
    const frame = this.uploader.uploadPixels(pixels, width, height, this.samplerFrame);
    this.view.setFrameTexture(frame.texture);
    return frame;
  }

  /** A pointer event on the canvas, as fractions of the frame. */
  tapAt(event: PointerEvent): void {
    const box = this.canvas.getBoundingClientRect();
    this.mode?.tap((event.clientX - box.left) / box.width, (event.clientY - box.top) / box.height);
  }

  /** After each estimate: the rig, the page's snapshot, the plot, the `estimate` event. */
  private readonly onEstimate = (event: EstimateEvent): void => {
    const { view, hud, api } = this;
    const mode = this.mode;
    if (!mode) return;
    const filtered = event.filtered;
    if (!startupMarked('first-estimate')) {
      markStartup('first-sample');
      if (filtered.hasEstimate) markStartup('first-estimate');
    }
    view.rig.setDaylight(filtered);
    // The patches' radiance, for the rig's bounce light (when its groundBounce option is on): the
    // filter passes irradiances only.
    const raw = event.estimate;
    if (raw?.hasEstimate) view.rig.setGroundRadiance(raw.groundRadianceLit, raw.groundRadianceShadow);
    updateEstimateSnapshot(api.estimate, event, mode.frameTimeS(event.tag), mode.truthFrame(event.tag));
    // The planes' light on the catcher (where planes are known): their faces modelled under the
    // filtered estimate, with the snapshot's ground radiances (the last measured ones).
    view.setSurfaceLight(filtered.hasEstimate ? this.surfaceLight : null);
    const truth = api.estimate.groundTruth;
    // The plot runs on the recording's clock (irradiancePlot.ts: a seek or the loop going back is handled there).
    if (filtered.hasEstimate)
      hud.plot.push(
        api.estimate.timeS,
        filtered.sunIrradiance,
        filtered.skyIrradiance,
        truth?.sunIrradiance ?? null,
        truth?.skyIrradiance ?? null,
      );
    if (event.estimate) this.auto.observe(event.estimate, performance.now());
    api.events.dispatchEvent(this.estimateEvent);
  };

  private onAnimationFrame(nowMs: number, xrFrame?: XRFrame): void {
    const { pipeline, view, hud, api } = this;
    const mode = this.mode;
    // In a WebXR session three.js has bound the XR layer's framebuffer; resetState forgets it.
    const target = this.renderer.getRenderTarget();
    hud.tick(nowMs);
    if (mode) {
      pipeline.processFrame(mode.frame(nowMs, xrFrame));
      this.renderer.resetState(); // the sampler's submit and read-back leave their bindings behind
      this.renderer.setRenderTarget(target);
    }
    view.patchLabels.update(pipeline.sampler.patches);
    const lit = view.rig.sunIrradiance.lengthSq() + view.rig.skyIrradiance.lengthSq() > 0;
    if (lit !== this.rigLit) {
      this.rigLit = lit;
      this.showObject();
    }
    const drawn = view.render();
    if (drawn && api.frame >= 0 && !startupMarked('first-render')) markStartup('first-render');
    api.fps = hud.framesPerSecond;
    if (mode && hud.due(nowMs)) hud.show(pipeline.filtered, api.estimate.reason, mode.frameLabel());
  }

  private createApi(): LumbraPageApi {
    return {
      version: APP_VERSION,
      mode: 'starting',
      frame: -1,
      fps: 0,
      estimate: createEstimateSnapshot(),
      events: new EventTarget(),
      message: currentMessage,
      play: () => this.mode?.play(),
      pause: () => this.mode?.pause(),
      seek: (index: number) => this.mode?.seek(index),
      setSkyLightCount: (count: number) => {
        this.view.rig.skyLightCount = Math.max(1, Math.min(128, Math.round(count)));
      },
      setGroundAlbedo: (albedo: number | null) => {
        const valid =
          albedo !== null && albedo >= GROUND_ALBEDO_RANGE.min && albedo <= GROUND_ALBEDO_RANGE.max;
        this.pipeline.setEstimateOptions({ groundAlbedo: valid ? albedo : undefined });
      },
      setObjectDrawn: (drawn: boolean) => this.view.object.setDrawn(drawn),
      setObjectPresent: (present: boolean) => {
        this.objectPresent = present;
        this.showObject();
      },
      placeObject: (pointWorld: Vec3) => this.view.placeObject(pointWorld),
      xr: null,
      auto: this.auto.api,
      startHeadingCalibration: () => this.mode?.startHeadingCalibration?.(),
      plot: () => this.hud.plot.view(),
      patchLabels: () => this.view.patchLabels.snapshot(),
      casterAlbedo: () => this.view.catcher.casterAlbedo,
      setCasterAlbedo: (albedo: number | Vec3 | null) => {
        this.view.catcher.casterAlbedo = albedo;
      },
      occluderIrradiance: () => this.view.catcher.occluderIrradiance,
      catcherSkyVisibilityBefore: () => this.view.catcher.skyVisibilityBefore,
      setOccluderLight: (on: boolean) => this.view.setOccluderLightOn(on),
      stats: () => {
        const info = this.view.renderer.info;
        return {
          geometries: info.memory.geometries,
          textures: info.memory.textures,
          programs: info.programs?.length ?? 0,
        };
      },
    };
  }

  /** The object is drawn (and casts) when the page wants it and the rig has a light. */
  private showObject(): void {
    this.view.object.visible = this.objectPresent && this.rigLit;
    this.view.rig.invalidateShadows();
  }

  get isObjectPresent(): boolean {
    return this.objectPresent;
  }
}
