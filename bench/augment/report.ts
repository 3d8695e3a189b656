/**
 * The augmentation benchmark's outputs: bench/results/augment.json (every row and the summary)
 * and the tables of docs/augment.md (between its generated-table markers, so the prose around
 * them is kept).
 */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { AugmentConfiguration } from './configurations.js';
import type { ResultRow } from './run.js';
import { SHADOW_MARGIN_PX } from './score.js';

export interface ReportInput {
  rows: ResultRow[];
  configs: readonly AugmentConfiguration[];
  metas: {
    scene: string;
    ground_material: string;
    ground_albedo: number[];
    sun_apparent_zenith_deg: number;
    render: Record<string, unknown>;
    objects: { name: string }[];
  }[];
  machine: string;
  elapsedS: number;
  figure: string | null;
  root: string;
  /**
   * A scene set other than the main one (render_truth.py --sky cie12: scenes-cie12.json): its
   * results go to bench/results/augment-<set>.json and its tables between docs/augment.md's
   * augment-<set>-tables markers.
   */
  set?: string;
  /** How the rows were made, when more than one run (the header says so instead of one time). */
  runNote?: string;
}

export interface SummaryCell {
  objectDeltaE00: number;
  objectDeltaE00NoiseFree: number;
  objectLuminanceRatio: number;
  objectLuminanceRatioMin: number;
  objectLuminanceRatioMax: number;
  shadowDeltaE00: number;
  compositeDeltaE00: number;
  scenes: number;
}

const mean = (xs: number[]): number => xs.reduce((a, b) => a + b, 0) / xs.length;

export function summarise(
  rows: ResultRow[],
  config: string,
  camera: string,
  object: string | null,
): SummaryCell {
  const mine = rows.filter(
    (r) => r.config === config && r.camera === camera && (object === null || r.object === object),
  );
  const ratios = mine.map((r) => r.objectLuminanceRatio);
  return {
    objectDeltaE00: mean(mine.map((r) => r.objectDeltaE00)),
    objectDeltaE00NoiseFree: mean(mine.map((r) => r.objectDeltaE00NoiseFree)),
    objectLuminanceRatio: mean(ratios),
    objectLuminanceRatioMin: Math.min(...ratios),
    objectLuminanceRatioMax: Math.max(...ratios),
    shadowDeltaE00: mean(mine.filter((r) => Number.isFinite(r.shadowDeltaE00)).map((r) => r.shadowDeltaE00)),
    compositeDeltaE00: mean(mine.map((r) => r.compositeDeltaE00)),
    scenes: new Set(mine.map((r) => r.scene)).size,
  };
}

const f2 = (x: number): string => (Number.isFinite(x) ? x.toFixed(2) : '—');
const f3 = (x: number): string => (Number.isFinite(x) ? x.toFixed(3) : '—');

/** The main table: one row per configuration, one camera. */
export function table(
  rows: ResultRow[],
  configs: readonly AugmentConfiguration[],
  camera: string,
  objects: string[],
): string {
  const head = [
    '| configuration | ' +
      objects.map((o) => `${o}: object ΔE00 (noise-free truth) | luminance ratio`).join(' | ') +
      ' | shadow ΔE00 | composite ΔE00 |',
    '|---|' + objects.map(() => '---:|---:').join('|') + '|---:|---:|',
  ];
  const lines = configs.map((c) => {
    const all = summarise(rows, c.id, camera, null);
    const cells = objects.flatMap((o) => {
      const s = summarise(rows, c.id, camera, o);
      if (c.render.kind === 'none') return ['—', '—'];
      return [
        `${f2(s.objectDeltaE00)} (${f2(s.objectDeltaE00NoiseFree)})`,
        `${f3(s.objectLuminanceRatio)} (${f2(s.objectLuminanceRatioMin)}–${f2(s.objectLuminanceRatioMax)})`,
      ];
    });
    const label = c.reference ? `*${c.label}*` : c.label;
    return `| ${label} | ${cells.join(' | ')} | ${f2(all.shadowDeltaE00)} | ${f2(all.compositeDeltaE00)} |`;
  });
  return [...head, ...lines].join('\n');
}

/** Per scene, one configuration: where the error is. */
export function sceneTable(
  rows: ResultRow[],
  config: string,
  camera: string,
  metas: ReportInput['metas'],
  objects: string[],
): string {
  const head = [
    '| scene | ground (albedo Y) | sun zenith | ' +
      objects.map((o) => `${o}: ΔE00 | lum. ratio | truth clipped`).join(' | ') +
      ' | shadow ΔE00 | E⊥sun estimate / truth (Y) |',
    '|---|---|---:|' + objects.map(() => '---:|---:|---:').join('|') + '|---:|---:|',
  ];
  const lines = metas.map((m) => {
    const mine = rows.filter((r) => r.scene === m.scene && r.config === config && r.camera === camera);
    const cells = objects.flatMap((o) => {
      const r = mine.find((x) => x.object === o);
      return r
        ? [f2(r.objectDeltaE00), f3(r.objectLuminanceRatio), `${Math.round(100 * r.objectClippedFraction)} %`]
        : ['—', '—', '—'];
    });
    const shadow = mean(mine.map((r) => r.shadowDeltaE00).filter(Number.isFinite));
    const r0 = mine[0];
    const y = (c: readonly number[]) => 0.2126 * c[0]! + 0.7152 * c[1]! + 0.0722 * c[2]!;
    const sunRatio = r0 ? y(r0.sunIrradiance) / y(r0.trueSunIrradiance) : NaN;
    const albedoY = y(m.ground_albedo);
    return `| ${m.scene} | ${m.ground_material} (${albedoY.toFixed(3)}) | ${m.sun_apparent_zenith_deg.toFixed(0)}° | ${cells.join(' | ')} | ${f2(shadow)} | ${f3(sunRatio)} |`;
  });
  return [...head, ...lines].join('\n');
}

const markers = (set?: string): [string, string] => {
  const tag = set ? `augment-${set}-tables` : 'augment-tables';
  return [`<!-- ${tag}:begin (bench/augment/run.ts writes this part) -->`, `<!-- ${tag}:end -->`];
};

/** The rows that get a per-scene table, in the configurations' order. */
const PER_SCENE = [
  'lumbra',
  'truth-light',
  'ground-albedo-bounce-environment',
  'ground-albedo-bounce-environment-caster',
  'ground-albedo-bounce-environment-caster-surfaces',
  'ground-albedo-bounce-environment-caster-surfaces-known',
  'ground-albedo-bounce-environment-caster-cie',
];

export function writeReport(input: ReportInput): void {
  const { rows, configs, metas, root } = input;
  const [BEGIN, END] = markers(input.set);
  const has = (id: string): boolean => rows.some((r) => r.config === id);
  const objects = [...new Set(rows.map((r) => r.object))];
  const cameras = [...new Set(rows.map((r) => r.camera))];
  const summary: Record<string, Record<string, Record<string, SummaryCell>>> = {};
  for (const c of configs)
    for (const camera of cameras)
      for (const o of [...objects, null])
        ((summary[c.id] ??= {})[camera] ??= {})[o ?? 'all'] = summarise(rows, c.id, camera, o);
  const render = metas[0]?.render ?? {};
  const results = {
    machine: input.machine,
    elapsed_s: Math.round(input.elapsedS),
    ...(input.runNote ? { run_note: input.runNote } : {}),
    render,
    regions: {
      shadow: 'open ground the sphere hides the sun from, or ≥ 20 % of the sky (geometry)',
      shadowMarginPx: SHADOW_MARGIN_PX,
      object: 'pixels wholly covered (4×4 sub-pixel rays)',
    },
    scenes: metas.map((m) => ({
      scene: m.scene,
      ground: m.ground_material,
      ground_albedo: m.ground_albedo,
      sun_apparent_zenith_deg: m.sun_apparent_zenith_deg,
    })),
    configurations: configs,
    summary,
    rows,
  };
  const resultsFile = `bench/results/augment${input.set ? `-${input.set}` : ''}.json`;
  writeFileSync(join(root, resultsFile), `${JSON.stringify(results, null, 1)}\n`);
  const parts = [
    BEGIN,
    '',
    `${metas.length} scenes, ${objects.length} objects; Mitsuba 3 \`path\`, max_depth ${String(render['max_depth'])}, ${String(render['spp_sun'])} spp sun / ${String(render['spp_sky'])} spp sky, 320 × 240; ${input.machine}; ${input.runNote ?? `${Math.round(input.elapsedS)} s for the whole run (renders not included)`}.`,
    '',
    ...cameras.flatMap((camera) => [
      `**Camera \`${camera}\`** (means over the scenes; luminance ratio lumbra/truth, mean (min–max)):`,
      '',
      table(rows, configs, camera, objects),
      '',
    ]),
    ...configs
      .filter((c) => PER_SCENE.includes(c.id) && has(c.id))
      .flatMap((c) => [
        `**Per scene, ${c.reference ? 'reference: ' : ''}${c.label}, camera \`default\`:**`,
        '',
        sceneTable(rows, c.id, 'default', metas, objects),
        '',
      ]),
    END,
  ];
  const file = join(root, 'docs/augment.md');
  const old = existsSync(file)
    ? readFileSync(file, 'utf8')
    : `# The augmentation against path-traced truth\n\n${BEGIN}\n${END}\n`;
  const start = old.indexOf(BEGIN);
  const end = old.indexOf(END);
  const next =
    start >= 0 && end > start
      ? old.slice(0, start) + parts.join('\n') + old.slice(end + END.length)
      : `${old}\n${parts.join('\n')}\n`;
  writeFileSync(file, next);
  console.log(parts.join('\n'));
}
