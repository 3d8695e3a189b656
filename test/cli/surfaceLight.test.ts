/**
 * `lumbra estimate --recording … --surface-light`: the planes' light taken off the patches
 * (src/estimate/occluderBounce.ts; the physics is tested in test/estimate/occluderBounce.test.ts).
 * Here: the flag reaches the estimate (a sunlit wall beside the lit patch lowers E⊥sun: its light
 * was read as sun), a plane no patch sees changes nothing (the same CSV, byte for byte), and what
 * it needs is asked for with a clear message.
 */
import { cpSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parse } from 'csv-parse/sync';
import { describe, expect, it } from 'vitest';
import { lumbra } from './cliHarness.js';

const tiny = new URL('../fixtures/recordings/tiny/', import.meta.url).pathname;
const L = 1e5;

function planesFile(dir: string, name: string, y0: number, y1: number): string {
  // A wall along x at z = −1.8, 0.6 m north of the lit disc (z = −1.2), its face toward the disc
  // turned to the sun (ŝ has z > 0).
  const file = join(dir, name);
  writeFileSync(
    file,
    JSON.stringify([
      {
        id: 'wall',
        polygon: [
          [-L, y0, -1.8],
          [L, y0, -1.8],
          [L, y1, -1.8],
          [-L, y1, -1.8],
        ],
      },
    ]),
  );
  return file;
}

const sunG = (csv: string): number[] =>
  (parse(csv, { columns: true }) as Record<string, string>[]).map((row) => Number(row.sun_g));

describe('lumbra estimate --surface-light', () => {
  it('takes the wall light off, changes nothing for a plane no patch sees, asks for what it needs', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'lumbra-surface-light-'));
    cpSync(tiny, dir, { recursive: true });
    const wall = planesFile(dir, 'wall.json', 0, 2);
    const buried = planesFile(dir, 'buried.json', -3, -1); // below the ground: hides no sky
    const common = ['estimate', '--recording', dir, '--raw', '--ground-albedo', '0.3'];
    const plain = await lumbra([...common, '--planes', wall]);
    const lit = await lumbra([...common, '--planes', wall, '--surface-light']);
    expect(plain.code).toBe(0);
    expect(lit.code).toBe(0);
    const before = sunG(plain.stdout);
    const after = sunG(lit.stdout);
    expect(after.length).toBe(before.length);
    for (let i = 0; i < before.length; i++) expect(after[i]!).toBeLessThan(before[i]!);
    const none = await lumbra([...common, '--planes', buried, '--surface-light']);
    expect(none.code).toBe(0);
    expect(none.stdout).toBe((await lumbra([...common, '--planes', buried])).stdout);

    const noAlbedo = await lumbra(['estimate', '--recording', dir, '--planes', wall, '--surface-light']);
    expect(noAlbedo.code).toBe(2);
    expect(noAlbedo.stderr).toMatch(/--surface-light: needs --ground-albedo/);
    const noPlanes = await lumbra([...common, '--surface-light']);
    expect(noPlanes.code).toBe(2);
    expect(noPlanes.stderr).toMatch(/--surface-light: the recording has no planes/);
    const auto = await lumbra([...common, '--planes', wall, '--surface-light', '--auto']);
    expect(auto.code).toBe(2);
    expect(auto.stderr).toMatch(/not to --auto/);
    const image = await lumbra(['estimate', '--image', 'x.png', '--surface-light']);
    expect(image.code).toBe(2);
    expect(image.stderr).toMatch(/apply to --recording only/);
    // Nothing said about light transport when the recording does not state it.
    expect(lit.stderr).not.toMatch(/direct light only/);
  }, 120_000);

  it('warns when the recording says its frames hold direct light only', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'lumbra-surface-light-direct-'));
    cpSync(tiny, dir, { recursive: true });
    const manifestFile = join(dir, 'recording.json');
    const manifest = JSON.parse(readFileSync(manifestFile, 'utf8')) as { app?: Record<string, unknown> };
    manifest.app = { ...(manifest.app ?? { name: 'test' }), light_transport: 'direct' };
    writeFileSync(manifestFile, JSON.stringify(manifest));
    const wall = planesFile(dir, 'wall.json', 0, 2);
    const run = await lumbra([
      'estimate',
      '--recording',
      dir,
      '--raw',
      '--ground-albedo',
      '0.3',
      '--planes',
      wall,
      '--surface-light',
    ]);
    expect(run.code).toBe(0);
    expect(run.stderr).toMatch(/--surface-light: the recording says its frames hold direct light only/);
  }, 120_000);
});
