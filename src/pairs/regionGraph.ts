/**
 * The superpixels' statistics and who touches whom: what the same-material test and the shadow
 * labelling reason about.
 */
export interface RegionGraph {
  count: number;
  /** Pixels per region. */
  size: Int32Array;
  /** Mean log RGB per region (3 per region). */
  meanLog: Float64Array;
  /**
   * Standard deviation of log luminance inside the region: its texture. A Lambertian material's
   * texture in log space does not change with the illuminant's strength (log(β·P) = log β + log P),
   * so two regions of one material have about the same value in sun and in shadow. Measured on
   * the region's inner pixels (no 4-neighbour in another region or outside the image) when it has
   * at least 4 of them: the pixels along a boundary mix the light of both sides (the box filter,
   * the penumbra), and across a shadow's outline that mixture, not the albedo, would set the
   * spread of the small regions beside it.
   */
  textureLog: Float64Array;
  /** Adjacent pairs a < b and the number of 4-neighbour pixel pairs on their common boundary. */
  edgeA: Int32Array;
  edgeB: Int32Array;
  edgeLength: Int32Array;
  /** For each region, the indices into the edge arrays of its edges (none without texture). */
  edgesOf: number[][];
}

/** log Y with Y = 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709 / sRGB luminance, as Eq. 11). */
export function logLuminance(r: number, g: number, b: number): number {
  return Math.log(0.2126 * Math.exp(r) + 0.7152 * Math.exp(g) + 0.0722 * Math.exp(b));
}

/**
 * Counts of region pairs in first-seen order: an open-addressing hash of the pair key (linear
 * probing, grown at half full) with the pairs and counts in flat arrays. It replaces a
 * Map<number, number>, whose boxed entries cost a third of the graph's time, and keeps the Map's
 * insertion order (the edges' order reaches the consensus's tie-breaking).
 */
class PairCounter {
  private slots: Int32Array;
  private mask: number;
  keys = new Float64Array(64);
  counts = new Int32Array(64);
  size = 0;
  constructor(expected: number) {
    let capacity = 64;
    while (capacity < 2 * expected) capacity *= 2;
    this.slots = new Int32Array(capacity).fill(-1);
    this.mask = capacity - 1;
  }
  /** Counts one more of `key`; returns its index (stable: the pairs' first-seen order). */
  add(key: number): number {
    const { slots, mask } = this;
    let h = Math.imul(key | 0, 0x9e3779b1) >>> 0;
    for (;;) {
      const slot = h & mask;
      const i = slots[slot]!;
      if (i < 0) break;
      if (this.keys[i] === key) {
        this.counts[i] = this.counts[i]! + 1;
        return i;
      }
      h = slot + 1;
    }
    if (this.size === this.keys.length) {
      const keys = new Float64Array(2 * this.size);
      keys.set(this.keys);
      this.keys = keys;
      const counts = new Int32Array(2 * this.size);
      counts.set(this.counts);
      this.counts = counts;
    }
    const index = this.size++;
    this.keys[index] = key;
    this.counts[index] = 1;
    slots[h & mask] = index;
    if (2 * this.size > slots.length) this.rehash();
    return index;
  }
  /** Counts one more of the pair at `index` (one `add` returned), without looking it up. */
  again(index: number): void {
    this.counts[index] = this.counts[index]! + 1;
  }
  private rehash(): void {
    const slots = new Int32Array(2 * this.slots.length).fill(-1);
    const mask = slots.length - 1;
    for (let i = 0; i < this.size; i++) {
      let slot = (Math.imul(this.keys[i]! | 0, 0x9e3779b1) >>> 0) & mask;
      while (slots[slot]! >= 0) slot = (slot + 1) & mask;
      slots[slot] = i;
    }
    this.slots = slots;
    this.mask = mask;
  }
}

/**
 * @param withTexture false: leave `textureLog` at 0 and `edgesOf` empty (the superpixel graph, which
 *   only the merge reads, needs neither; its per-region edge lists are thousands of small arrays)
 * @param logY per pixel log luminance of `logRgb` (logLuminance of its three values), computed once
 *   by the caller because both region graphs and the measurements need it.
 */
export function regionGraph(
  labels: Int32Array,
  count: number,
  logRgb: Float32Array,
  width: number,
  height: number,
  logY: Float32Array,
  withTexture = true,
): RegionGraph {
  const size = new Int32Array(count);
  const sum = new Float64Array(count * 3);
  const sumY = new Float64Array(count);
  const sumY2 = new Float64Array(count);
  const inner = new Int32Array(count);
  const sumYIn = new Float64Array(count);
  const sumY2In = new Float64Array(count);
  const adjacency = new PairCounter(8 * count);
  // Per region, the pair it was last counted in to its right and below, and that pair's index: a
  // boundary runs on from row to row and along a run, so most boundary pixels meet the pair they
  // met last, which is then counted again without a lookup (the same counts, in the same
  // first-seen order: only a pair already seen is counted this way).
  const lastRight = new Int32Array(count).fill(-1);
  const lastRightIndex = new Int32Array(count);
  const lastDown = new Int32Array(count).fill(-1);
  const lastDownIndex = new Int32Array(count);
  const n = width * height;
  // Row by row in runs of one label: a run's sums stay in locals, taking the same additions in
  // the same order as one pixel at a time (so the same bits), without a store and a reload per
  // pixel. Inside a run the left and right neighbours are the run's own label.
  for (let y = 0; y < height; y++) {
    const row = y * width;
    let x = 0;
    while (x < width) {
      const l = labels[row + x]!;
      let end = x + 1;
      while (end < width && labels[row + end] === l) end++;
      if (l < 0) {
        x = end;
        continue;
      }
      let s0 = sum[l * 3]!;
      let s1 = sum[l * 3 + 1]!;
      let s2 = sum[l * 3 + 2]!;
      let sy = sumY[l]!;
      let sy2 = sumY2[l]!;
      let inCount = inner[l]!;
      let syIn = sumYIn[l]!;
      let sy2In = sumY2In[l]!;
      for (let xx = x, p = row + x; xx < end; xx++, p++) {
        s0 += logRgb[p * 3]!;
        s1 += logRgb[p * 3 + 1]!;
        s2 += logRgb[p * 3 + 2]!;
        if (xx === end - 1 && end < width) {
          const right = labels[p + 1]!;
          if (right >= 0) {
            if (right === lastRight[l]) adjacency.again(lastRightIndex[l]!);
            else {
              lastRightIndex[l] = adjacency.add(l < right ? l * count + right : right * count + l);
              lastRight[l] = right;
            }
          }
        }
        const down = p + width < n ? labels[p + width]! : -1;
        if (down >= 0 && down !== l) {
          if (down === lastDown[l]) adjacency.again(lastDownIndex[l]!);
          else {
            lastDownIndex[l] = adjacency.add(l < down ? l * count + down : down * count + l);
            lastDown[l] = down;
          }
        }
        if (!withTexture) continue;
        const ly = logY[p]!;
        sy += ly;
        sy2 += ly * ly;
        if (xx > x && xx < end - 1 && down === l && p >= width && labels[p - width] === l) {
          inCount++;
          syIn += ly;
          sy2In += ly * ly;
        }
      }
      size[l] = size[l]! + (end - x);
      sum[l * 3] = s0;
      sum[l * 3 + 1] = s1;
      sum[l * 3 + 2] = s2;
      sumY[l] = sy;
      sumY2[l] = sy2;
      inner[l] = inCount;
      sumYIn[l] = syIn;
      sumY2In[l] = sy2In;
      x = end;
    }
  }
  const meanLog = new Float64Array(count * 3);
  const textureLog = new Float64Array(count);
  for (let l = 0; l < count; l++) {
    const m = size[l]!;
    if (m === 0) continue;
    for (let c = 0; c < 3; c++) meanLog[l * 3 + c] = sum[l * 3 + c]! / m;
    const k = inner[l]!;
    const [sy, sy2, w] = k >= 4 ? [sumYIn[l]!, sumY2In[l]!, k] : [sumY[l]!, sumY2[l]!, m];
    const mean = sy / w;
    textureLog[l] = Math.sqrt(Math.max(0, sy2 / w - mean * mean));
  }
  const e = adjacency.size;
  const edgeA = new Int32Array(e);
  const edgeB = new Int32Array(e);
  const edgeLength = new Int32Array(e);
  const edgesOf: number[][] = withTexture ? Array.from({ length: count }, () => []) : [];
  for (let i = 0; i < e; i++) {
    const key = adjacency.keys[i]!;
    const a = Math.floor(key / count);
    const b = key - a * count;
    edgeA[i] = a;
    edgeB[i] = b;
    edgeLength[i] = adjacency.counts[i]!;
    if (!withTexture) continue;
    edgesOf[a]!.push(i);
    edgesOf[b]!.push(i);
  }
  return { count, size, meanLog, textureLog, edgeA, edgeB, edgeLength, edgesOf };
}
