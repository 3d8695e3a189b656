// Solar geometry: the NREL SPA and its ΔT, the public position API.
export * from './spa.js';
export * from './spaTables.js';
export * from './deltaT.js';
export * from './solarPosition.js';
export * from './sunDirection.js';
export * from './magneticDeclination.js';
export * from './heading.js';
export * from './shadowHeading.js';
