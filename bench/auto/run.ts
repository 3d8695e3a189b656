/**
 * `make bench-auto` (node --import tsx bench/auto/run.ts): automatic lit/shadow pairs (src/pairs)
 * scored on the 19 shared real pairs by the dataset's protocol (next to the tapped rows of
 * bench/real-shadows), on the Mitsuba stills and on the bundled sample recording; writes
 * bench/results/auto.json and the figure docs/images/auto-pairs.jpg, prints the tables that
 * docs/auto-pairs.md and the README quote.
 *
 * `--decoder jpeg-js` decodes the 19 pairs' JPEGs with jpeg-js instead of libjpeg-turbo (a code or
 * two apart per pixel: bench/auto/decoders.ts), scores only the real pairs and writes
 * bench/results/auto-jpeg-js.json (no figure): how far the method moves on information-free input
 * changes. bench/auto/stability.ts adds ±1 code of noise and a 1-px shift.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import type { Rgb } from '../../src/radiometry/rgb.js';
import { patchStatistics, rectPixelIndices } from '../../src/radiometry/patchStatistics.js';
import { machineDescription, median } from '../benchTools.js';
import { exactTapRatio, shadowOwnRatio } from '../real-shadows/errorBudget.js';
import {
  greyModel,
  lumbraModel,
  noShadowModel,
  plainModel,
  scorePair,
  scoreRatio,
} from '../real-shadows/realShadows.js';
import { autoShadow, maskIoU } from './autoPairs.js';
import { decoderFromArgs, loadPairsDecodedBy } from './decoders.js';
import { writeAutoFigure } from './figure.js';
import { scoreRecording, type FrameScore } from './recordings.js';

const mean = (xs: readonly number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
const f = (x: number, d = 2) => x.toFixed(d);
const load0 = loadavg()[0]!;

// --- the 19 real pairs ---------------------------------------------------------------------------
const decoder = decoderFromArgs(process.argv.slice(2));
const pairs = await loadPairsDecodedBy(decoder);
const rows = pairs.map((pair) => {
  const auto = autoShadow(pair.shadow);
  // The tapped baseline's own cost on the same image: the robust statistics of its two taps.
  const t0 = performance.now();
  for (const r of [pair.spec.lit_patch, pair.spec.shadow_patch]) {
    const [x, y, w, h] = r;
    patchStatistics(pair.shadow, rectPixelIndices(pair.shadow, { x, y, w, h }));
  }
  const tapMs = performance.now() - t0;
  return {
    id: pair.spec.id,
    status: auto.status,
    proposals: auto.proposals.proposals.length,
    confidence: auto.proposals.proposals[0]?.confidence ?? 0,
    autoDeltaE: scoreRatio(pair, auto.ratio).meanDeltaE00,
    autoBestDeltaE: scoreRatio(pair, auto.bestRatio).meanDeltaE00,
    autoRatio: auto.ratio,
    iou: maskIoU(auto.proposals, pair.mask),
    wallMs: auto.wallMs,
    cpuMs: auto.cpuMs,
    tapMs,
    none: scorePair(pair, noShadowModel).meanDeltaE00,
    grey: scorePair(pair, greyModel).meanDeltaE00,
    plain: scorePair(pair, plainModel).meanDeltaE00,
    lumbra: scorePair(pair, lumbraModel).meanDeltaE00,
    exactTap: scoreRatio(pair, exactTapRatio(pair)).meanDeltaE00,
    own: scoreRatio(pair, shadowOwnRatio(pair)).meanDeltaE00,
    ownRatio: shadowOwnRatio(pair),
    figure: { image: pair.shadow, proposals: auto.proposals },
  };
});
const col = (k: keyof (typeof rows)[number]) => rows.map((r) => r[k] as number);
const table: [string, number[]][] = [
  ['no virtual shadow (free image as is)', col('none')],
  ['grey shadow of the right depth (tapped, luminance ratio only)', col('grey')],
  ["the paper's plain per-channel estimate (tapped, patch means)", col('plain')],
  ['lumbra, tapped (robust patch statistics, validity checks)', col('lumbra')],
  ['**lumbra, automatic pairs (no taps; all proposals fused)**', col('autoDeltaE')],
  ['lumbra, automatic pairs, best proposal only', col('autoBestDeltaE')],
  ['*reference, reads the free image: β measured exactly under the shadow tap*', col('exactTap')],
  ["*reference, reads the answer: the real shadow's own ratio over the mask*", col('own')],
];
console.log(
  `\n## Real shadows, 19 pairs (images decoded by ${decoder}; ${machineDescription()}, load average ${f(load0, 1)})\n`,
);
console.log('| shadow model | mean ΔE00 | median ΔE00 |\n|---|---:|---:|');
for (const [name, v] of table) console.log(`| ${name} | ${f(mean(v))} | ${f(median(v))} |`);
const refused = rows.filter((r) => !r.autoRatio);
console.log(
  `\nrefused (scored at the no-shadow value): ${refused.length} (${refused.map((r) => `${r.id} ${r.status}`).join(', ') || 'none'})`,
);
console.log(`shadow mask IoU with eval_mask: mean ${f(mean(col('iou')))}, median ${f(median(col('iou')))}`);
console.log(
  `proposePairs per image (640×425 → 320×213): median wall ${f(median(col('wallMs')), 1)} ms, median CPU ${f(median(col('cpuMs')), 1)} ms; ` +
    `the tapped path's two-patch statistics on the same images: median ${f(median(col('tapMs')), 2)} ms`,
);
console.log(
  '\n| pair | status | proposals | confidence | ΔE00 auto | ΔE00 lumbra tapped | ΔE00 own ratio | IoU | auto ratio (r, g, b) | own ratio (r, g, b) |',
);
console.log('|---|---|---:|---:|---:|---:|---:|---:|---|---|');
for (const r of rows) {
  console.log(
    `| ${r.id} | ${r.status} | ${r.proposals} | ${f(r.confidence)} | ${f(r.autoDeltaE)} | ${f(r.lumbra)} | ${f(r.own)} | ${f(r.iou)} | ${r.autoRatio ? r.autoRatio.map((x) => f(x, 3)).join(', ') : '—'} | ${r.ownRatio.map((x) => f(x, 3)).join(', ')} |`,
  );
}
if (decoder === 'jpeg-js') {
  mkdirSync('bench/results', { recursive: true });
  writeFileSync(
    'bench/results/auto-jpeg-js.json',
    JSON.stringify(
      {
        machine: machineDescription(),
        decoder,
        loadAverage1m: load0,
        realPairs: rows.map(({ figure: _figure, ...r }) => r),
        realSummary: Object.fromEntries(
          table.map(([name, v]) => [name, { mean: mean(v), median: median(v) }]),
        ),
        iou: { mean: mean(col('iou')), median: median(col('iou')) },
      },
      null,
      2,
    ) + '\n',
  );
  process.exit(0);
}
mkdirSync('docs/images', { recursive: true });
writeAutoFigure(
  [...rows].sort((a, b) => a.autoDeltaE - b.autoDeltaE).map((r) => r.figure),
  'docs/images/auto-pairs.jpg',
);

// --- rendered recordings -------------------------------------------------------------------------
const recordings: FrameScore[] = [
  ...(await scoreRecording('test/fixtures/scenes/canopy-asphalt-z40', 'canopy-asphalt-z40')),
  ...(await scoreRecording('test/fixtures/scenes/slope-grass-z25', 'slope-grass-z25')),
  ...(await scoreRecording('test/fixtures/scenes/wall-paving-z55', 'wall-paving-z55')),
  ...(await scoreRecording('examples/sample-recording', 'sample', 5)),
];
const pct = (x: number | null) => (x === null ? '—' : `${f(100 * x, 1)} %`);
console.log('\n## Rendered recordings: E⊥sun/E⊥sky error, worst channel\n');
console.log(
  "| recording | frames | auto status | tapped (recording V) | tapped, V = 1 | auto, V = 1 | auto, tapped pair's V | tapped, V from planes | auto status, planes | **auto, V from planes** |",
);
console.log('|---|---:|---|---:|---:|---:|---:|---:|---|---:|');
const groups = new Map<string, FrameScore[]>();
for (const r of recordings) {
  const key =
    r.recording === 'sample'
      ? r.cloudCover > 0
        ? 'sample (cloud over the sun)'
        : 'sample (sunny frames)'
      : r.recording;
  groups.set(key, [...(groups.get(key) ?? []), r]);
}
const med = (xs: (number | null)[]) => {
  const ok = xs.filter((x): x is number => x !== null);
  return ok.length ? median(ok) : null;
};
const summary: Record<string, unknown> = {};
for (const [key, list] of groups) {
  const statuses = [...new Set(list.map((r) => r.autoStatus))].map(
    (s) => `${s} ×${list.filter((r) => r.autoStatus === s).length}`,
  );
  const cells = [
    med(list.map((r) => r.tapped)),
    med(list.map((r) => r.tappedV1)),
    med(list.map((r) => r.auto)),
    med(list.map((r) => r.autoWithTappedV)),
    med(list.map((r) => r.tappedVPlanes)),
  ];
  const planesStatuses = [...new Set(list.map((r) => r.autoPlanesStatus))].map(
    (s) => `${s} ×${list.filter((r) => r.autoPlanesStatus === s).length}`,
  );
  const autoPlanes = med(list.map((r) => r.autoVPlanes));
  summary[key] = {
    frames: list.length,
    statuses,
    planesStatuses,
    columns: [
      'tapped',
      'tappedV1',
      'auto',
      'autoWithTappedV',
      'tappedVPlanes',
      'autoVPlanes',
      'autoVPlanesBest',
    ],
    medians: [...cells, autoPlanes, med(list.map((r) => r.autoVPlanesBest))],
  };
  console.log(
    `| ${key} | ${list.length} | ${statuses.join(', ')} | ${cells.map(pct).join(' | ')} | ${planesStatuses.join(', ')} | **${pct(autoPlanes)}** |`,
  );
}
console.log(
  '\n| recording | frames with a generator mask | shadow mask IoU (median) | share of the proposed mask off the ground | IoU, planes given | off the ground, planes given |\n|---|---:|---:|---:|---:|---:|',
);
for (const [key, list] of groups) {
  const scored = list.filter((r) => r.maskIoU !== null);
  if (scored.length === 0) continue;
  console.log(
    `| ${key} | ${scored.length} | ${f(median(scored.map((r) => r.maskIoU!)))} | ${pct(median(scored.map((r) => r.maskOffGround!)))} | ${f(median(scored.map((r) => r.maskIoUPlanes ?? NaN)))} | ${pct(median(scored.map((r) => r.maskOffGroundPlanes ?? NaN)))} |`,
  );
}
console.log(
  `\n(medians over frames; the sample every 5th frame; proposePairs median ${f(median(recordings.map((r) => r.proposeMs)), 1)} ms wall on these 240×180 / 480×270 frames)`,
);

mkdirSync('bench/results', { recursive: true });
writeFileSync(
  'bench/results/auto.json',
  JSON.stringify(
    {
      machine: machineDescription(),
      decoder,
      loadAverage1m: load0,
      realPairs: rows.map(({ figure: _figure, ...r }) => r),
      realSummary: Object.fromEntries(table.map(([name, v]) => [name, { mean: mean(v), median: median(v) }])),
      iou: { mean: mean(col('iou')), median: median(col('iou')) },
      timing: {
        wallMsMedian: median(col('wallMs')),
        cpuMsMedian: median(col('cpuMs')),
        tapMsMedian: median(col('tapMs')),
      },
      recordings,
      recordingSummary: summary,
    },
    null,
    2,
  ) + '\n',
);
void (null as unknown as Rgb);
