/**
 * One segmentation of the analysis image into regions, and its shadow-shaped boundaries: SLIC
 * superpixels on the blurred log RGB → merged into regions of one colour → the region graph → the
 * boundaries whose step looks like a daylight shadow's. findPairs.ts runs several of these with
 * different seed grids (an ensemble) and lets them vote.
 */
import { regionGraph, type RegionGraph } from './regionGraph.js';
import { mergeRegions } from './regionMerge.js';
import { shadowLikeEdges, type ShadowEdge } from './shadowEdges.js';
import type { LogImages } from './logImages.js';
import { slicSuperpixels } from './superpixels.js';
import { scratchI32 } from './scratchBuffers.js';

/** Superpixel seed spacing: the analysis image's long side / 32 (≈ 10 px at 320 px). */
const SUPERPIXELS_PER_LONG_SIDE = 32;
/** SLIC compactness, log units per seed spacing: a 25 % step in light weighs one spacing. */
const SLIC_COMPACTNESS_LOG = 0.25;
const SLIC_ITERATIONS = 5;
/**
 * Superpixels merge into regions below this step (log RGB): under half the smallest shadow step
 * accepted (β_Y 0.6: ‖d‖ ≥ 0.51), so a penumbra row still separates shadow from sun.
 */
const MERGE_STEP_LOG = 0.2;
/**
 * Widest penumbra looked through, analysis pixels at 320 px: the sun's 0.53° disc makes a
 * penumbra 0.9 % of the occluder-to-ground distance wide; at the 1–10 m of a person or a tree seen
 * from a few metres that is a few pixels of a 320 px view, and SLIC rows add their own width.
 */
const MAX_PENUMBRA_PX = 5;
/** Superpixels smaller than this take no part in the edge test (analysis pixels). */
const MIN_EDGE_REGION_PX = 8;

export interface Segmentation {
  /** Per analysis pixel its region, −1 for no measurement. */
  labels: Int32Array;
  graph: RegionGraph;
  edges: ShadowEdge[];
  /** Pixels of each region, as one list ordered by region (offsets[r] … offsets[r + 1]). */
  offsets: Int32Array;
  pixels: Int32Array;
}

/**
 * @param size pixels per region (the region graph's sizes: they are the counts of each label)
 * @param pixels where the list is written (at least as long as the labelled pixels)
 */
function regionPixels(
  labels: Int32Array,
  count: number,
  size: Int32Array,
  pixels: Int32Array,
): { offsets: Int32Array; pixels: Int32Array } {
  const offsets = new Int32Array(count + 1);
  for (let r = 0; r < count; r++) offsets[r + 1] = offsets[r]! + size[r]!;
  const fill = offsets.slice(0, count);
  for (let p = 0; p < labels.length; p++) {
    const l = labels[p]!;
    if (l >= 0) {
      pixels[fill[l]!] = p;
      fill[l] = fill[l]! + 1;
    }
  }
  return { offsets, pixels: pixels.subarray(0, offsets[count]!) };
}

/**
 * @param seedOffset the SLIC seed grid's phase (fractions of the spacing; superpixels.ts)
 * @param analysisMaxSidePx the analysis image's long-side limit, which scales the penumbra width
 * @param member the segmentation's place in the ensemble: its labels and pixel lists are scratch
 *   of that name (scratchBuffers.ts), valid until the next call's segmentation of that member
 *   (proposePairs reads them only while it runs; its result holds none of them)
 */
export function segment(
  logs: LogImages,
  width: number,
  height: number,
  seedOffset: readonly [number, number],
  analysisMaxSidePx: number,
  member: number,
): Segmentation {
  const n = width * height;
  const grid = Math.max(4, Math.round(Math.max(width, height) / SUPERPIXELS_PER_LONG_SIDE));
  const sp = slicSuperpixels(logs.slic, grid, SLIC_COMPACTNESS_LOG, SLIC_ITERATIONS, seedOffset);
  // The merge reads only the superpixels' means, sizes and adjacency: no texture needed.
  const spGraph = regionGraph(sp.labels, sp.count, logs.raw, width, height, logs.logY, false);
  const merged = mergeRegions(spGraph, sp.labels, MERGE_STEP_LOG, scratchI32(`segment.${member}.labels`, n));
  const graph = regionGraph(merged.labels, merged.count, logs.raw, width, height, logs.logY);
  const edges = shadowLikeEdges(graph, MIN_EDGE_REGION_PX, MAX_PENUMBRA_PX * (analysisMaxSidePx / 320));
  return {
    labels: merged.labels,
    graph,
    edges,
    ...regionPixels(merged.labels, graph.count, graph.size, scratchI32(`segment.${member}.pixels`, n)),
  };
}
