// References: the NREL SPA worked example (Reda & Andreas 2004, Table A5.1; docs/design.md) and the
// pvlib rows in test/fixtures/reference/sun-positions-pvlib.csv (pvlib.spa, NREL SPA), 1e-6°.
import { readFileSync } from 'node:fs';
import { parse } from 'csv-parse/sync';
import { describe, expect, it } from 'vitest';
import { PVLIB_CSV_URL } from '../reference/sunPositionsPvlib.js';
import { lumbra, SPA_WORKED_EXAMPLE_ARGS } from './cliHarness.js';

const WORKED = SPA_WORKED_EXAMPLE_ARGS;

describe('lumbra sun', () => {
  it('gives the NREL worked example (negative longitude unquoted, a zone offset in the time)', async () => {
    const { code, stdout, stderr } = await lumbra(['sun', ...WORKED]);
    expect(stderr).toBe('');
    expect(code).toBe(0);
    const out = JSON.parse(stdout);
    expect(out.apparent_zenith).toBeCloseTo(50.111622, 6);
    expect(out.azimuth).toBeCloseTo(194.340241, 6);
    expect(out.time).toBe('2003-10-17T19:30:30.000Z');
    // direction_world: x east, y up, −z north, from the apparent position.
    const z = (out.apparent_zenith * Math.PI) / 180;
    const a = (out.azimuth * Math.PI) / 180;
    expect(out.direction_world[0]).toBeCloseTo(Math.sin(z) * Math.sin(a), 12);
    expect(out.direction_world[1]).toBeCloseTo(Math.cos(z), 12);
    expect(out.direction_world[2]).toBeCloseTo(-Math.sin(z) * Math.cos(a), 12);
  });

  it('runs a CSV through stdin and matches pvlib to 1e-6° on every row', async () => {
    const text = readFileSync(PVLIB_CSV_URL, 'utf8');
    const { code, stdout, stderr } = await lumbra(['sun', '--csv', '-'], text);
    expect(code).toBe(0);
    expect(stderr).toMatch(/appended as zenith_lumbra, apparent_zenith_lumbra, azimuth_lumbra/);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    expect(rows).toHaveLength(400);
    for (const row of rows) {
      expect(Math.abs(Number(row.zenith_lumbra) - Number(row.zenith))).toBeLessThan(1e-6);
      expect(Math.abs(Number(row.apparent_zenith_lumbra) - Number(row.apparent_zenith))).toBeLessThan(1e-6);
      const dAz = Math.abs(Number(row.azimuth_lumbra) - Number(row.azimuth));
      expect(Math.min(dAz, 360 - dAz)).toBeLessThan(1e-6);
      expect(row.azimuth_lumbra!.replace(/^-?0?\.?0*/, '').replace('.', '').length).toBeGreaterThanOrEqual(
        10,
      );
    }
  });

  it('keeps extra columns and fills in absent optional ones', async () => {
    const { code, stdout } = await lumbra(
      ['sun', '--csv', '-'],
      'site,time,latitude,longitude\nA,2026-06-21T12:00:00Z,55.7,12.6\n',
    );
    expect(code).toBe(0);
    const [row] = parse(stdout, { columns: true }) as Record<string, string>[];
    expect(row!.site).toBe('A');
    expect(Number(row!.zenith)).toBeGreaterThan(30);
  });

  it.each([
    [['--time', '2026-06-21T12:00:00Z', '--lat', '95', '--lon', '0'], /--lat: 95 is out of range/],
    [
      ['--time', 'yesterday', '--lat', '0', '--lon', '0'],
      /--time: 'yesterday' is not 'now' or an ISO 8601 time/,
    ],
    [['--time', '2026-06-21T12:00:00', '--lat', '0', '--lon', '0'], /add Z for UTC/],
    [['--time', '2026-02-30T12:00:00Z', '--lat', '0', '--lon', '0'], /not a valid date/],
    [['--time', '2026-06-21T12:00:00Z', '--lat', '0'], /--lon is required/],
    [['--time', '2026-06-21T12:00:00Z', '--lat', 'north', '--lon', '0'], /'north' is not a number/],
    [['--frobnicate'], /Unknown option '--frobnicate'/],
  ])('refuses %j with one clear line', async (args, message) => {
    const { code, stdout, stderr } = await lumbra(['sun', ...args]);
    expect(code).toBe(2);
    expect(stdout).toBe('');
    expect(stderr).toMatch(message);
    expect(stderr.trim().split('\n')).toHaveLength(1);
  });

  it('names the line and column of a bad CSV value, and a missing file', async () => {
    const bad = await lumbra(
      ['sun', '--csv', '-'],
      'time,latitude,longitude\n2026-06-21T12:00:00Z,0,0\n2026-06-21T12:00:00Z,91,0\n',
    );
    // A bad cell is a problem of the file (exit status 1), not of the arguments (2).
    expect(bad.code).toBe(1);
    expect(bad.stderr).toMatch(/stdin line 3, column latitude: 91 is out of range/);
    const missing = await lumbra(['sun', '--csv', '/nonexistent/file.csv']);
    expect(missing.code).toBe(1);
    expect(missing.stderr).toMatch(/no such file/);
    const noColumn = await lumbra(['sun', '--csv', '-'], 'when,lat,lon\n1,2,3\n');
    expect(noColumn.stderr).toMatch(/no 'time' column/);
  });

  it('prints help for the command and for lumbra', async () => {
    expect((await lumbra(['sun', '--help'])).stdout).toMatch(/Usage:\n {2}lumbra sun --time ISO/);
    expect((await lumbra(['--help'])).stdout).toMatch(/Commands:/);
    expect((await lumbra(['nonsense'])).code).toBe(2);
  });
});
