/**
 * The main-thread CPU of each stage of one XR-texture submit (bench/sampling/stageCosts.ts):
 * per stage, `--callbacks` animation-frame callbacks each running the stage `--repeats` times;
 * CPU = the callback's thread time in a Chromium trace (`tdur` of FireAnimationFrame), median
 * over the stage's callbacks, less the empty stage's median, over the repeats. A diagnostic to
 * find what dominates (bench/sampling.bench.ts gives the cost a frame); prints µs per call.
 *
 *   node --import tsx bench/sampling-stages.ts [--repeats 40] [--callbacks 15] [--stages a,b]
 */
import { loadavg } from 'node:os';
import { median } from './benchTools.js';
import { startBrowserHarness } from '../test/browser/harness.js';
import { fixtureSamplingArgs } from './sampling/fixtureArgs.js';
import { callScenario, type TraceEvent } from './sampling/pageScenario.js';

const arg = (name: string, fallback: string): string => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1]! : fallback;
};
const REPEATS = Number(arg('--repeats', '40'));
const CALLBACKS = Number(arg('--callbacks', '15'));
const STAGES = arg(
  '--stages',
  'empty,gl:activeTexture,gl:bindFramebuffer,gl:useProgram,gl:disable,js:project,js:writeParams,gl:bindState,gl:uploadParams,gl:runFrame,gl:issueReadback,gl:isReady,submit,submit+poll',
).split(',');

const load = loadavg();
const harness = await startBrowserHarness();
try {
  const page = await harness.openPage('/bench/sampling/samplingPage.html');
  await harness.browser.startTracing(page, { categories: ['devtools.timeline', 'toplevel'] });
  const stages = ['empty', ...STAGES.filter((s) => s !== 'empty')];
  const ran = await callScenario<string[]>(
    page,
    'stageCosts',
    fixtureSamplingArgs(1280, 720),
    REPEATS,
    CALLBACKS,
    stages,
  );
  const buffer = await harness.browser.stopTracing();
  const { traceEvents } = JSON.parse(buffer.toString('utf8')) as { traceEvents: TraceEvent[] };
  const main = new Set(
    traceEvents
      .filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
      .map((e) => `${e.pid}:${e.tid}`),
  );
  const frames = traceEvents.filter(
    (e) =>
      e.name === 'FireAnimationFrame' &&
      e.ph === 'X' &&
      e.tdur !== undefined &&
      main.has(`${e.pid}:${e.tid}`),
  );
  const cpuOf = (name: string): number[] =>
    traceEvents
      .filter((e) => e.name === 'TimeStamp' && e.args?.data?.message === `stage:${name}`)
      .map((stamp) =>
        frames.find((f) => f.tid === stamp.tid && stamp.ts >= f.ts && stamp.ts <= f.ts + f.dur!),
      )
      .filter((f) => f !== undefined)
      .map((f) => f.tdur! / 1000);
  const empty = median(cpuOf('empty'));
  console.log(
    `load ${load.map((l) => l.toFixed(1)).join(' ')}; empty callback ${(1000 * empty).toFixed(0)} µs CPU`,
  );
  for (const name of ran) {
    if (name === 'empty') continue;
    const cpu = cpuOf(name);
    const perCallUs = (1000 * (median(cpu) - empty)) / REPEATS;
    const meanUs = (1000 * (cpu.reduce((a, b) => a + b, 0) / cpu.length - empty)) / REPEATS;
    console.log(
      `${name.padEnd(20)} ${perCallUs.toFixed(2).padStart(8)} µs CPU a call, median (mean ${meanUs.toFixed(1)}; ${cpu.length} callbacks)`,
    );
  }
  console.log(
    `load at the end ${loadavg()
      .map((l) => l.toFixed(1))
      .join(' ')}`,
  );
} finally {
  await harness.close();
}
