/**
 * Diagnostics of the automatic pairs on the rendered recordings (not part of `make bench-auto`):
 * per frame and proposal, where its regions lie against the generator's mask (bench/auto/masks:
 * shadowed ground, lit ground, off the ground), their V from the generator's planes
 * (bench/auto/planes) and the ratio error each proposal gives alone.
 *   node --import tsx bench/auto/probeRendered.ts [recording] [frameStep] [--dump FILE.json]
 * (recording: a committed still's name, `sample`, or a held-out still's, ho-…, in bench/auto/heldout).
 * Each proposal's line also gives its confidence and its regions' correlated texture variance.
 * --dump writes the stills' proposals (β, V from planes, each region's full-resolution pixel
 * indices) for bench/auto/render_beta.py, which measures the same regions in the renderer's own
 * sun, sky and albedo images.
 */
import { writeFileSync } from 'node:fs';
import { readFileSync, existsSync } from 'node:fs';
import pngjs from 'pngjs';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import { autoFramePairs } from '../../src/cli/recordingAutoPairs.js';
import { estimateDaylight } from '../../src/estimate/estimateDaylight.js';
import { meanRelativeLuminance } from '../../src/radiometry/luminance.js';
import { regionFullResolutionIndices } from '../../src/pairs/pairInputs.js';
import { pairMeasurements, samplePatches } from '../../src/recording/patchSamples.js';
import type { PairInput } from '../../src/estimate/pairAssessment.js';

const args = process.argv.slice(2);
const dumpAt = args.indexOf('--dump');
const dumpFile = dumpAt >= 0 ? args.splice(dumpAt, 2)[1] : undefined;
const only = args[0];
const step = Number(args[1] ?? 10);
const dump: Record<string, unknown> = {};
const cases: [string, string][] = [
  ['test/fixtures/scenes/canopy-asphalt-z40', 'canopy-asphalt-z40'],
  ['test/fixtures/scenes/slope-grass-z25', 'slope-grass-z25'],
  ['test/fixtures/scenes/wall-paving-z55', 'wall-paving-z55'],
  ['examples/sample-recording', 'sample'],
];
// A held-out still (bench/scenes/heldout_stills.py) by name: its own planes and mask.
if (only?.startsWith('ho-')) cases.push([`bench/auto/heldout/${only}`, only]);
for (const [dir, name] of cases) {
  if (only && only !== name) continue;
  const rec = readRecording(dir);
  const heldout = name.startsWith('ho-');
  // A version 3 recording's own planes (the held-out stills, the sample), else the generator's.
  const planes =
    rec.manifest.planes ?? JSON.parse(readFileSync(`bench/auto/planes/${name}.json`, 'utf8')).planes;
  const manifest = { ...rec.manifest, planes };
  for (let i = 0; i < manifest.frames.length; i += name === 'sample' ? step : 1) {
    const frame = manifest.frames[i]!;
    const gt = frame.ground_truth!;
    const truth = [0, 1, 2].map((c) => gt.sun_irradiance![c]! / gt.sky_irradiance![c]!);
    const image = await readFrameImage(rec, i);
    const lum = meanRelativeLuminance(image);
    const sun = frame.sun_direction_world!;
    const maskFile = heldout
      ? `${dir}/mask.png`
      : `bench/auto/masks/${name === 'sample' ? `sample-${String(i).padStart(4, '0')}` : name}.png`;
    const mask = existsSync(maskFile)
      ? (() => {
          const png = pngjs.PNG.sync.read(readFileSync(maskFile));
          return Uint8Array.from({ length: png.width * png.height }, (_, p) => png.data[p * 4]!);
        })()
      : null;
    const err = (pairs: PairInput[]) => {
      if (!pairs.length) return NaN;
      const e = estimateDaylight({ pairs, sunDirectionWorld: sun, frameMeanLuminance: lum });
      return e.hasEstimate
        ? Math.max(...[0, 1, 2].map((c) => Math.abs(e.sunToSkyRatio[c]! / truth[c]! - 1)))
        : NaN;
    };
    const tappedPlanes = pairMeasurements(
      samplePatches(image, manifest, i, { skyVisibilityFrom: 'planes' }),
    ).flatMap((p) => (p.measurement ? [p.measurement as PairInput] : []));
    const tapped = pairMeasurements(samplePatches(image, manifest, i)).flatMap((p) =>
      p.measurement ? [p.measurement as PairInput] : [],
    );
    const auto = autoFramePairs(image, manifest, frame, sun);
    if (name !== 'sample')
      dump[name] = auto.result.proposals.map((p, k) => ({
        id: p.id,
        beta: p.beta,
        vPlanes: [auto.skyVisibility[k]!.lit.skyVisibility, auto.skyVisibility[k]!.shadow.skyVisibility],
        lit: Array.from(regionFullResolutionIndices(p.lit, auto.result.analysis)),
        shadow: Array.from(regionFullResolutionIndices(p.shadow, auto.result.analysis)),
      }));
    const pct = (x: number) => (100 * x).toFixed(1);
    console.log(
      `${name} #${i} cloud ${gt.cloud_cover ?? 0} status ${auto.result.status}: tapped ${pct(err(tapped))} % tapped-planes ${pct(err(tappedPlanes))} % (V ${tappedPlanes.map((p) => `${p.skyVisibilityLit?.toFixed(3)}/${p.skyVisibilityShadow?.toFixed(3)}`).join(' ')}) auto-planes ${pct(err(auto.pairs))} %  β* ${auto.result.consensusBeta.map((b) => b.toFixed(3))}`,
    );
    auto.result.proposals.forEach((p, k) => {
      const where = (region: typeof p.lit) => {
        if (!mask) return '';
        const idx = regionFullResolutionIndices(region, auto.result.analysis);
        let s = 0,
          l = 0,
          o = 0;
        for (const q of idx) {
          const t = mask[q]!;
          if (t === 255) s++;
          else if (t === 0) l++;
          else o++;
        }
        const n = idx.length;
        return `sh ${pct(s / n)} lit ${pct(l / n)} off ${pct(o / n)}`;
      };
      const bb = (r: typeof p.lit) =>
        `${r.boundingBoxPx.x},${r.boundingBoxPx.y} ${r.boundingBoxPx.w}x${r.boundingBoxPx.h}`;
      console.log(
        `  ${p.id} conf ${p.confidence.toFixed(2)} texture var ${auto.pairs[k]!.lit.correlatedTextureVariance?.toExponential(1)}/${auto.pairs[k]!.shadow.correlatedTextureVariance?.toExponential(1)} β ${p.beta.map((b) => b.toFixed(3))} V ${auto.skyVisibility[k]!.lit.skyVisibility.toFixed(3)}/${auto.skyVisibility[k]!.shadow.skyVisibility.toFixed(3)} alone ${pct(err([auto.pairs[k]!]))} % | lit [${bb(p.lit)}] ${where(p.lit)} | shadow [${bb(p.shadow)}] ${where(p.shadow)}`,
      );
    });
  }
}
if (dumpFile) writeFileSync(dumpFile, JSON.stringify(dump));
