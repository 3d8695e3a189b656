/**
 * Development check (not part of make bench-auto): does a change to src/pairs move what
 * proposePairs finds? Runs an earlier version (src/pairsBaseline, a scratch copy made as in
 * bench/auto/speed.ts, never committed) and the current one on the 19 real pairs' shadow images and
 * prints, per pair and at most over all of them: a status change, the largest change of the shared β
 * and of any proposal's β (per channel, relative), the intersection-over-union of the shadow
 * mask and of every proposal's shadow and lit pixels with the earlier version's, and whether the
 * two results are identical in every field (reasons, outlines and boxes included).
 *   mkdir -p src/pairsBaseline && git archive REV src/pairs | tar -x --strip-components=2 -C src/pairsBaseline
 *   node --import tsx bench/auto/compareVersions.ts
 * Then the same on every 10th frame of the sample recording, with its sun and ground view.
 */
import { existsSync } from 'node:fs';
import type { PairProposals, ProposePairsInput } from '../../src/pairs/proposal.js';
import type { proposePairs as ProposePairs } from '../../src/pairs/proposePairs.js';
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { readFrameImage, readRecording } from '../../src/node/recordingFiles.js';
import { loadPairs } from '../real-shadows/realShadows.js';

const baselinePath = new URL('../../src/pairsBaseline/proposePairs.ts', import.meta.url);
if (!existsSync(baselinePath)) {
  console.error('no src/pairsBaseline: copy an earlier src/pairs there first (see the header)');
  process.exit(2);
}
const baseline = ((await import(baselinePath.href)) as { proposePairs: typeof ProposePairs }).proposePairs;

/** IoU of two ascending or unordered index sets; 1 for two empty sets. */
function iouOfIndices(a: ArrayLike<number>, b: ArrayLike<number>, n: number): number {
  const inA = new Uint8Array(n);
  for (let i = 0; i < a.length; i++) inA[a[i]!] = 1;
  let both = 0;
  for (let i = 0; i < b.length; i++) both += inA[b[i]!]!;
  const union = a.length + b.length - both;
  return union === 0 ? 1 : both / union;
}

function maskIndices(mask: Uint8Array): number[] {
  const out: number[] = [];
  for (let p = 0; p < mask.length; p++) if (mask[p]) out.push(p);
  return out;
}

function relChange(a: readonly number[], b: readonly number[]): number {
  let worst = 0;
  for (let c = 0; c < a.length; c++) {
    const scale = Math.max(Math.abs(a[c]!), 1e-12);
    worst = Math.max(worst, Math.abs(a[c]! - b[c]!) / scale);
  }
  return worst;
}

function compare(before: PairProposals, after: PairProposals) {
  const n = before.analysis.width * before.analysis.height;
  const statusSame = before.status === after.status;
  const countSame = before.proposals.length === after.proposals.length;
  let betaChange = relChange(before.consensusBeta, after.consensusBeta);
  let minIou = iouOfIndices(maskIndices(before.shadowMask), maskIndices(after.shadowMask), n);
  const shadowMaskIou = minIou;
  const k = Math.min(before.proposals.length, after.proposals.length);
  let confidenceChange = 0;
  for (let i = 0; i < k; i++) {
    const p = before.proposals[i]!;
    const q = after.proposals[i]!;
    betaChange = Math.max(betaChange, relChange(p.beta, q.beta));
    confidenceChange = Math.max(confidenceChange, Math.abs(p.confidence - q.confidence));
    minIou = Math.min(
      minIou,
      iouOfIndices(p.shadow.analysisPixelIndices, q.shadow.analysisPixelIndices, n),
      iouOfIndices(p.lit.analysisPixelIndices, q.lit.analysisPixelIndices, n),
    );
  }
  return { statusSame, countSame, betaChange, confidenceChange, shadowMaskIou, minIou };
}

/** The whole result as text, typed arrays as plain lists: equal text, identical results. */
const serialise = (r: PairProposals) =>
  JSON.stringify(r, (_k, v: unknown) => (ArrayBuffer.isView(v) ? Array.from(v as Uint8Array) : v));

const pairs = await loadPairs();
let identical = 0;
let worstBeta = 0;
let worstConfidence = 0;
let worstIou = 1;
let statusChanges = 0;
let countChanges = 0;
for (const pair of pairs) {
  const before = baseline({ image: pair.shadow });
  const after = proposePairs({ image: pair.shadow });
  const c = compare(before, after);
  const same = serialise(before) === serialise(after);
  if (same) identical++;
  worstBeta = Math.max(worstBeta, c.betaChange);
  worstConfidence = Math.max(worstConfidence, c.confidenceChange);
  worstIou = Math.min(worstIou, c.minIou);
  if (!c.statusSame) statusChanges++;
  if (!c.countSame) countChanges++;
  console.log(
    `${pair.spec.id}: status ${before.status}${c.statusSame ? '' : ` → ${after.status}`}, proposals ${before.proposals.length}${c.countSame ? '' : ` → ${after.proposals.length}`}, β change ${c.betaChange.toExponential(2)}, confidence change ${c.confidenceChange.toExponential(2)}, mask IoU ${c.shadowMaskIou.toFixed(4)}, worst region IoU ${c.minIou.toFixed(4)}${same ? ', identical' : ''}`,
  );
}
console.log(
  `over ${pairs.length} pairs: ${statusChanges} status changes, ${countChanges} proposal-count changes, largest β change ${worstBeta.toExponential(2)} (relative, any channel), largest confidence change ${worstConfidence.toExponential(2)}, smallest IoU ${worstIou.toFixed(4)}; ${identical} of ${pairs.length} results identical in every field`,
);

const rec = readRecording('examples/sample-recording');
let framesIdentical = 0;
let frames = 0;
for (let i = 0; i < rec.manifest.frames.length; i += 10) {
  const fr = rec.manifest.frames[i]!;
  const input: ProposePairsInput = {
    image: await readFrameImage(rec, i),
    sunDirectionWorld: fr.sun_direction_world!,
    groundView: {
      kind: 'camera',
      worldFromCamera: fr.camera.world_from_camera,
      intrinsics: fr.camera.intrinsics,
      plane: rec.manifest.ground_plane,
    },
  };
  const before = baseline(input);
  const after = proposePairs(input);
  frames++;
  if (serialise(before) === serialise(after)) framesIdentical++;
  else {
    const c = compare(before, after);
    console.log(
      `sample frame ${i}: status ${before.status} → ${after.status}, β change ${c.betaChange.toExponential(2)}, mask IoU ${c.shadowMaskIou.toFixed(4)}, worst region IoU ${c.minIou.toFixed(4)}`,
    );
  }
}
console.log(`sample recording: ${framesIdentical} of ${frames} frames' results identical in every field`);
