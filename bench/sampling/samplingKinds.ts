/** The frame sources of the sampling benchmark (bench/sampling/samplingPage.ts says what each is). */
export const SOURCE_KINDS = [
  'xr-texture',
  'video',
  'video-worker',
  'video-frame',
  'image-bitmap',
  'typed-array',
  'image-data',
] as const;
export type SourceKind = (typeof SOURCE_KINDS)[number];
export type BenchMode = 'paced' | 'unpaced' | 'naive';
