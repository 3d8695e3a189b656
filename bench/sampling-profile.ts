/**
 * Where the sampler's main-thread time goes (issue 15): for one source kind, the GL calls per
 * callback by name (the page wraps the context's methods for a phase), and a V8 CPU profile
 * (CDP Profiler, 25 µs sampling) of paced and unpaced phases, its self time summed by function
 * (a WebGL call shows as its own name) and the inclusive time of the sampler's own functions.
 * A diagnostic, not a benchmark: the profiler's own overhead inflates every figure; compare the
 * shares, and bench/sampling.bench.ts for the cost.
 *
 *   node --import tsx bench/sampling-profile.ts [--kind xr-texture] [--frames 150] [--baseline REF]
 *
 * `--baseline REF`: the GL calls of git revision REF's sampler are counted beside this tree's.
 */
import { startBrowserHarness } from '../test/browser/harness.js';
import { fixtureSamplingArgs } from './sampling/fixtureArgs.js';
import { exportBaseline } from './sampling/baselineTree.js';
import { callScenario } from './sampling/pageScenario.js';

const arg = (name: string, fallback: string): string => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1]! : fallback;
};
const KIND = arg('--kind', 'xr-texture');
const FRAMES = Number(arg('--frames', '150'));
const BASELINE = process.argv.includes('--baseline') ? exportBaseline(arg('--baseline', 'main')) : null;
const WIDTH = 1280,
  HEIGHT = 720;

interface ProfileNode {
  id: number;
  callFrame: { functionName: string; url: string; lineNumber: number };
  children?: number[];
}
interface Profile {
  nodes: ProfileNode[];
  samples: number[];
  timeDeltas: number[];
}

/** Self ms by function name, and inclusive ms of the functions of files under src/gpu. */
function summarise(profile: Profile, callbacks: number): void {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map<number, number>();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const self = new Map<string, number>();
  const inclusive = new Map<string, number>();
  const name = (n: ProfileNode): string => {
    const file = n.callFrame.url.split('/').pop()?.split('?')[0] ?? '';
    return file
      ? `${n.callFrame.functionName || '(anonymous)'} ${file}:${n.callFrame.lineNumber + 1}`
      : n.callFrame.functionName;
  };
  let inCallbacks = 0;
  for (let i = 0; i < profile.samples.length; i++) {
    const dtMs = (profile.timeDeltas[i + 1] ?? 0) / 1000;
    let node = byId.get(profile.samples[i]!)!;
    const leaf = name(node);
    if (['(idle)', '(program)', '(garbage collector)'].includes(node.callFrame.functionName)) {
      self.set(leaf, (self.get(leaf) ?? 0) + dtMs);
      continue;
    }
    const seen = new Set<string>();
    let inside = false;
    for (;;) {
      const key = name(node);
      // The animation-frame callbacks of the phase (animationLoop's tick), not its set-up.
      if (node.callFrame.url.includes('samplingPage.ts') && node.callFrame.functionName === 'tick')
        inside = true;
      if (node.callFrame.url.includes('/src/')) seen.add(key);
      const p = parent.get(node.id);
      if (p === undefined) break;
      node = byId.get(p)!;
    }
    if (inside) {
      inCallbacks += dtMs;
      for (const key of seen) inclusive.set(key, (inclusive.get(key) ?? 0) + dtMs);
      self.set(leaf, (self.get(leaf) ?? 0) + dtMs);
    }
  }
  const top = (m: Map<string, number>, n: number): string =>
    [...m.entries()]
      .sort((a, b) => b[1] - a[1])
      .slice(0, n)
      .map(([k, v]) => `  ${((1000 * v) / callbacks).toFixed(1).padStart(7)} µs/callback  ${k}`)
      .join('\n');
  console.log(`in the page's callbacks: ${((1000 * inCallbacks) / callbacks).toFixed(1)} µs/callback`);
  console.log('self time (JS and WebGL calls):');
  console.log(top(self, 25));
  console.log('inclusive, src/:');
  console.log(top(inclusive, 25));
}

const harness = await startBrowserHarness();
try {
  const page = await harness.openPage('/bench/sampling/samplingPage.html');
  const args = fixtureSamplingArgs(WIDTH, HEIGHT);
  await callScenario(page, 'prepare', args);
  if (BASELINE !== null) {
    await callScenario(page, 'loadBaseline', BASELINE.url);
    for (const mode of ['unpaced', 'paced'] as const) {
      const counts = await callScenario<{ perCallback: Record<string, number>; sampled: number }>(
        page,
        'countGlCalls',
        KIND,
        mode,
        40,
        'baseline',
      );
      const total = Object.values(counts.perCallback).reduce((a, b) => a + b, 0);
      console.log(
        `\n== baseline ${BASELINE.commit}, ${KIND} ${mode}: GL calls per callback ${total.toFixed(1)} (${counts.sampled}/40 sampled)`,
      );
    }
  }
  for (const mode of ['unpaced', 'paced'] as const) {
    const counts = await callScenario<{ perCallback: Record<string, number>; sampled: number }>(
      page,
      'countGlCalls',
      KIND,
      mode,
      40,
    );
    const total = Object.values(counts.perCallback).reduce((a, b) => a + b, 0);
    console.log(
      `\n== ${KIND} ${mode}: GL calls per callback ${total.toFixed(1)} (${counts.sampled}/40 sampled)`,
    );
    console.log(
      Object.entries(counts.perCallback)
        .sort((a, b) => b[1] - a[1])
        .map(([k, v]) => `${k} ${v.toFixed(1)}`)
        .join(', '),
    );
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 25 });
    await callScenario(page, 'runPhase', KIND, mode, 10, 'warm-up');
    await cdp.send('Profiler.start');
    await callScenario(page, 'runPhase', KIND, mode, FRAMES, 'profile');
    const { profile } = (await cdp.send('Profiler.stop')) as { profile: Profile };
    await cdp.detach();
    summarise(profile, FRAMES);
  }
  await callScenario(page, 'finish');
} finally {
  await harness.close();
}
