/**
 * The fusion of automatic pairs with and without its two terms (fusionVariants.ts: the regions'
 * correlated texture variance, src/estimate/textureVariance.ts, and the proposals' confidence), on
 * three sets, each proposed once and fused four ways:
 * - the 19 shared real pairs (the real-shadows protocol, as `make bench-auto`: mean ΔE00 of the
 *   Eq. 15 shadow, all proposals fused);
 * - the committed Mitsuba stills and the sample (every 5th frame), "auto, V from planes"
 *   (recordings.ts), next to the tapped patches with the recordings' V;
 * - the held-out stills (bench/scenes/heldout_stills.py → bench/auto/heldout/), rendered after the
 *   method was fixed and not used to set anything.
 * Writes bench/results/auto-fusion.json.
 *   node --import tsx bench/auto/fusionAblation.ts
 */
import { existsSync, mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join } from 'node:path';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import { proposalsPairInputs } from '../../src/pairs/pairInputs.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import { machineDescription, median } from '../benchTools.js';
import { eq15FullShadowRatio, loadPairs, scoreRatio, SUN_45 } from '../real-shadows/realShadows.js';
import { FUSION_VARIANTS, fusionVariant } from './fusionVariants.js';
import { scoreRecording, type FrameScore } from './recordings.js';

const load0 = loadavg()[0]!;
const mean = (xs: readonly number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
const pct = (x: number | null | undefined) =>
  x === null || x === undefined ? '—' : `${(100 * x).toFixed(1)} %`;

// --- the 19 real pairs ---------------------------------------------------------------------------
const realPairs = await loadPairs();
const real = realPairs.map((pair) => {
  const result = proposePairs({ image: pair.shadow });
  const inputs = result.status === 'ok' ? proposalsPairInputs(result, pair.shadow) : [];
  const scores = Object.fromEntries(
    FUSION_VARIANTS.map((v) => {
      if (inputs.length === 0) return [v, scoreRatio(pair, null).meanDeltaE00];
      const e = estimateDaylight({
        pairs: fusionVariant(inputs, v),
        sunDirectionWorld: SUN_45,
        frameMeanLuminance: meanRelativeLuminance(pair.shadow),
      });
      const ratio = e.hasEstimate ? eq15FullShadowRatio(e.sunIrradiance, e.skyIrradiance, SUN_45[1]) : null;
      return [v, scoreRatio(pair, ratio).meanDeltaE00];
    }),
  );
  return { id: pair.spec.id, proposals: inputs.length, scores };
});
console.log(`## Fusion variants (${machineDescription()}, load average ${load0.toFixed(1)})\n`);
console.log('### 19 shared real pairs: mean (median) ΔE00, all proposals fused\n');
console.log(
  `| pair | proposals | ${FUSION_VARIANTS.join(' | ')} |\n|---|---:|${FUSION_VARIANTS.map(() => '---:').join('|')}|`,
);
for (const r of real)
  console.log(
    `| ${r.id} | ${r.proposals} | ${FUSION_VARIANTS.map((v) => r.scores[v]!.toFixed(2)).join(' | ')} |`,
  );
const realSummary = Object.fromEntries(
  FUSION_VARIANTS.map((v) => {
    const xs = real.map((r) => r.scores[v]!);
    return [v, { mean: mean(xs), median: median(xs) }];
  }),
);
console.log(
  `| **mean (median)** | | ${FUSION_VARIANTS.map((v) => `**${realSummary[v]!.mean.toFixed(2)}** (${realSummary[v]!.median.toFixed(2)})`).join(' | ')} |`,
);

// --- rendered: the committed stills, the sample, the held-out stills ------------------------------
const heldoutRoot = 'bench/auto/heldout';
const heldout = existsSync(heldoutRoot) ? readdirSync(heldoutRoot).sort() : [];
const sets: [string, Promise<FrameScore[]>][] = [
  ['canopy-asphalt-z40', scoreRecording('test/fixtures/scenes/canopy-asphalt-z40', 'canopy-asphalt-z40')],
  ['slope-grass-z25', scoreRecording('test/fixtures/scenes/slope-grass-z25', 'slope-grass-z25')],
  ['wall-paving-z55', scoreRecording('test/fixtures/scenes/wall-paving-z55', 'wall-paving-z55')],
  ['sample', scoreRecording('examples/sample-recording', 'sample', 5)],
  ...heldout.map((n): [string, Promise<FrameScore[]>] => [
    n,
    scoreRecording(join(heldoutRoot, n), n, 1, join(heldoutRoot, n, 'mask.png')),
  ]),
];
const rendered: Record<string, unknown> = {};
const header = `| recording | frames | auto status, planes | tapped (recording V) | tapped, V from planes | ${FUSION_VARIANTS.map((v) => `auto, ${v}`).join(' | ')} | auto ÷ tapped (this) |`;
const rule = `|---|---:|---|---:|---:|${FUSION_VARIANTS.map(() => '---:').join('|')}|---:|`;
let printedHeldout = false;
console.log(
  '\n### Rendered: E⊥sun/E⊥sky error, worst channel, median over frames; auto with V from planes\n',
);
console.log(header + '\n' + rule);
for (const [name, promise] of sets) {
  const frames = await promise;
  const groups =
    name === 'sample'
      ? ([
          ['sample (sunny frames)', frames.filter((f) => f.cloudCover === 0)],
          ['sample (cloud over the sun)', frames.filter((f) => f.cloudCover > 0)],
        ] as const)
      : ([[name, frames]] as const);
  for (const [key, list] of groups) {
    if (heldout.includes(name) && !printedHeldout) {
      console.log(`\n**held-out stills** (bench/auto/heldout)\n\n${header}\n${rule}`);
      printedHeldout = true;
    }
    const med = (xs: (number | null)[]) => {
      const ok = xs.filter((x): x is number => x !== null);
      return ok.length ? median(ok) : null;
    };
    const statuses = [...new Set(list.map((r) => r.autoPlanesStatus))].map(
      (s) => `${s} ×${list.filter((r) => r.autoPlanesStatus === s).length}`,
    );
    const tapped = med(list.map((r) => r.tapped));
    const byFusion = Object.fromEntries(
      FUSION_VARIANTS.map((v) => [v, med(list.map((r) => r.autoVPlanesByFusion[v]))]),
    );
    const mine = byFusion['texture + confidence'];
    rendered[key] = {
      frames: list.length,
      statuses,
      tapped,
      tappedVPlanes: med(list.map((r) => r.tappedVPlanes)),
      autoVPlanesByFusion: byFusion,
      heldout: heldout.includes(name),
      perFrame: list.map((r) => ({
        frame: r.frame,
        status: r.autoPlanesStatus,
        tapped: r.tapped,
        byFusion: r.autoVPlanesByFusion,
        planesV: r.autoPlanesV,
      })),
    };
    console.log(
      `| ${key} | ${list.length} | ${statuses.join(', ')} | ${pct(tapped)} | ${pct(med(list.map((r) => r.tappedVPlanes)))} | ${FUSION_VARIANTS.map((v) => pct(byFusion[v])).join(' | ')} | ${mine !== null && mine !== undefined && tapped ? `${(mine / tapped).toFixed(1)}×` : '—'} |`,
    );
  }
}
// The held-out stills together: per variant the mean and median error, how many are within 2×
// the tapped error (the goal), and the same over the stills with more than one pair (where the
// fusion has something to weigh).
type RenderedEntry = {
  tapped: number | null;
  autoVPlanesByFusion: Record<string, number | null>;
  heldout: boolean;
  perFrame: { planesV: unknown[] }[];
};
const held = Object.values(rendered as Record<string, RenderedEntry>).filter((r) => r.heldout);
const heldoutSummary = Object.fromEntries(
  FUSION_VARIANTS.map((v) => {
    const scored = held.filter((r) => r.autoVPlanesByFusion[v] !== null && r.tapped !== null);
    const errors = scored.map((r) => r.autoVPlanesByFusion[v]!);
    const multi = scored
      .filter((r) => r.perFrame[0]!.planesV.length > 1)
      .map((r) => r.autoVPlanesByFusion[v]!);
    return [
      v,
      {
        stills: scored.length,
        mean: errors.length ? mean(errors) : null,
        median: errors.length ? median(errors) : null,
        within2xTapped: scored.filter((r) => r.autoVPlanesByFusion[v]! <= 2 * r.tapped!).length,
        multiPairStills: multi.length,
        multiPairMean: multi.length ? mean(multi) : null,
      },
    ];
  }),
);
if (held.length > 0) {
  console.log(
    `
| held-out stills (${held.length}) | ${FUSION_VARIANTS.join(' | ')} |
|---|${FUSION_VARIANTS.map(() => '---:').join('|')}|`,
  );
  const row = (label: string, cell: (s: (typeof heldoutSummary)[string]) => string) =>
    console.log(`| ${label} | ${FUSION_VARIANTS.map((v) => cell(heldoutSummary[v]!)).join(' | ')} |`);
  row('mean error', (s) => pct(s.mean));
  row('median error', (s) => pct(s.median));
  row('within 2× tapped', (s) => `${s.within2xTapped} of ${s.stills}`);
  row('mean error, stills with ≥ 2 pairs', (s) => `${pct(s.multiPairMean)} (${s.multiPairStills})`);
}
mkdirSync('bench/results', { recursive: true });
writeFileSync(
  'bench/results/auto-fusion.json',
  JSON.stringify(
    {
      command: 'node --import tsx bench/auto/fusionAblation.ts',
      machine: machineDescription(),
      loadAverage1m: load0,
      variants: FUSION_VARIANTS,
      realPairs: real,
      realSummary,
      rendered,
      heldoutSummary,
    },
    null,
    2,
  ) + '\n',
);
