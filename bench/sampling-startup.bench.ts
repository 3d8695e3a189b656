/**
 * Page load → first estimate, and what it is made of: the app built as a static site
 * (app/build.ts, what a phone loads), served by Vite's preview server, opened cold (a fresh
 * browser context: no cache) at phone size (412 × 915) in Debian's chromium on SwiftShader, once
 * per round. The page marks each step of its start (app/src/startupMarks.ts); the navigation and
 * resource timings say when the page, its script, the recording and its frames arrived.
 *
 *   node --import tsx bench/sampling-startup.bench.ts [--rounds N] [--trace FILE] [--baseline REF]
 *
 * `--baseline REF`: REF's whole tree is exported under tmp/ and its site built as well; each round
 * opens both, in turn (the order swapped each round), and the summary gives both.
 *
 * `--trace FILE`: round 0 runs under a Chromium trace (renderer and GPU process), written to FILE,
 * and the busiest slices of the GPU process's main thread and the page's main thread before the
 * first estimate are printed (what the start waits for).
 *
 * Writes bench/results/sampling-startup.json. Goal (issue 15): first estimate ≤ 2 s after load.
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { preview } from 'vite';
import { buildApp } from '../app/build.js';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../test/browser/harness.js';
import { machineDescription, median } from './benchTools.js';
import { type TraceEvent } from './sampling/pageScenario.js';

const roundsArg = process.argv.indexOf('--rounds');
const ROUNDS = roundsArg > 0 ? Number(process.argv[roundsArg + 1]) : 5;
const traceArg = process.argv.indexOf('--trace');
const TRACE_FILE = traceArg > 0 ? process.argv[traceArg + 1]! : null;
const baselineArg = process.argv.indexOf('--baseline');
/** `--baseline REF`: git revision REF's site built too and opened in turn with this tree's. */
const BASELINE_REF = baselineArg > 0 ? process.argv[baselineArg + 1]! : null;
const LOAD_AT_START = loadavg();
const VIEWPORT = { width: 412, height: 915 };
const SUB_PATH = '/lumbra/';

interface RoundTimings {
  /** ms after navigation start. */
  steps: Record<string, number>;
  /** The navigation's own timings, ms after navigation start. */
  responseEnd: number;
  domContentLoaded: number;
  loadEvent: number;
  /** Resources fetched before the first estimate: name → [start, end] ms. */
  script: [number, number] | null;
  manifest: [number, number] | null;
  framesBeforeEstimate: number;
  firstFrameFetch: [number, number] | null;
  /** Shader programs three.js had compiled when the first estimate came. */
  programs: number;
  /** Chromium console warnings seen during the round. */
  warnings: string[];
}

/**
 * Read in the page once the first estimate is in. No named helpers inside: tsx would wrap them in
 * `__name`, which the page lacks (and the site's policy forbids evaluating strings).
 */
function pageTimings(): Omit<RoundTimings, 'warnings'> {
  const steps: Record<string, number> = {};
  for (const m of performance.getEntriesByType('mark'))
    if (m.name.startsWith('lumbra:')) steps[m.name.slice(7)] = m.startTime;
  const nav = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming;
  const estimateAt = steps['first-estimate']!;
  const resources = performance.getEntriesByType('resource') as PerformanceResourceTiming[];
  const frames = resources.filter((r) => r.name.includes('/frames/'));
  const script = resources.find((r) => r.initiatorType === 'script' && r.name.endsWith('.js'));
  const manifest = resources.find((r) => r.name.endsWith('recording.json'));
  return {
    steps,
    responseEnd: nav.responseEnd,
    domContentLoaded: nav.domContentLoadedEventEnd,
    loadEvent: nav.loadEventEnd,
    script: script ? [script.startTime, script.responseEnd] : null,
    manifest: manifest ? [manifest.startTime, manifest.responseEnd] : null,
    framesBeforeEstimate: frames.filter((r) => r.responseEnd <= estimateAt).length,
    firstFrameFetch: frames[0] ? [frames[0].startTime, frames[0].responseEnd] : null,
    programs: (window as unknown as { lumbra: { stats(): { programs: number } } }).lumbra.stats().programs,
  };
}

/**
 * Prints, for the GPU process's main thread and the page's main thread, the slices' total
 * duration by name (the longest nested ones are what a thread spent its time in) from the
 * navigation to the first estimate (the user-timing mark).
 */
function summariseTrace(text: string): void {
  const { traceEvents } = JSON.parse(text) as { traceEvents: TraceEvent[] };
  const threadName = new Map<string, string>();
  for (const e of traceEvents)
    if (e.ph === 'M' && e.name === 'thread_name') threadName.set(`${e.pid}:${e.tid}`, e.args?.name ?? '');
  const mark = (name: string): number | undefined =>
    traceEvents.find((e) => e.name === name && (e.ph === 'R' || e.ph === 'I' || e.ph === 'n' || e.ph === 'b'))
      ?.ts;
  const estimateTs = mark('lumbra:first-estimate') ?? Infinity;
  const startTs = Math.min(...traceEvents.filter((e) => e.ph === 'X').map((e) => e.ts));
  for (const thread of ['CrGpuMain', 'CrRendererMain']) {
    const byName = new Map<string, { ms: number; n: number }>();
    for (const e of traceEvents) {
      if (e.ph !== 'X' || e.dur === undefined || threadName.get(`${e.pid}:${e.tid}`) !== thread) continue;
      if (e.ts > estimateTs) continue;
      const entry = byName.get(e.name) ?? { ms: 0, n: 0 };
      entry.ms += e.dur / 1000;
      entry.n++;
      byName.set(e.name, entry);
    }
    const top = [...byName.entries()].sort((a, b) => b[1].ms - a[1].ms).slice(0, 14);
    console.log(`${thread}, navigation → first estimate (${((estimateTs - startTs) / 1000).toFixed(0)} ms):`);
    for (const [name, { ms, n }] of top) console.log(`  ${ms.toFixed(0).padStart(6)} ms  ${n}×  ${name}`);
  }
}

/** One build of the site: this tree's, or a baseline's (`--baseline REF`). */
interface Site {
  name: string;
  out: string;
  port: number;
  rounds: RoundTimings[];
}

/**
 * `git archive` of REF's whole tree under tmp/ (ignored by git), node_modules linked to this
 * tree's, so that its app/build.ts builds REF's site with the same tools.
 */
function exportRepository(ref: string): { root: string; commit: string } {
  const here = fileURLToPath(new URL('../', import.meta.url));
  const commit = execFileSync('git', ['rev-parse', '--short', ref], { cwd: here, encoding: 'utf8' }).trim();
  const root = join(here, `tmp/startup-baseline-${commit}`);
  if (!existsSync(join(root, 'app/build.ts'))) {
    mkdirSync(root, { recursive: true });
    execFileSync('sh', ['-c', `git archive ${commit} | tar -x -C ${root}`], { cwd: here });
  }
  if (!existsSync(join(root, 'node_modules')))
    symlinkSync(join(here, 'node_modules'), join(root, 'node_modules'));
  return { root, commit };
}

const dir = mkdtempSync(join(tmpdir(), 'lumbra-startup-'));
const sites: Site[] = [];
let version: string;
try {
  const servers: { httpServer: import('node:http').Server }[] = [];
  const serve = async (name: string, out: string): Promise<void> => {
    const server = await preview({
      configFile: false,
      root: dir,
      logLevel: 'error',
      base: SUB_PATH,
      build: { outDir: out },
      preview: { host: '127.0.0.1', port: 0, strictPort: false },
    });
    servers.push(server as unknown as { httpServer: import('node:http').Server });
    const address = server.httpServer.address();
    if (!address || typeof address === 'string') throw new Error('the preview server has no TCP address');
    sites.push({ name, out, port: address.port, rounds: [] });
  };
  await serve('current', await buildApp(join(dir, 'site')));
  if (BASELINE_REF !== null) {
    const { root, commit } = exportRepository(BASELINE_REF);
    const baselineBuild = (await import(pathToFileURL(join(root, 'app/build.ts')).href)) as {
      buildApp(outDir: string): Promise<string>;
    };
    await serve(`baseline ${commit}`, await baselineBuild.buildApp(join(dir, 'site-baseline')));
  }
  const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
  version = browser.version();
  try {
    for (let round = 0; round < ROUNDS; round++) {
      // In turn, the order swapped each round, so that both builds see the same load.
      const order = round % 2 === 0 ? sites : [...sites].reverse();
      for (const site of order) {
        const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1 });
        const page = await context.newPage();
        const warnings: string[] = [];
        page.on('console', (m) => {
          if (m.type() === 'warning' || m.type() === 'error') warnings.push(m.text());
        });
        const tracing = TRACE_FILE !== null && round === 0 && site === sites[0];
        if (tracing)
          await browser.startTracing(page, {
            categories: [
              'devtools.timeline',
              'toplevel',
              'gpu',
              'gpu.service',
              'v8.compile',
              'blink.user_timing',
            ],
          });
        await page.goto(`http://127.0.0.1:${site.port}${SUB_PATH}app/index.html`);
        await page.waitForFunction(
          () => performance.getEntriesByName('lumbra:first-estimate').length > 0,
          undefined,
          { timeout: 60_000, polling: 50 },
        );
        // The load event may come after the first estimate: wait for it, so its time is known.
        await page.waitForFunction(
          () =>
            (performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming).loadEventEnd > 0,
        );
        const timings = await page.evaluate(pageTimings);
        if (tracing) {
          const trace = await browser.stopTracing();
          writeFileSync(TRACE_FILE, trace);
          summariseTrace(trace.toString('utf8'));
        }
        site.rounds.push({ ...timings, warnings });
        console.log(
          JSON.stringify({
            site: site.name,
            round,
            ...timings.steps,
            load: timings.loadEvent,
            afterLoad: timings.steps['first-estimate']! - timings.loadEvent,
            manifest: timings.manifest,
            firstFrameFetch: timings.firstFrameFetch,
            programs: timings.programs,
            warnings: warnings.length,
          }),
        );
        await context.close();
      }
    }
  } finally {
    await browser.close();
    for (const server of servers) await new Promise<void>((done) => server.httpServer.close(() => done()));
  }
} finally {
  rmSync(dir, { recursive: true, force: true });
}

/** Medians of one build's rounds. */
function summarise(rounds: RoundTimings[]): Record<string, unknown> {
  const stepNames = Object.keys(rounds[0]!.steps).sort((a, b) => rounds[0]!.steps[a]! - rounds[0]!.steps[b]!);
  const medianOf = (f: (r: RoundTimings) => number): number => median(rounds.map(f));
  return {
    medianMsAfterNavigationStart: Object.fromEntries([
      ['responseEnd', medianOf((r) => r.responseEnd)],
      ['domContentLoaded', medianOf((r) => r.domContentLoaded)],
      ['loadEvent', medianOf((r) => r.loadEvent)],
      ...stepNames.map((name) => [name, medianOf((r) => r.steps[name]!)]),
    ]),
    medianFirstEstimateAfterLoadMs: medianOf((r) => r.steps['first-estimate']! - r.loadEvent),
    firstEstimateAfterLoadMs: rounds.map((r) => r.steps['first-estimate']! - r.loadEvent),
    medianFramesFetchedBeforeEstimate: medianOf((r) => r.framesBeforeEstimate),
    medianPrograms: medianOf((r) => r.programs),
    warnings: rounds.flatMap((r) => r.warnings),
  };
}

const current = summarise(sites[0]!.rounds);
const summary = {
  benchmark: 'sampling-startup',
  command: `node --import tsx bench/sampling-startup.bench.ts ${process.argv.slice(2).join(' ')}`.trim(),
  machine: machineDescription(),
  loadAverage: { start: LOAD_AT_START, end: loadavg() },
  browser: `Chromium ${version} (${CHROMIUM_ARGS.join(' ')})`,
  viewport: VIEWPORT,
  method:
    'The static build (app/build.ts) served by vite preview on 127.0.0.1, each round a fresh browser context (cold cache), the bundled sample, default URL. Times are ms after navigation start (performance.timeOrigin), medians over the rounds; "after load" subtracts the load event end. With --baseline, that revision\'s site is built too and opened in turn with this tree\'s, the order swapped each round.',
  ...current,
  baseline: sites[1] ? { name: sites[1].name, ...summarise(sites[1].rounds) } : null,
  rounds: sites[0]!.rounds,
  baselineRounds: sites[1]?.rounds ?? null,
};
for (const site of sites) {
  const s = summarise(site.rounds);
  console.log(site.name, JSON.stringify(s.medianMsAfterNavigationStart), s.medianFirstEstimateAfterLoadMs);
}
writeFileSync(
  new URL('./results/sampling-startup.json', import.meta.url),
  `${JSON.stringify(summary, null, 2)}\n`,
);
