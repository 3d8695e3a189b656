/**
 * Which boundaries between superpixels look like the edge of a daylight sun shadow on one
 * material, and the β they share.
 *
 * Across such an edge (Eq. 6–7, same ρ both sides) the log-RGB step is d_c = ln P_c − ln P'_c =
 * −ln β_c, with β_c = V'·E_sky,c / ((n·s)·E_sun,c + V·E_sky,c). Physics fixes its shape:
 * - 0 < β_c < 1 in every channel (the sun adds light): d_c > 0;
 * - the sky is bluer than the sun (Cube++ outdoor annotations: sky/sun b/g ≈ 1.20, r/g ≈ 0.84;
 *   docs/design.md), so β rises from red to blue: d_r ≥ d_g ≥ d_b, up to noise. White balance does not
 *   change this: a per-channel camera gain cancels in β. (On the 19 shared real pairs' tapped
 *   patches β_b/β_r lies in 1.07 … 2.36, β_r ≤ β_g ≤ β_b in 18 of 19 and within 2 % in the 19th.)
 * - the step does not change the texture: log-luminance spread is albedo, not light.
 * A material edge satisfies all three only by accident; a shadow's whole outline satisfies them
 * with one and the same d. So the shared β is the mode of the candidate steps, weighted by
 * boundary length (mean shift: Comaniciu & Meer 2002).
 *
 * References
 * - Erbs, D. G., Klein, S. A. & Duffie, J. A. (1982). Estimation of the diffuse radiation fraction
 *   for hourly, daily and monthly-average global radiation. Solar Energy 28(4).
 * - Comaniciu, D. & Meer, P. (2002). Mean shift: a robust approach toward feature space analysis.
 *   IEEE TPAMI 24(5).
 * - Guo, R., Dai, Q. & Hoiem, D. (2011). Single-image shadow detection and removal using paired
 *   regions. CVPR (pairs of regions of one material under two illuminants; ideas, no code).
 */
import { logLuminance, type RegionGraph } from './regionGraph.js';

export interface ShadowEdgeLimits {
  /**
   * Largest β_Y of a shadow edge: 0.6. On open ground β_Y is about the diffuse fraction of the
   * horizontal irradiance, 0.1–0.3 under a clear sky and about 0.5–0.6 under a hazy one (Erbs,
   * Klein & Duffie 1982); a fainter step is far more often albedo or shading than a sun shadow.
   */
  maxBetaY: number;
  /** Smallest β_Y: 0.02 (darker is near black or a different material). */
  minBetaY: number;
  /** Tolerance on the red ≥ green ≥ blue order of the steps, log units. */
  orderToleranceLog: number;
  /**
   * Largest colour difference between the sun and the sky the step may imply, as a log: ln 5.
   * Eq. 8 gives the sun/sky ratio per channel ∝ (1 − β_c)/β_c, so
   * [(1 − β_r)/β_r] / [(1 − β_b)/β_b] is the sky's b/r over the sun's. Cube++ puts it at 1.3–1.6
   * (10–90 %); camera responses and bounce light widen that (the shared real pairs' taps: 1.1–3.0),
   * and a factor 5 is beyond any daylight: such a step is a bluish material, not a shadow.
   */
  maxSkySunColourLog: number;
  /**
   * Smallest β_b/β_r, as a log: ln 1.03. With the Cube++ sky/sun colours (b/r ≥ 1.3 in 90 % of
   * outdoor scenes) β_b/β_r ≥ 1.1 for every β_Y ≤ 0.6; a neutral step (1.00) is a grey material
   * edge, not a daylight shadow. Half the margin is left for noise and coloured bounce light.
   */
  minBlueShiftLog: number;
  /** Largest ratio of the two sides' texture. */
  maxTextureRatio: number;
  /** Texture floor, log units (noise of a flat region). */
  textureFloorLog: number;
}

export const DEFAULT_SHADOW_EDGE_LIMITS: Readonly<ShadowEdgeLimits> = Object.freeze({
  maxBetaY: 0.6,
  minBetaY: 0.02,
  orderToleranceLog: 0.05,
  maxSkySunColourLog: Math.log(5),
  minBlueShiftLog: Math.log(1.03),
  maxTextureRatio: 2.5,
  textureFloorLog: 0.02,
});

export interface ShadowEdge {
  dark: number;
  bright: number;
  /** The penumbra region between them, or −1 when they touch. */
  via: number;
  /** d_c = −ln β_c across the edge. */
  step: [number, number, number];
  /**
   * The vote in the consensus: pixels in the smaller of the two regions, the count behind the
   * weaker of the two means (a shadow and its lit ground are large; texture specks are not),
   * times how clearly the step passes the limits (1 well inside them, fading to 0 at their edge).
   */
  weight: number;
  /** Length of the common boundary (direct, plus through the in-between strips), pixel pairs. */
  outline: number;
  /** The part of `outline` through in-between strips. */
  throughOutline: number;
}

/**
 * Half-widths of the ramps of the limits above, in the log units each limit is tested in: about a
 * tenth of each limit's own margin (β_Y 0.57–0.63 around 0.6; the order tolerance 0.025–0.075; the
 * blue shift 1.5–4.5 %; the implied sky/sun colour 4.5–5.5×; the texture ratio 2.3–2.8×).
 */
const RAMP = Object.freeze({
  stepLog: 0.05,
  orderLog: 0.025,
  blueShiftLog: 0.015,
  colourLog: 0.1,
  textureLog: 0.1,
});

/** 1 for value ≤ limit − w, 0 for value ≥ limit + w, linear between. */
function passBelow(value: number, limit: number, w: number): number {
  return Math.min(1, Math.max(0, (limit + w - value) / (2 * w)));
}

/**
 * The boundaries whose step is shaped like a daylight shadow's (the list above). A soft shadow edge
 * (the penumbra: the sun is a disc of 0.53°, so it is as wide as 1 % of the occluder's distance) is
 * often its own thin row of superpixels of in-between brightness; then the full step lies between
 * the regions on either side of that row. So besides touching regions, a region pair joined
 * through one region whose luminance lies strictly between theirs is tested too, with the shorter
 * of the two boundaries as its weight.
 */
export function shadowLikeEdges(
  graph: RegionGraph,
  minRegionPx: number,
  maxPenumbraPx: number,
  limits: ShadowEdgeLimits = DEFAULT_SHADOW_EDGE_LIMITS,
): ShadowEdge[] {
  const out: ShadowEdge[] = [];
  const { meanLog: m, textureLog, size, count, edgeA, edgeB, edgeLength, edgesOf } = graph;
  const minStepY = -Math.log(limits.maxBetaY);
  const maxStepY = -Math.log(limits.minBetaY);
  const maxTextureLog = Math.log(limits.maxTextureRatio);
  const logY = new Float64Array(count);
  for (let i = 0; i < count; i++) logY[i] = logLuminance(m[i * 3]!, m[i * 3 + 1]!, m[i * 3 + 2]!);
  const test = (a: number, b: number, via: number, weight: number): ShadowEdge | null => {
    if (size[a]! < minRegionPx || size[b]! < minRegionPx) return null;
    const aDarker = logY[a]! < logY[b]!;
    const dark = aDarker ? a : b;
    const bright = aDarker ? b : a;
    const stepY = logY[bright]! - logY[dark]!;
    if (stepY > maxStepY) return null;
    const step: [number, number, number] = [0, 0, 0];
    for (let c = 0; c < 3; c++) step[c] = m[bright * 3 + c]! - m[dark * 3 + c]!;
    if (!(step[0] > 0 && step[1] > 0 && step[2] > 0)) return null; // 0 < β_c < 1
    // Each remaining limit is a ramp, not a cliff: the vote fades from full to none over ±`w` of
    // the limit, so a region mean moved by noise (a code of JPEG, one superpixel more or less)
    // moves the vote a little instead of switching it on or off.
    let pass = passBelow(-stepY, -minStepY, RAMP.stepLog); // β_Y ≤ maxBetaY
    const disorder = Math.max(step[1] - step[0], step[2] - step[1]);
    pass *= passBelow(disorder, limits.orderToleranceLog, RAMP.orderLog); // sky bluer than sun
    pass *= passBelow(-(step[0] - step[2]), -limits.minBlueShiftLog, RAMP.blueShiftLog);
    // (1 − β)/β = e^d − 1 per channel (d = −ln β).
    pass *= passBelow(
      Math.log(Math.expm1(step[0]) / Math.expm1(step[2])),
      limits.maxSkySunColourLog,
      RAMP.colourLog,
    );
    const ta = Math.max(textureLog[a]!, limits.textureFloorLog);
    const tb = Math.max(textureLog[b]!, limits.textureFloorLog);
    pass *= passBelow(Math.abs(Math.log(ta / tb)), maxTextureLog, RAMP.textureLog);
    if (!(pass > 0)) return null;
    const throughOutline = via < 0 ? 0 : weight;
    return {
      dark,
      bright,
      via,
      step,
      weight: pass * Math.min(size[a]!, size[b]!),
      outline: weight,
      throughOutline,
    };
  };
  const other = (e: number, r: number) => (edgeA[e] === r ? edgeB[e]! : edgeA[e]!);
  // One entry per region pair; two regions may meet directly and through several strips at once.
  const through = new Map<number, ShadowEdge>();
  for (let e = 0; e < edgeA.length; e++) {
    const found = test(edgeA[e]!, edgeB[e]!, -1, edgeLength[e]!);
    if (found) through.set(edgeA[e]! * count + edgeB[e]!, found);
  }
  // Through one in-between region v that is a thin strip (a penumbra: 2·area/perimeter, its width,
  // at most `maxPenumbraPx`): pairs (a, b) both touching v (and maybe each other too).
  const touching = new Set<number>();
  for (let e = 0; e < edgeA.length; e++) touching.add(edgeA[e]! * count + edgeB[e]!);
  for (let v = 0; v < count; v++) {
    const around = edgesOf[v]!;
    let perimeter = 0;
    for (const e of around) perimeter += edgeLength[e]!;
    if (!(perimeter > 0) || (2 * size[v]!) / perimeter > maxPenumbraPx) continue;
    for (let i = 0; i < around.length; i++) {
      const a = other(around[i]!, v);
      for (let j = i + 1; j < around.length; j++) {
        const b = other(around[j]!, v);
        const lo = Math.min(logY[a]!, logY[b]!);
        const hi = Math.max(logY[a]!, logY[b]!);
        if (!(logY[v]! > lo && logY[v]! < hi)) continue;
        const key = Math.min(a, b) * count + Math.max(a, b);
        const weight = Math.min(edgeLength[around[i]!]!, edgeLength[around[j]!]!);
        const known = through.get(key);
        if (known) {
          known.outline += weight;
          known.throughOutline += weight;
        } else if (!touching.has(key)) {
          const found = test(a, b, v, weight);
          if (found) through.set(key, found);
        }
      }
    }
  }
  for (const e of through.values()) out.push(e);
  return out;
}

export interface Consensus {
  /** The mode of the steps: −ln β shared by the image's shadows. */
  step: [number, number, number];
  /** Kernel density of the votes at the mode. */
  density: number;
  /** Votes of the edges within `supportRadiusLog` of the mode, and of all candidates. */
  supportWeight: number;
  totalWeight: number;
}

/**
 * Math.hypot(a, b, c) ≤ r (or < r with `strict`), decided from the plain sum of squares unless that
 * lies within 1e-9 of r² (both are within a few ulp of the true value, so outside that band they
 * agree): the same answer as Math.hypot, at a fraction of its cost.
 */
export function hypotWithin(a: number, b: number, c: number, r: number, strict = false): boolean {
  const s2 = a * a + b * b + c * c;
  const r2 = r * r;
  if (s2 < r2 * (1 - 1e-9)) return true;
  if (s2 > r2 * (1 + 1e-9)) return false;
  const h = Math.hypot(a, b, c);
  return strict ? h < r : h <= r;
}

/**
 * The modes of the steps, densest first: weighted mean shift with a Gaussian kernel of
 * `bandwidthLog`, from the heaviest candidates. Modes closer than one bandwidth are one. All of
 * them are returned, not only the densest: when the densest β leads to no measurable pair (its
 * "shadow" has no lit ground of its material beside it), the next mode is the next-best evidence
 * of where the sun shadow is, and refusing the image would throw it away.
 */
export function consensusModes(
  edges: readonly ShadowEdge[],
  bandwidthLog: number,
  supportRadiusLog: number,
  maxModes = 4,
): Consensus[] {
  if (edges.length === 0) return [];
  const inv2h2 = 1 / (2 * bandwidthLog * bandwidthLog);
  // The kernel is cut at 3 bandwidths (e^−4.5 ≈ 1 %).
  const cut2 = 9 * bandwidthLog * bandwidthLog;
  // The steps and weights in flat arrays: the mean shift reads them 24 × 20 times over.
  const ne = edges.length;
  const sr = new Float64Array(ne);
  const sg = new Float64Array(ne);
  const sb = new Float64Array(ne);
  const wt = new Float64Array(ne);
  for (let i = 0; i < ne; i++) {
    const edge = edges[i]!;
    sr[i] = edge.step[0];
    sg[i] = edge.step[1];
    sb[i] = edge.step[2];
    wt[i] = edge.weight;
  }
  // The edges that can fall inside the kernel's cut while the point stays within half a bandwidth
  // of where the list was made (those within cut + half a bandwidth of it), in index order: the sums
  // over them are the sums over all edges, term for term, without a pass over every edge.
  const near = new Int32Array(ne);
  let nearCount = 0;
  // An edge within the cut of a point within `stay` of the list's centre is within cut + stay of
  // that centre (the triangle inequality; the margin of 1e-6 covers the rounding of the squares).
  const stay2 = (0.5 * bandwidthLog) ** 2;
  const reach2 = (3 * bandwidthLog + 0.5 * bandwidthLog) ** 2 * (1 + 1e-6);
  let n0 = NaN;
  let n1 = NaN;
  let n2 = NaN;
  const nearTo = (x0: number, x1: number, x2: number) => {
    if ((x0 - n0) ** 2 + (x1 - n1) ** 2 + (x2 - n2) ** 2 <= stay2) return;
    n0 = x0;
    n1 = x1;
    n2 = x2;
    nearCount = 0;
    for (let i = 0; i < ne; i++) {
      const dr = sr[i]! - x0;
      const dg = sg[i]! - x1;
      const db = sb[i]! - x2;
      if (dr * dr + dg * dg + db * db <= reach2) near[nearCount++] = i;
    }
  };
  const density = (x0: number, x1: number, x2: number) => {
    nearTo(x0, x1, x2);
    let sum = 0;
    for (let k = 0; k < nearCount; k++) {
      const i = near[k]!;
      const dr = sr[i]! - x0;
      const dg = sg[i]! - x1;
      const db = sb[i]! - x2;
      const r2 = dr * dr + dg * dg + db * db;
      if (r2 <= cut2) sum += wt[i]! * Math.exp(-r2 * inv2h2);
    }
    return sum;
  };
  // Seeds: the candidates themselves, heaviest first, at most 24 (each climbs to its mode; the
  // heavy ones are where a dense mode can be). A candidate within half a bandwidth of a seed
  // already taken would climb to the same mode: the ensemble finds most boundaries once per
  // member, so without this the 24 would be 8 boundaries three times over.
  const seeds: ShadowEdge[] = [];
  for (const edge of [...edges].sort((p, q) => q.weight - p.weight)) {
    if (seeds.length === 24) break;
    const close = seeds.some((q) =>
      hypotWithin(
        q.step[0] - edge.step[0],
        q.step[1] - edge.step[1],
        q.step[2] - edge.step[2],
        0.5 * bandwidthLog,
        true,
      ),
    );
    if (!close) seeds.push(edge);
  }
  const modes: { step: [number, number, number]; density: number }[] = [];
  for (const seed of seeds) {
    let x0 = seed.step[0];
    let x1 = seed.step[1];
    let x2 = seed.step[2];
    for (let it = 0; it < 20; it++) {
      nearTo(x0, x1, x2);
      let sw = 0;
      let a0 = 0;
      let a1 = 0;
      let a2 = 0;
      for (let k = 0; k < nearCount; k++) {
        const i = near[k]!;
        const dr = sr[i]! - x0;
        const dg = sg[i]! - x1;
        const db = sb[i]! - x2;
        const r2 = dr * dr + dg * dg + db * db;
        if (r2 > cut2) continue;
        const w = wt[i]! * Math.exp(-r2 * inv2h2);
        sw += w;
        a0 += w * sr[i]!;
        a1 += w * sg[i]!;
        a2 += w * sb[i]!;
      }
      if (!(sw > 0)) break;
      const m0 = a0 / sw;
      const m1 = a1 / sw;
      const m2 = a2 / sw;
      const moved = Math.hypot(m0 - x0, m1 - x1, m2 - x2);
      x0 = m0;
      x1 = m1;
      x2 = m2;
      if (moved < 1e-4) break;
    }
    const d = density(x0, x1, x2);
    const same = modes.find((m) =>
      hypotWithin(m.step[0] - x0, m.step[1] - x1, m.step[2] - x2, bandwidthLog, true),
    );
    if (same) {
      if (d > same.density) {
        same.density = d;
        same.step = [x0, x1, x2];
      }
    } else modes.push({ step: [x0, x1, x2], density: d });
  }
  modes.sort((p, q) => q.density - p.density);
  let totalWeight = 0;
  for (const e of edges) totalWeight += e.weight;
  return modes.slice(0, maxModes).map(({ step, density: dens }) => {
    let supportWeight = 0;
    for (let i = 0; i < ne; i++) {
      if (hypotWithin(sr[i]! - step[0], sg[i]! - step[1], sb[i]! - step[2], supportRadiusLog))
        supportWeight += wt[i]!;
    }
    return { step, density: dens, supportWeight, totalWeight };
  });
}
