/**
 * The paper's Fig. 8 regenerated (docs/images/render-fig8.png, bench/results/render-fig8.json):
 * frame time against the number of sky lights N, stock three.js (N shadowed DirectionalLights +
 * the sun, shadow maps re-rendered every frame: three.js's default) and lumbra/three (static
 * object: shadows baked once; object moving: the rig's default progressive re-bake of 16 sky
 * tiles per frame), same scene and renderer as bench/render.bench.ts, configurations interleaved
 * in one run (medians). Stock three.js stops linking past 16 + 1 shadowed lights here (28 on the
 * WebGL limits of bench/results/render.json), so its curve ends where it fails to link.
 *
 * SwiftShader renders on the CPU of a shared 2-core machine: compare the curves, not the times.
 *   node --import tsx bench/renderFig8.ts
 */
import { writeFileSync } from 'node:fs';
import sharp from 'sharp';
import { startBrowserHarness } from '../test/browser/harness.js';
import type { RenderBenchScenarios, Variant } from '../test/browser/pages/renderBench.js';
import { machineDescription } from './benchTools.js';

const STOCK_N = [1, 2, 4, 8, 16];
const LUMBRA_N = [1, 2, 4, 8, 16, 32, 64, 128, 256];

interface Row {
  label: string;
  variant: Variant;
  skyLightCount: number;
  medianMs: number;
}

const SERIES: { variant: Variant; name: string; colour: string }[] = [
  { variant: 'stock-live', name: 'stock three.js (shadow maps every frame)', colour: '#c0392b' },
  { variant: 'lumbra-static', name: 'lumbra, static object (shadows baked once)', colour: '#1f77b4' },
  {
    variant: 'lumbra-moving-progressive',
    name: 'lumbra, object moving (16 sky tiles per frame)',
    colour: '#2ca02c',
  },
];

/** A log–log line chart as SVG (drawn here: a dozen points do not need a plotting library). */
function chart(rows: Row[], machine: string): string {
  const W = 640;
  const H = 400;
  const left = 70;
  const right = 20;
  const top = 30;
  const bottom = 60;
  const xs = (n: number): number => left + ((Math.log2(n) - 0) / 8) * (W - left - right);
  const ms = rows.map((r) => r.medianMs);
  const lo = Math.pow(10, Math.floor(Math.log10(Math.min(...ms))));
  const hi = Math.pow(10, Math.ceil(Math.log10(Math.max(...ms))));
  const ys = (t: number): number =>
    top + (1 - (Math.log10(t) - Math.log10(lo)) / (Math.log10(hi) - Math.log10(lo))) * (H - top - bottom);
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="DejaVu Sans, sans-serif" font-size="12">`,
    `<rect width="${W}" height="${H}" fill="white"/>`,
  ];
  for (let d = lo; d <= hi; d *= 10) {
    for (const m of [1, 2, 5]) {
      const t = d * m;
      if (t > hi) break;
      parts.push(`<line x1="${left}" x2="${W - right}" y1="${ys(t)}" y2="${ys(t)}" stroke="#ddd"/>`);
      parts.push(`<text x="${left - 6}" y="${ys(t) + 4}" text-anchor="end">${t}</text>`);
    }
  }
  for (const n of LUMBRA_N) {
    parts.push(`<line x1="${xs(n)}" x2="${xs(n)}" y1="${top}" y2="${H - bottom}" stroke="#eee"/>`);
    parts.push(`<text x="${xs(n)}" y="${H - bottom + 16}" text-anchor="middle">${n}</text>`);
  }
  parts.push(
    `<text x="${(left + W - right) / 2}" y="${H - bottom + 34}" text-anchor="middle">number of sky lights N</text>`,
  );
  parts.push(
    `<text transform="translate(16 ${(top + H - bottom) / 2}) rotate(-90)" text-anchor="middle">median frame time, ms (log)</text>`,
  );
  SERIES.forEach((s, k) => {
    const mine = rows
      .filter((r) => r.variant === s.variant)
      .sort((a, b) => a.skyLightCount - b.skyLightCount);
    const points = mine.map((r) => `${xs(r.skyLightCount)},${ys(r.medianMs)}`).join(' ');
    parts.push(`<polyline points="${points}" fill="none" stroke="${s.colour}" stroke-width="2"/>`);
    for (const r of mine)
      parts.push(`<circle cx="${xs(r.skyLightCount)}" cy="${ys(r.medianMs)}" r="3.5" fill="${s.colour}"/>`);
    parts.push(`<rect x="${left + 10}" y="${top + 6 + 18 * k}" width="14" height="3" fill="${s.colour}"/>`);
    parts.push(`<text x="${left + 30}" y="${top + 11 + 18 * k}">${s.name}</text>`);
  });
  const last = Math.max(...STOCK_N);
  parts.push(
    `<text x="${xs(last) + 6}" y="${H - bottom - 8}" fill="#c0392b">stock three.js does not link at N = ${2 * last}</text>`,
  );
  parts.push(
    `<text x="${left}" y="${H - 8}" font-size="9" fill="#555">${machine.replace(/&/g, '&amp;').replace(/</g, '&lt;')}</text>`,
  );
  parts.push('</svg>');
  return parts.join('\n');
}

async function main(): Promise<void> {
  const harness = await startBrowserHarness();
  try {
    const page = await harness.openPage('/test/browser/pages/renderBench.html', { width: 320, height: 240 });
    const configs = [
      ...STOCK_N.map((n) => ({
        label: `stock three.js, ${n} + sun`,
        variant: 'stock-live' as const,
        skyLightCount: n,
      })),
      ...LUMBRA_N.flatMap((n) => [
        { label: `lumbra static, ${n} + sun`, variant: 'lumbra-static' as const, skyLightCount: n },
        {
          label: `lumbra moving (16 tiles/frame), ${n} + sun`,
          variant: 'lumbra-moving-progressive' as const,
          skyLightCount: n,
        },
      ]),
    ];
    const started = performance.now();
    const call = <K extends keyof RenderBenchScenarios>(
      name: K,
      args: Parameters<RenderBenchScenarios[K]>[0],
    ) =>
      page.evaluate(
        ([n, a]) =>
          (window as unknown as { scenarios: Record<string, (x: unknown) => unknown> }).scenarios[n]!(a),
        [name, args] as const,
      ) as Promise<ReturnType<RenderBenchScenarios[K]>>;
    const { rows, info } = await call('frameTimes', {
      width: 320,
      height: 240,
      configs,
      warmUpFrames: 2,
      rounds: 5,
      framesPerRound: 4,
    });
    const stockLinks32 = await call('stockLinks', { skyLightCount: 32 });
    const machine = `${machineDescription()}; headless Chromium ${harness.browser.version()}, WebGL2 on SwiftShader; ${Math.round((performance.now() - started) / 1000)} s`;
    const result = {
      machine,
      renderer: info.renderer,
      note: 'median ms per frame (rig/shadow update + render + 1-pixel read-back), 5 interleaved rounds × 4 frames; SwiftShader renders on the CPU: compare curves, not absolute times',
      stockThreeLinksWith32ShadowedSkyLights: stockLinks32,
      rows: rows.map((r) => ({
        label: r.label,
        variant: r.variant,
        skyLightCount: r.skyLightCount,
        medianMs: r.medianMs,
      })),
    };
    writeFileSync(
      new URL('./results/render-fig8.json', import.meta.url),
      `${JSON.stringify(result, null, 2)}\n`,
    );
    await sharp(Buffer.from(chart(result.rows as Row[], machine)))
      .png()
      .toFile(new URL('../docs/images/render-fig8.png', import.meta.url).pathname);
    console.table(result.rows.map((r) => ({ config: r.label, 'median ms': r.medianMs.toFixed(1) })));
    console.log(machine, 'stock links at 32:', stockLinks32);
  } finally {
    await harness.close();
  }
}

await main();
