/**
 * Development probe (not part of make bench-auto): the proposed shadow mask against the dataset's
 * eval_mask on the 19 real pairs — IoU, and what limits it: precision (share of the proposed mask
 * inside the true one), recall (share of the true mask proposed), and the IoU left when pixels
 * within 2 and 4 full-resolution px of the true mask's edge are ignored (the penumbra band).
 *   node --import tsx bench/auto/iouProbe.ts
 */
import { proposePairs } from '../../src/pairs/proposePairs.js';
import { loadPairs } from '../real-shadows/realShadows.js';

const pairs = await loadPairs();
const rows: number[][] = [];
for (const pair of pairs) {
  const res = proposePairs({ image: pair.shadow });
  const { width: aw, blockPx, fullWidth: W, fullHeight: H } = res.analysis;
  const truth = pair.mask;
  // Distance (in px, chessboard) to the truth's edge, up to 4.
  const near = new Uint8Array(W * H).fill(255);
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++) {
      const t = truth[y * W + x];
      let d = 255;
      for (let r = 1; r <= 4 && d === 255; r++) {
        for (let dy = -r; dy <= r && d === 255; dy++)
          for (let dx = -r; dx <= r; dx++) {
            const xx = x + dx,
              yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
            if (truth[yy * W + xx] !== t) {
              d = r;
              break;
            }
          }
      }
      near[y * W + x] = d;
    }
  const score = (band: number) => {
    let inter = 0,
      union = 0,
      prop = 0,
      tr = 0;
    for (let y = 0; y < H; y++)
      for (let x = 0; x < W; x++) {
        if (near[y * W + x]! <= band) continue;
        const a = res.shadowMask[Math.floor(y / blockPx) * aw + Math.floor(x / blockPx)] ?? 0;
        const b = truth[y * W + x];
        if (a) prop++;
        if (b) tr++;
        if (a && b) inter++;
        if (a || b) union++;
      }
    return {
      iou: union ? inter / union : 0,
      precision: prop ? inter / prop : 0,
      recall: tr ? inter / tr : 0,
    };
  };
  const s0 = score(0),
    s2 = score(2),
    s4 = score(4);
  // Edge bias: false positives and negatives within 4 px of the truth's edge, per 1000 true pixels.
  let fpBand = 0,
    fnBand = 0,
    trueCount = 0;
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++) {
      const a = res.shadowMask[Math.floor(y / blockPx) * aw + Math.floor(x / blockPx)] ?? 0;
      const b = truth[y * W + x];
      if (b) trueCount++;
      if (near[y * W + x]! > 4) continue;
      if (a && !b) fpBand++;
      if (!a && b) fnBand++;
    }
  console.log(
    `   edge band: FP ${((1000 * fpBand) / trueCount).toFixed(0)} FN ${((1000 * fnBand) / trueCount).toFixed(0)} per 1000 true px`,
  );
  rows.push([s0.iou, s0.precision, s0.recall, s2.iou, s4.iou]);
  console.log(
    `${pair.spec.id.padEnd(6)} ${res.status.padEnd(6)} IoU ${s0.iou.toFixed(3)} P ${s0.precision.toFixed(3)} R ${s0.recall.toFixed(3)} | IoU off 2px band ${s2.iou.toFixed(3)} off 4px ${s4.iou.toFixed(3)}`,
  );
}
const mean = (k: number) => rows.reduce((s, r) => s + r[k]!, 0) / rows.length;
console.log(
  `mean IoU ${mean(0).toFixed(4)} P ${mean(1).toFixed(3)} R ${mean(2).toFixed(3)} | off 2px ${mean(3).toFixed(3)} off 4px ${mean(4).toFixed(3)}`,
);
