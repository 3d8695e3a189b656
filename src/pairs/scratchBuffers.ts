/**
 * Typed buffers that proposePairs reuses from one call to the next: the analysis-sized scratch of
 * its passes (log images, SLIC's distances and lattice, fill stacks) is several megabytes per
 * call, and fresh buffers that size cost their allocation, zeroing, page faults and collection on
 * every call. A buffer is handed out by name and length; its contents are whatever the last user
 * left (the caller fills what it reads), and nothing handed out here may reach proposePairs' result.
 * proposePairs is synchronous and each worker has its own module instance, so two users of one
 * name never overlap. The price: the pool stays allocated between calls (about 7 MB for a
 * 320 × 213 analysis image; a call at another size replaces the buffers it uses).
 */
const pool = new Map<string, Float32Array | Float64Array | Int32Array | Uint8Array>();

type TypedArrayConstructor<T> = new (length: number) => T;

function take<T extends Float32Array | Float64Array | Int32Array | Uint8Array>(
  kind: TypedArrayConstructor<T>,
  name: string,
  length: number,
): T {
  const held = pool.get(name);
  if (held instanceof kind && held.length === length) return held;
  const made = new kind(length);
  pool.set(name, made);
  return made;
}

export const scratchF32 = (name: string, length: number): Float32Array => take(Float32Array, name, length);
export const scratchF64 = (name: string, length: number): Float64Array => take(Float64Array, name, length);
export const scratchI32 = (name: string, length: number): Int32Array => take(Int32Array, name, length);
export const scratchU8 = (name: string, length: number): Uint8Array => take(Uint8Array, name, length);
