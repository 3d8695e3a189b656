/**
 * Per-image CPU time of proposePairs against earlier versions of src/pairs, interleaved in one
 * run on the 19 real pairs' images (the machine's load changes from minute to minute, so only a
 * same-run comparison means anything). Each earlier version is a scratch copy in a folder
 * src/pairsBaseline… (never committed), named by the folder:
 *   mkdir -p src/pairsBaseline && git archive REV src/pairs | tar -x --strip-components=2 -C src/pairsBaseline
 *   mkdir -p src/pairsBaseline-single && git archive REV2 src/pairs | tar -x … -C src/pairsBaseline-single
 *   node --import tsx bench/auto/speed.ts [reps] [--blocked] [--only NAME]
 * Prints medians of process.cpuUsage (user + system) and of wall time per call, and each version's
 * median CPU over the current one's. Without such a folder only the current version is timed.
 */
import { existsSync, readdirSync } from 'node:fs';
import { loadavg } from 'node:os';
import type { proposePairs as ProposePairs } from '../../src/pairs/proposePairs.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { loadPairs } from '../real-shadows/realShadows.js';

// --only NAME (a folder's name, or current): time that version alone in this process. The
// versions of one run share the caches, and each leaves them holding its own buffers (about 10 MB
// of scratch a version), so a version timed alone, as the app's worker runs it, costs less than
// one timed between others; run --only for each version in turn, alternating, to compare them so.
const onlyAt = process.argv.indexOf('--only');
const only = onlyAt >= 0 ? process.argv[onlyAt + 1] : undefined;
const srcDir = new URL('../../src/', import.meta.url);
const runs: Record<string, typeof ProposePairs> = {};
for (const dir of readdirSync(srcDir)
  .filter((d) => d.startsWith('pairsBaseline') && (only === undefined || d === only))
  .sort()) {
  const entry = new URL(`${dir}/proposePairs.ts`, srcDir);
  if (!existsSync(entry)) continue;
  runs[dir] = ((await import(entry.href)) as { proposePairs: typeof ProposePairs }).proposePairs;
}
if (only === undefined || only === 'current') runs.current = proposePairs;

const reps = Number(process.argv[2] ?? 5);
// --blocked: each version runs the 19 images in a block of its own (versions alternating block by
// block) instead of alternating call by call, so a call finds the caches as the same version's
// previous call left them, as in the app's worker, where one version runs alone.
const blocked = process.argv.includes('--blocked');
const loadBefore = loadavg()[0]!;
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[xs.length >> 1]!;
const pairs = await loadPairs();
const cpu: Record<string, number[]> = {};
const wall: Record<string, number[]> = {};
for (const name of Object.keys(runs)) {
  cpu[name] = [];
  wall[name] = [];
}
for (const pair of pairs) for (const f of Object.values(runs)) f({ image: pair.shadow }); // warm-up
const timeCall = (name: string, f: typeof ProposePairs, pair: (typeof pairs)[number]) => {
  const c0 = process.cpuUsage();
  const t0 = performance.now();
  f({ image: pair.shadow });
  wall[name]!.push(performance.now() - t0);
  const c = process.cpuUsage(c0);
  cpu[name]!.push((c.user + c.system) / 1000);
};
for (let r = 0; r < reps; r++) {
  if (blocked) {
    for (const [name, f] of Object.entries(runs)) for (const pair of pairs) timeCall(name, f, pair);
  } else {
    for (const pair of pairs) for (const [name, f] of Object.entries(runs)) timeCall(name, f, pair);
  }
}
const currentCpu = median(cpu.current ?? Object.values(cpu)[0]!);
console.log(
  `${blocked ? 'blocked (each version 19 images at a time)' : 'interleaved call by call'}, load average ${loadBefore.toFixed(1)} before, ${loadavg()[0]!.toFixed(1)} after`,
);
for (const name of Object.keys(runs))
  console.log(
    `${name}: median CPU ${median(cpu[name]!).toFixed(1)} ms, median wall ${median(wall[name]!).toFixed(1)} ms (${cpu[name]!.length} runs), CPU ratio to current ${(median(cpu[name]!) / currentCpu).toFixed(2)}`,
  );
