/**
 * Auto's cost to the page's thread, per frame (issue 10's goal: ≤ 1 ms): the app's way (AutoPairs
 * watching each estimate, proposals made in the worker: app/src/auto) against the naive way (the
 * same proposals on the page's thread), at the same rate of proposals, same page, same run, on the
 * bundled sample's frames (480 × 270). bench/autoLive/autoLivePage.ts says what each way does.
 *
 * Main-thread CPU time comes from a Chromium trace: the thread time (`tdur`) of every top-level
 * task on the page's main thread during the phase (the animation-frame callbacks and the worker's
 * replies alike), less that of a phase of empty callbacks of the same length, divided by its frames.
 * Rounds interleave the ways; medians over rounds.
 *
 *   node --import tsx bench/autoLive.bench.ts [--frames N] [--rounds R]     (make bench-auto-live)
 *
 * Writes bench/results/auto-live.json.
 */
import { writeFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { startBrowserHarness, type BrowserHarness } from '../test/browser/harness.js';
import type { AutoLivePhase } from './autoLive/autoLivePage.js';
import { machineDescription, median } from './benchTools.js';
import { callScenario, type TraceEvent } from './sampling/pageScenario.js';

const arg = (name: string, fallback: number): number => {
  const i = process.argv.indexOf(name);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const FRAMES = arg('--frames', 240);
const ROUNDS = arg('--rounds', 3);

/** Runs `phase` under a trace: its result and the main thread's CPU ms in top-level tasks. */
async function traced<T>(
  harness: BrowserHarness,
  page: Page,
  phase: () => Promise<T>,
): Promise<{ result: T; cpuMs: number }> {
  await harness.browser.startTracing(page, { categories: ['devtools.timeline', 'toplevel'] });
  const result = await phase();
  const buffer = await harness.browser.stopTracing();
  const { traceEvents } = JSON.parse(buffer.toString('utf8')) as { traceEvents: TraceEvent[] };
  const main = new Set(
    traceEvents
      .filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
      .map((e) => `${e.pid}:${e.tid}`),
  );
  const onMain = (e: TraceEvent) => main.has(`${e.pid}:${e.tid}`);
  // The phase: from its first labelled callback to its last.
  const stamps = traceEvents.filter((e) => e.name === 'TimeStamp' && onMain(e)).map((e) => e.ts);
  const start = Math.min(...stamps);
  const end = Math.max(...stamps);
  const tasks = traceEvents.filter(
    (e) =>
      e.name === 'ThreadControllerImpl::RunTask' &&
      e.ph === 'X' &&
      onMain(e) &&
      e.tdur !== undefined &&
      e.ts >= start - 20_000 &&
      e.ts <= end,
  );
  return { result, cpuMs: tasks.reduce((sum, e) => sum + e.tdur!, 0) / 1000 };
}

const harness = await startBrowserHarness();
try {
  const page = await harness.openPage('/bench/autoLive/autoLivePage.html');
  const size = await callScenario<{ width: number; height: number }>(page, 'prepare', 12);
  // Warm-up: the worker's and the page's JIT.
  await callScenario(page, 'runWorker', 60);
  await callScenario(page, 'runNaive', 20, 10);
  const rounds: {
    workerMs: number;
    naiveMs: number;
    emptyMs: number;
    proposals: number;
    everyFrames: number;
    perProposalMs: number[];
    workerOwnMs: number[];
    workerMaxCallbackMs: number;
    naiveMaxCallbackMs: number;
    statuses: string[];
  }[] = [];
  for (let r = 0; r < ROUNDS; r++) {
    const empty = await traced(harness, page, () => callScenario<AutoLivePhase>(page, 'runEmpty', FRAMES));
    const worker = await traced(harness, page, () => callScenario<AutoLivePhase>(page, 'runWorker', FRAMES));
    // The naive way proposes as often as the worker way managed to.
    const everyFrames = Math.max(1, Math.round(FRAMES / Math.max(1, worker.result.proposals)));
    const naive = await traced(harness, page, () =>
      callScenario<AutoLivePhase>(page, 'runNaive', FRAMES, everyFrames),
    );
    rounds.push({
      workerMs: (worker.cpuMs - empty.cpuMs) / FRAMES,
      naiveMs: (naive.cpuMs - empty.cpuMs) / FRAMES,
      emptyMs: empty.cpuMs / FRAMES,
      proposals: worker.result.proposals,
      everyFrames,
      perProposalMs: worker.result.totalMs,
      workerOwnMs: worker.result.workerMs,
      workerMaxCallbackMs: Math.max(...worker.result.callbackMs),
      naiveMaxCallbackMs: Math.max(...naive.result.callbackMs),
      statuses: naive.result.statuses,
    });
    console.log(
      `round ${r + 1}: worker ${rounds.at(-1)!.workerMs.toFixed(3)} ms/frame, naive ${rounds.at(-1)!.naiveMs.toFixed(3)} ms/frame (${worker.result.proposals} proposals in ${FRAMES} frames)`,
    );
  }
  await callScenario(page, 'finish');
  const workerMs = median(rounds.map((r) => r.workerMs));
  const naiveMs = median(rounds.map((r) => r.naiveMs));
  const out = {
    machine: `${machineDescription()}; ${harness.browser.version()} headless`,
    frame: size,
    frames: FRAMES,
    rounds: ROUNDS,
    main_thread_ms_per_frame: {
      app_worker: workerMs,
      naive_main_thread: naiveMs,
      ratio_naive_over_app: naiveMs / workerMs,
    },
    worst_callback_ms: {
      app_worker: median(rounds.map((r) => r.workerMaxCallbackMs)),
      naive_main_thread: median(rounds.map((r) => r.naiveMaxCallbackMs)),
    },
    proposal_ms: {
      request_to_result_median: median(rounds.flatMap((r) => r.perProposalMs)),
      in_worker_median: median(rounds.flatMap((r) => r.workerOwnMs)),
    },
    proposals_per_round: rounds.map((r) => r.proposals),
    rounds_detail: rounds,
  };
  writeFileSync(new URL('./results/auto-live.json', import.meta.url), `${JSON.stringify(out, null, 2)}\n`);
  console.log(
    JSON.stringify(out.main_thread_ms_per_frame),
    JSON.stringify(out.worst_callback_ms),
    JSON.stringify(out.proposal_ms),
  );
} finally {
  await harness.close();
}
