/**
 * The demo page's entry: reads the URL's options, starts the app on the bundled sample (or what
 * the URL names), and wires the DOM overlay's controls. URL options (all optional):
 *
 *   recording=URL     a recording folder to play (default: the bundled sample); one on another
 *                     site opens only after the person confirms it
 *   mode=camera       start in camera mode (getUserMedia) instead of playback
 *   pace=every-frame  playback shows every frame, however slowly it renders (automation)
 *   sky=N             sky lights, 1–128 (default 32)
 *   albedo=ρ          the scene's mean albedo ρ̄ of Eq. 10 (default 0.25, the paper's)
 *   ground=MATERIAL   the ground's material (the Ground picker: asphalt, concrete, paving, grass,
 *                     gravel, sand, snow, grey-card, white-paper): the absolute scale from the
 *                     lit patches instead of Eq. 10, for every pair
 *   object=KIND       apple | sphere | box | torus (default apple)
 *   scale=S           the object's size factor (default 2 in playback: the sample's frames are small)
 *   lat=, lon=, time= camera mode: place and UTC time (default: geolocation and now)
 *   record=png        recordings keep lossless PNG frames (default JPEG, quality 0.92)
 *   patches=none      playback: leave out the recording's own patches (measure automatic pairs only)
 */
import { GROUND_MATERIALS, isGroundMaterial } from '../../src/index.js';
import { CameraMode } from './camera/cameraMode.js';
import { LumbraApp } from './lumbraApp.js';
import { hideMessage, showMessage } from './view/messageBox.js';
import { PlaybackMode } from './playback/playbackMode.js';
import { RecordControl } from './record/recordControl.js';
import type { PlaybackPace } from './playback/playbackClock.js';
import {
  droppedFiles,
  pickedFilesOf,
  recordingFromFiles,
  recordingFromUrl,
} from './playback/openRecording.js';
import { RecordingLoadError, type RecordingSource } from './playback/recordingSource.js';
import { recordingFolder } from './playback/recordingUrl.js';
import { OBJECT_KINDS, loadGltf, type ObjectKind } from './view/sceneObject.js';
import { XrMode, xrSupported } from './xr/xrMode.js';
import { markStartup } from './startupMarks.js';

markStartup('script-start');

/** The bundled sample, relative to this page (app/index.html). */
export const SAMPLE_RECORDING_URL = '../examples/sample-recording/';

const params = new URLSearchParams(window.location.search);

function numberParam(name: string, fallback: number, min: number, max: number): number {
  const value = Number(params.get(name));
  return params.has(name) && Number.isFinite(value) ? Math.min(max, Math.max(min, value)) : fallback;
}

function byId<T extends HTMLElement>(id: string): T {
  return document.getElementById(id) as T;
}

const pace: PlaybackPace = params.get('pace') === 'every-frame' ? 'every-frame' : 'realtime';
const kindParam = params.get('object') as ObjectKind | null;
const skyLightCount = Math.round(numberParam('sky', 32, 1, 128));

function describe(error: unknown): string {
  if (error instanceof RecordingLoadError) return `This recording cannot be played:\n${error.message}`;
  return error instanceof Error ? error.message : String(error);
}

async function playRecording(app: LumbraApp, load: () => Promise<RecordingSource>): Promise<void> {
  let source: RecordingSource;
  try {
    source = await load();
  } catch (error) {
    // Nothing else happens: the mode that was running keeps running.
    showMessage(describe(error));
    return;
  }
  hideMessage();
  markStartup('recording-opened');
  app.setMode(
    (a) => new PlaybackMode(a, source, pace, { recordingPatches: params.get('patches') !== 'none' }),
  );
}

/**
 * `?recording=`: a folder on this site opens at once; one on another site only when the person
 * says yes (and then without this site's cookies: openRecording.ts).
 */
async function playUrlRecording(
  app: LumbraApp,
  text: string,
  early: Promise<RecordingSource> | null = null,
): Promise<void> {
  if (early) return playRecording(app, () => early);
  const where = recordingFolder(text, window.location.href);
  const allowOtherOrigin =
    where.kind === 'other-origin' &&
    window.confirm(
      `Open the recording at ${where.folder.href}?\n\nIt is on another site (${where.folder.origin}), not this one. Open recordings only from sites you trust.`,
    );
  await playRecording(app, () => recordingFromUrl(text, { allowOtherOrigin }));
}

async function startCamera(app: LumbraApp): Promise<void> {
  try {
    const mode = await CameraMode.open(app, params);
    hideMessage();
    app.setMode(() => mode);
  } catch (error) {
    showMessage(`Camera mode could not start: ${describe(error)}`);
  }
}

async function startXr(app: LumbraApp): Promise<void> {
  try {
    // When the session ends by itself (the phone's back gesture), the sample plays again.
    const mode = await XrMode.start(
      app,
      params,
      () => void playRecording(app, () => recordingFromUrl(SAMPLE_RECORDING_URL)),
    );
    hideMessage();
    app.setMode(() => mode);
  } catch (error) {
    showMessage(`AR could not start: ${describe(error)}`);
  }
}

function wireControls(app: LumbraApp): void {
  const canvas = byId<HTMLCanvasElement>('view');
  canvas.addEventListener('pointerdown', (event) => app.tapAt(event));
  byId('mode-sample').addEventListener(
    'click',
    () => void playRecording(app, () => recordingFromUrl(SAMPLE_RECORDING_URL)),
  );
  byId('mode-camera').addEventListener('click', () => void startCamera(app));
  const playPause = byId<HTMLButtonElement>('play-pause');
  playPause.addEventListener('click', () => {
    const playing = playPause.textContent === 'Pause';
    if (playing) app.api.pause();
    else app.api.play();
    playPause.textContent = playing ? 'Play' : 'Pause';
  });
  for (const picker of [
    byId<HTMLInputElement>('open-recording'),
    byId<HTMLInputElement>('open-recording-zip'),
  ]) {
    picker.addEventListener('change', () => {
      if (picker.files && picker.files.length > 0)
        void playRecording(app, () => recordingFromFiles(pickedFilesOf(picker.files!)));
    });
  }
  document.addEventListener('dragover', (event) => {
    event.preventDefault();
    document.body.classList.add('dragging');
  });
  document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  document.addEventListener('drop', (event) => {
    event.preventDefault();
    document.body.classList.remove('dragging');
    const items = event.dataTransfer?.items;
    if (items) void playRecording(app, async () => recordingFromFiles(await droppedFiles(items)));
  });
  const slider = byId<HTMLInputElement>('sky-lights');
  const sliderValue = byId('sky-lights-value');
  slider.value = String(skyLightCount);
  sliderValue.textContent = String(skyLightCount);
  slider.addEventListener('input', () => {
    app.api.setSkyLightCount(Number(slider.value));
    sliderValue.textContent = slider.value;
  });
  const ground = byId<HTMLSelectElement>('ground-material');
  for (const [name, material] of Object.entries(GROUND_MATERIALS)) {
    const option = document.createElement('option');
    option.value = name;
    option.textContent = `ground: ${name.replace('-', ' ')} ${material.albedo}`;
    ground.append(option);
  }
  const groundParam = params.get('ground');
  if (groundParam !== null && isGroundMaterial(groundParam)) ground.value = groundParam;
  const pickGround = (): void => {
    const name = ground.value;
    app.api.setGroundAlbedo(isGroundMaterial(name) ? GROUND_MATERIALS[name].albedo : null);
  };
  pickGround();
  ground.addEventListener('change', pickGround);
  const kind = byId<HTMLSelectElement>('object-kind');
  if (kindParam) kind.value = kindParam;
  kind.addEventListener('change', () => app.setObject(kind.value as ObjectKind));
  const gltf = byId<HTMLInputElement>('open-gltf');
  gltf.addEventListener('change', () => {
    const file = gltf.files?.[0];
    if (!file) return;
    loadGltf(file).then(
      (object) => app.view.setObjectContent(object),
      (error: unknown) => showMessage(`${file.name.slice(0, 200)} could not be loaded: ${describe(error)}`),
    );
  });
  const xr = byId<HTMLButtonElement>('mode-xr');
  void xrSupported().then((ok) => {
    xr.hidden = !ok;
  });
  xr.addEventListener('click', () => void startXr(app));
  byId('calibrate-heading').addEventListener('click', () => app.api.startHeadingCalibration());
  window.addEventListener('resize', () => app.refit());
  new RecordControl(
    () => app.currentMode,
    byId<HTMLButtonElement>('record'),
    {},
    { type: params.get('record') === 'png' ? 'image/png' : 'image/jpeg' },
  );
}

async function main(): Promise<void> {
  const canvas = byId<HTMLCanvasElement>('view');
  if (typeof WebGL2RenderingContext === 'undefined')
    throw new Error('this browser has no WebGL2, which lumbra needs');
  // A recording on this site is fetched while the app starts (its shaders compile meanwhile);
  // one on another site waits for the person's yes (playUrlRecording).
  const recordingUrl = params.get('recording') ?? SAMPLE_RECORDING_URL;
  const early =
    params.get('mode') !== 'camera' &&
    recordingFolder(recordingUrl, window.location.href).kind === 'same-origin'
      ? recordingFromUrl(recordingUrl)
      : null;
  // Its failure is reported by playRecording; this keeps it from counting as unhandled meanwhile.
  early?.catch(() => undefined);
  const app = new LumbraApp(canvas, {
    skyLightCount,
    ...(params.has('albedo') && { meanAlbedo: numberParam('albedo', 0.25, 0.01, 1) }),
    objectKind: kindParam && OBJECT_KINDS.includes(kindParam) ? kindParam : 'apple',
    objectScale: numberParam('scale', params.get('mode') === 'camera' ? 1 : 2, 0.05, 50),
  });
  // `surfaces=off`: the catcher without the planes' light (for renders without bounce light).
  if (params.get('surfaces') === 'off') app.view.setOccluderLightOn(false);
  window.lumbra = app.api;
  markStartup('app-ready');
  wireControls(app);
  if (params.get('mode') === 'camera') await startCamera(app);
  else await playUrlRecording(app, recordingUrl, early);
  window.__pageReady = true;
}

main().catch((error: unknown) => {
  const text = error instanceof Error ? error.message : String(error);
  showMessage(text);
  window.__pageError = text;
});
