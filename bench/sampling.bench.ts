/**
 * Sampling benchmark: the main thread's time per frame of lumbra's GPU patch sampler *including
 * the upload of the frame*, for each kind of frame source (bench/sampling/samplingPage.ts: a
 * WebXR-style texture already on the GPU, a video element, the same video sampled in a worker
 * (WorkerPatchSampler: the page makes a VideoFrame and posts it), a VideoFrame, an ImageBitmap, a
 * typed array, an ImageData), paced by the pipeline and unpaced, against the naive way (the same upload,
 * a synchronous `readPixels` of the whole frame, lumbra's CPU statistics in JavaScript), at
 * 1280×720, in the same page and the same run. The scene is the tiny fixture recording's (camera
 * 1.5 m above the ground, looking 45° down; a lit and a shadow disc of 0.14 m radius), with the
 * focal length scaled to the resolution.
 *
 * Two main-thread measures, per animation-frame callback (each callback does one way's work and
 * nothing else):
 * - wall clock (`performance.now()`, 5 µs: the page is served cross-origin isolated);
 * - CPU time of the main thread (`tdur` of the FireAnimationFrame events of a Chromium trace, less
 *   the median of empty callbacks), which leaves out time the thread spent descheduled or blocked
 *   in a round trip to the GPU process. SwiftShader renders on the same two vCPUs, so every wall
 *   time here includes being pre-empted by its own "GPU".
 * - the main thread's other tasks in the phase (message events — a worker's replies —, timers),
 *   less an idle page's: `otherTasksCpuMsPerSampledFrame`, added in `…AllTasks`.
 * Per callback: median, p90, p99. Per sampled frame (what sampling one frame costs, the callbacks
 * that only polled included): the sum over the phase / the frames sampled. Chromium's console
 * warnings are counted per phase. Each sampled phase first warms up its own pipeline or sampler
 * (≥ 24 sampled frames: the JIT, and the first submit's growth of the targets, are set-up, not a
 * frame's cost); per sampled callback the wall ms of its poll, upload and submit are kept too.
 * `samplerStartWallMs`: a sampler's constructor and its first two submits on the page.
 *
 *   node --import tsx bench/sampling.bench.ts [--frames N] [--kinds a,b] [--out FILE]
 *     [--baseline REF [--baseline-kinds xr-texture,…] [--baseline-first]]
 *
 * `--baseline REF`: git revision REF's sampler (src/ exported under tmp/) measured beside this
 * tree's, phase by phase in turn, for the kinds named (default xr-texture).
 *
 * Writes bench/results/sampling.json (or --out), with the load average at the start and the end. Goals (issue 15): ≤ 0.3 ms per frame for the XR and video
 * sources and ≥ 30× below naive; no paced callback above 1 ms (p99); no Chromium warning.
 */
import { writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import type { Page } from 'playwright-core';
import { machineDescription, median } from './benchTools.js';
import { startBrowserHarness, CHROMIUM_ARGS, type BrowserHarness } from '../test/browser/harness.js';
import { fixtureSamplingArgs } from './sampling/fixtureArgs.js';
import type { PhaseResult } from './sampling/samplingPage.js';
import { SOURCE_KINDS, type SourceKind } from './sampling/samplingKinds.js';
import type { Implementation } from './sampling/samplingPage.js';
import { exportBaseline } from './sampling/baselineTree.js';
import { callScenario, type TraceEvent } from './sampling/pageScenario.js';

const WIDTH = 1280;
const HEIGHT = 720;
const framesArg = process.argv.indexOf('--frames');
/** Callbacks per phase. */
const FRAMES = framesArg > 0 ? Number(process.argv[framesArg + 1]) : 90;
const WARMUP = 10;
const kindsArg = process.argv.indexOf('--kinds');
/** `--kinds video,typed-array`: a quick run of some sources only. */
const KINDS: readonly SourceKind[] =
  kindsArg > 0
    ? (process.argv[kindsArg + 1]!.split(',').filter((k) =>
        (SOURCE_KINDS as readonly string[]).includes(k),
      ) as SourceKind[])
    : SOURCE_KINDS;

const outArg = process.argv.indexOf('--out');
/** `--out FILE`: where the results go (default bench/results/sampling.json). */
const OUT =
  outArg > 0
    ? new URL(`../${process.argv[outArg + 1]!}`, import.meta.url)
    : new URL('./results/sampling.json', import.meta.url);
const baselineArg = process.argv.indexOf('--baseline');
/** `--baseline REF`: the sampler of git revision REF measured beside this tree's (paced, unpaced). */
const BASELINE = baselineArg > 0 ? exportBaseline(process.argv[baselineArg + 1]!) : null;
/** `--baseline-first`: the baseline's phase before this tree's (to see an order effect). */
const BASELINE_FIRST = process.argv.includes('--baseline-first');
const baselineKindsArg = process.argv.indexOf('--baseline-kinds');
const BASELINE_KINDS: readonly string[] =
  baselineKindsArg > 0 ? process.argv[baselineKindsArg + 1]!.split(',') : ['xr-texture'];

/**
 * Runs `phase` under a Chromium trace; returns its result, each labelled callback's CPU ms, and
 * the CPU ms of the main thread's other tasks from the phase's first labelled callback to its
 * last (message events — a worker's replies —, timers, the browser's own work).
 */
async function traced<T>(
  harness: BrowserHarness,
  page: Page,
  label: string,
  phase: () => Promise<T>,
): Promise<{ result: T; cpuMs: number[]; otherTasksCpuMs: number }> {
  await harness.browser.startTracing(page, { categories: ['devtools.timeline', 'toplevel'] });
  const result = await phase();
  const buffer = await harness.browser.stopTracing();
  const { traceEvents } = JSON.parse(buffer.toString('utf8')) as { traceEvents: TraceEvent[] };
  const mainThreads = new Set(
    traceEvents
      .filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
      .map((e) => `${e.pid}:${e.tid}`),
  );
  const onMain = (e: TraceEvent): boolean => mainThreads.has(`${e.pid}:${e.tid}`);
  const frames = traceEvents.filter(
    (e) => e.name === 'FireAnimationFrame' && e.ph === 'X' && onMain(e) && e.tdur !== undefined,
  );
  const stamps = traceEvents.filter(
    (e) => e.name === 'TimeStamp' && onMain(e) && e.args?.data?.message === label,
  );
  const cpuMs: number[] = [];
  for (const f of frames) {
    if (
      stamps.some((s) => s.pid === f.pid && s.tid === f.tid && s.ts >= f.ts && s.ts <= f.ts + (f.dur ?? 0))
    ) {
      cpuMs.push(f.tdur! / 1000);
    }
  }
  const start = Math.min(...stamps.map((s) => s.ts));
  const end = Math.max(...stamps.map((s) => s.ts));
  const within = (outer: TraceEvent, inner: TraceEvent): boolean =>
    inner.pid === outer.pid &&
    inner.tid === outer.tid &&
    inner.ts >= outer.ts &&
    inner.ts <= outer.ts + (outer.dur ?? 0);
  let otherTasksCpuMs = 0;
  for (const task of traceEvents) {
    if (task.name !== 'ThreadControllerImpl::RunTask' || task.ph !== 'X' || !onMain(task)) continue;
    if (task.tdur === undefined || task.ts < start || task.ts > end) continue;
    // Tasks that hold an animation-frame callback are the callbacks' (counted above).
    if (frames.some((f) => within(task, f))) continue;
    otherTasksCpuMs += task.tdur / 1000;
  }
  return { result, cpuMs, otherTasksCpuMs };
}

function quantile(values: readonly number[], q: number): number {
  if (values.length === 0) return NaN;
  const s = [...values].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.ceil(q * s.length) - 1)]!;
}

function stats(values: readonly number[]): { median: number; p90: number; p99: number; max: number } {
  return {
    median: median(values),
    p90: quantile(values, 0.9),
    p99: quantile(values, 0.99),
    max: Math.max(...values),
  };
}

const sum = (values: readonly number[]): number => values.reduce((a, b) => a + b, 0);

const loadAtStart = loadavg();
const harness = await startBrowserHarness();
const rows: Record<string, unknown>[] = [];
const warningsByPhase: Record<string, string[]> = {};
let currentPhase = 'setup';
try {
  const page = await harness.openPage('/bench/sampling/samplingPage.html');
  page.on('console', (message) => {
    if (message.type() === 'warning' || message.type() === 'error')
      (warningsByPhase[currentPhase] ??= []).push(message.text());
  });
  // Cross-origin isolation: performance.now() at 5 µs instead of 100 µs.
  await page.route('**/*', async (route) => {
    const response = await route.fetch();
    await route.fulfill({
      response,
      headers: {
        ...response.headers(),
        'cross-origin-opener-policy': 'same-origin',
        'cross-origin-embedder-policy': 'require-corp',
      },
    });
  });
  await page.reload();
  await page.waitForFunction(() => (window as unknown as { __pageReady?: boolean }).__pageReady === true);
  const version = harness.browser.version();
  const args = fixtureSamplingArgs(WIDTH, HEIGHT);
  const info = await callScenario<{ renderer: string; crossOriginIsolated: boolean }>(page, 'prepare', args);
  if (!info.crossOriginIsolated)
    throw new Error('the page is not cross-origin isolated: timers would be 100 µs coarse');
  const renderer = info.renderer;
  if (BASELINE !== null) await callScenario(page, 'loadBaseline', BASELINE.url);
  const empty = await traced(harness, page, 'empty', () =>
    callScenario<PhaseResult>(page, 'runEmpty', FRAMES, 'empty'),
  );
  const baseline = median(empty.cpuMs);
  /** The main thread's other tasks per callback with nothing running (the browser's own). */
  const emptyOtherTasksPerCallback = empty.otherTasksCpuMs / Math.max(1, empty.cpuMs.length);

  /** One phase's row: per-callback wall and CPU statistics, per-sampled-frame means, warnings. */
  const measure = async (
    kind: SourceKind,
    mode: 'paced' | 'unpaced' | 'naive',
    implementation: Implementation = 'current',
  ): Promise<Record<string, unknown>> => {
    const label = `${kind}:${mode}${implementation === 'baseline' ? ':baseline' : ''}`;
    currentPhase = `${label}:warm-up`;
    if (mode === 'naive') await callScenario(page, 'runNaive', kind, WARMUP, 'warm-up');
    currentPhase = label;
    // The sampled phases warm up inside runPhase, with the pipeline they measure (untraced label).
    const { result, cpuMs, otherTasksCpuMs } = await traced(harness, page, label, () =>
      mode === 'naive'
        ? callScenario<PhaseResult>(page, 'runNaive', kind, FRAMES, label)
        : callScenario<PhaseResult>(page, 'runPhase', kind, mode, FRAMES, label, WARMUP, implementation),
    );
    const netCpu = cpuMs.map((c) => Math.max(0, c - baseline));
    const sampledFrames = sum(result.sampled);
    // The trace's callbacks are the phase's, in order: align them with `sampled` when all are there.
    const aligned = netCpu.length === result.sampled.length;
    const sampledWall = result.callbackMs.filter((_, i) => result.sampled[i] === 1);
    const sampledCpu = aligned ? netCpu.filter((_, i) => result.sampled[i] === 1) : [];
    const row = {
      kind,
      mode,
      implementation: implementation === 'baseline' ? `baseline ${BASELINE!.commit}` : 'current',
      callbacks: result.callbackMs.length,
      sampledFrames,
      wallMs: stats(result.callbackMs),
      cpuMs: netCpu.length > 0 ? stats(netCpu) : null,
      sampledCallbackWallMs: sampledWall.length > 0 ? stats(sampledWall) : null,
      sampledCallbackCpuMs: sampledCpu.length > 0 ? stats(sampledCpu) : null,
      wallMsPerSampledFrame: sum(result.callbackMs) / Math.max(1, sampledFrames),
      cpuMsPerSampledFrame: netCpu.length > 0 ? sum(netCpu) / Math.max(1, sampledFrames) : null,
      // The main thread's tasks outside the callbacks (a worker's replies), less an idle page's.
      otherTasksCpuMsPerSampledFrame:
        Math.max(0, otherTasksCpuMs - emptyOtherTasksPerCallback * result.callbackMs.length) /
        Math.max(1, sampledFrames),
      tracedCallbacks: cpuMs.length,
      // Wall ms of the sampled callbacks' parts (samplingPage.ts PhaseResult), medians.
      partsWallMedianMs:
        result.pollMs.length > 0
          ? { poll: median(result.pollMs), upload: median(result.uploadMs), submit: median(result.submitMs) }
          : null,
      results: result.results,
      waitedResults: result.waitedResults,
      droppedResults: result.droppedResults,
      gpuBusyFrames: result.gpuBusyFrames,
      warnings: (warningsByPhase[label] ?? []).length + (warningsByPhase[`${label}:warm-up`] ?? []).length,
      frameLuminance: result.frameLuminance,
      robustMeans: result.robustMeans,
    };
    console.log(
      JSON.stringify({
        kind,
        mode,
        implementation,
        sampled: sampledFrames,
        wallMed: row.wallMs.median,
        wallP99: row.wallMs.p99,
        cpuMed: row.cpuMs?.median,
        cpuP99: row.cpuMs?.p99,
        cpuPerFrame: row.cpuMsPerSampledFrame,
        otherPerFrame: row.otherTasksCpuMsPerSampledFrame,
        parts: row.partsWallMedianMs,
        sampledCpuMed: row.sampledCallbackCpuMs?.median,
        waited: row.waitedResults,
        warnings: row.warnings,
      }),
    );
    return row;
  };

  for (const kind of KINDS) {
    const withBaseline = BASELINE !== null && BASELINE_KINDS.includes(kind);
    const sampled: Record<string, unknown>[] = [];
    // Current and baseline in turn, so that both see the same load.
    for (const mode of ['paced', 'unpaced'] as const) {
      if (withBaseline && BASELINE_FIRST) sampled.push(await measure(kind, mode, 'baseline'));
      sampled.push(await measure(kind, mode));
      if (withBaseline && !BASELINE_FIRST) sampled.push(await measure(kind, mode, 'baseline'));
    }
    const naive = await measure(kind, 'naive');
    const naiveCpu = naive['cpuMsPerSampledFrame'] as number | null;
    const naiveWall = naive['wallMsPerSampledFrame'] as number;
    for (const row of sampled) {
      const cpu = row['cpuMsPerSampledFrame'] as number | null;
      // The main thread's whole cost of a frame: its callbacks and its other tasks (a worker's replies).
      const all = (r: Record<string, unknown>): number | null =>
        r['cpuMsPerSampledFrame'] === null
          ? null
          : (r['cpuMsPerSampledFrame'] as number) + (r['otherTasksCpuMsPerSampledFrame'] as number);
      row['cpuMsPerSampledFrameAllTasks'] = all(row);
      row['cpuRatioToNaive'] = cpu !== null && naiveCpu !== null ? naiveCpu / cpu : null;
      const rowAll = all(row),
        naiveAll = all(naive);
      row['cpuRatioToNaiveAllTasks'] = rowAll !== null && naiveAll !== null ? naiveAll / rowAll : null;
      row['wallRatioToNaive'] = naiveWall / (row['wallMsPerSampledFrame'] as number);
      let maxDifference = Math.abs((row['frameLuminance'] as number) - (naive['frameLuminance'] as number));
      (row['robustMeans'] as number[][]).forEach((m, i) =>
        m.forEach(
          (v, c) =>
            (maxDifference = Math.max(
              maxDifference,
              Math.abs(v - (naive['robustMeans'] as number[][])[i]![c]!),
            )),
        ),
      );
      row['maxDifferenceToNaiveLinear'] = maxDifference;
    }
    rows.push(...sampled, naive);
  }
  // A sampler's start: constructor, first and second submit (medians of 5, in turn with the baseline).
  currentPhase = 'start';
  const startRuns: Record<string, { constructMs: number; firstSubmitMs: number; secondSubmitMs: number }[]> =
    {
      current: [],
      ...(BASELINE !== null && { baseline: [] }),
    };
  for (let round = 0; round < 5; round++)
    for (const implementation of Object.keys(startRuns) as Implementation[])
      startRuns[implementation]!.push(await callScenario(page, 'firstSubmits', implementation));
  const samplerStart = Object.fromEntries(
    Object.entries(startRuns).map(([implementation, runs]) => [
      implementation,
      {
        constructMs: median(runs.map((r) => r.constructMs)),
        firstSubmitMs: median(runs.map((r) => r.firstSubmitMs)),
        secondSubmitMs: median(runs.map((r) => r.secondSubmitMs)),
      },
    ]),
  );
  console.log(JSON.stringify({ samplerStart }));
  currentPhase = 'finish';
  await callScenario(page, 'finish');
  const result = {
    benchmark: 'sampling',
    command: `node --import tsx bench/sampling.bench.ts ${process.argv.slice(2).join(' ')}`.trim(),
    loadAverage: { start: loadAtStart, end: loadavg() },
    baseline: BASELINE,
    machine: machineDescription(),
    browser: `Chromium ${version} (${CHROMIUM_ARGS.join(' ')})`,
    webglRenderer: renderer,
    resolution: `${WIDTH}×${HEIGHT}`,
    emptyCallbackCpuMs: baseline,
    emptyOtherTasksCpuMsPerCallback: emptyOtherTasksPerCallback,
    method:
      'Same page, same pixels, same run; per source kind three phases of ' +
      `${FRAMES} animation-frame callbacks after a warm-up of the same pipeline (at least ${WARMUP} callbacks and 24 sampled frames). paced: DaylightPipeline.wantsFrame decides, then upload + processFrame (a callback that is not wanted only polls). ` +
      'unpaced: every callback uploads, PatchSampler.submit, poll. video-worker: WorkerPatchSampler, new VideoFrame(video) posted (paced: when wantsFrame). naive: every callback uploads, readPixels of the whole frame, lumbra CPU path (sRGB table, projectPatch, patchStatistics, meanRelativeLuminance). ' +
      "Other tasks: the main thread's RunTask tasks in the phase that hold no animation-frame callback (a worker's replies), less an idle page's per callback. " +
      'Wall: performance.now() around the callback body (cross-origin isolated, 5 µs). CPU: main-thread thread time, trace tdur of FireAnimationFrame, less the median of empty callbacks. ' +
      'Per sampled frame: the phase total / frames sampled. SwiftShader renders on the CPU, on the same 2 vCPUs as the main thread, which inflates every main-thread wall time here.',
    samplerStartWallMs: samplerStart,
    warningsByPhase,
    rows,
  };
  writeFileSync(OUT, `${JSON.stringify(result, null, 2)}\n`);
} finally {
  await harness.close();
}
