export * from './rgb.js';
export * from './srgb.js';
export * from './luminance.js';
export * from './linearImage.js';
export * from './quantisation.js';
export * from './patchStatistics.js';
