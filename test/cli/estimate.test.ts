// Expected values: images made here from chosen linear colours, and the paper's Eq. 8–11 with
// Eq. 13 re-derived (docs/design.md) evaluated on the decoded pixel values in the test itself.
import { mkdtempSync, readFileSync, writeFileSync, cpSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parse } from 'csv-parse/sync';
import pngjs from 'pngjs';
import { beforeAll, describe, expect, it } from 'vitest';
import { lumbra, SPA_WORKED_EXAMPLE_ARGS } from './cliHarness.js';

const dir = mkdtempSync(join(tmpdir(), 'lumbra-cli-'));
const srgbDecode = (v: number) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4); // IEC 61966-2-1
const srgbEncode = (v: number) => (v <= 0.0031308 ? v * 12.92 : 1.055 * v ** (1 / 2.4) - 0.055);
const LIT = [0.42, 0.36, 0.27];
const SHADOW = [0.07, 0.075, 0.085];

/** A 64×32 image: left half LIT, right half SHADOW; 8-bit sRGB or 16-bit linear. */
function writeTestImage(file: string, bits: 8 | 16, swap = false): void {
  const png = new pngjs.PNG({
    width: 64,
    height: 32,
    bitDepth: bits,
    colorType: 6,
    inputColorType: 6,
    inputHasAlpha: true,
  } as pngjs.PNGOptions);
  const data = bits === 16 ? new Uint16Array(64 * 32 * 4) : Buffer.alloc(64 * 32 * 4);
  for (let y = 0; y < 32; y++) {
    for (let x = 0; x < 64; x++) {
      const colour = x < 32 !== swap ? LIT : SHADOW;
      const o = (y * 64 + x) * 4;
      for (let c = 0; c < 3; c++)
        data[o + c] = bits === 16 ? Math.round(colour[c]! * 65535) : Math.round(srgbEncode(colour[c]!) * 255);
      data[o + 3] = bits === 16 ? 65535 : 255;
    }
  }
  (png as unknown as { data: unknown }).data = data;
  writeFileSync(
    file,
    pngjs.PNG.sync.write(png, {
      bitDepth: bits,
      colorType: 6,
      inputColorType: 6,
      inputHasAlpha: true,
    } as pngjs.PNGOptions),
  );
}

beforeAll(() => {
  writeTestImage(join(dir, 'scene.png'), 8);
  writeTestImage(join(dir, 'linear.png'), 16);
  writeTestImage(join(dir, 'swapped.png'), 8, true);
  const full = readFileSync(join(dir, 'scene.png'));
  writeFileSync(join(dir, 'truncated.png'), full.subarray(0, Math.floor(full.length / 2)));
  writeFileSync(join(dir, 'not-an-image.png'), 'hello');
});

/** Eq. 8 (horizontal patch, V = 1), Eq. 10–11 and the re-derived Eq. 13 on the given linear means. */
function expected(lit: number[], shadow: number[], sunY: number, frameY: number) {
  const k = (Math.PI * frameY) / 0.25; // Eq. 10
  return [0, 1, 2].map((c) => {
    const beta = shadow[c]! / lit[c]!;
    const ratio = (1 - beta) / (beta * sunY); // Eq. 8
    const sky = k / (1 + sunY * ratio); // Eq. 13, re-derived
    return { beta, sky, sun: ratio * sky }; // Eq. 12
  });
}

const ARGS = ['--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', '40', '--sun-azimuth', '200'];

describe('lumbra estimate --image', () => {
  it('solves an 8-bit sRGB image (decoded before averaging)', async () => {
    const { code, stdout, stderr } = await lumbra(['estimate', '--image', join(dir, 'scene.png'), ...ARGS]);
    expect(stderr).toBe('');
    expect(code).toBe(0);
    const out = JSON.parse(stdout);
    expect(out.status).toBe('ok');
    const decodedLit = LIT.map((v) => srgbDecode(Math.round(srgbEncode(v) * 255) / 255));
    const decodedShadow = SHADOW.map((v) => srgbDecode(Math.round(srgbEncode(v) * 255) / 255));
    const lum = (c: number[]) => 0.2126 * c[0]! + 0.7152 * c[1]! + 0.0722 * c[2]!; // Eq. 11
    const want = expected(
      decodedLit,
      decodedShadow,
      Math.cos((40 * Math.PI) / 180),
      (lum(decodedLit) + lum(decodedShadow)) / 2,
    );
    for (let c = 0; c < 3; c++) {
      expect(out.beta[c]).toBeCloseTo(want[c]!.beta, 6);
      expect(out.sun.irradiance[c] / want[c]!.sun - 1).toBeCloseTo(0, 6);
      expect(out.sky.irradiance[c] / want[c]!.sky - 1).toBeCloseTo(0, 6);
    }
    expect(out.sun.direction_world[1]).toBeCloseTo(Math.cos((40 * Math.PI) / 180), 12);
    expect(out.pairs[0].lit).toMatchObject({ rect: [4, 4, 24, 24], pixels: 576, clipped_fraction: 0 });
  });

  it('reads a 16-bit linear PNG with --linear', async () => {
    const { code, stdout } = await lumbra([
      'estimate',
      '--image',
      join(dir, 'linear.png'),
      '--linear',
      ...ARGS,
    ]);
    expect(code).toBe(0);
    const out = JSON.parse(stdout);
    const q = (v: number) => Math.round(v * 65535) / 65535;
    expect(out.beta[2]).toBeCloseTo(q(SHADOW[2]!) / q(LIT[2]!), 6);
  });

  it('takes the sun from the SPA with --time --lat --lon', async () => {
    const { code, stdout } = await lumbra([
      'estimate',
      '--image',
      join(dir, 'scene.png'),
      '--lit',
      '4,4,24,24',
      '--shadow',
      '36,4,24,24',
      ...SPA_WORKED_EXAMPLE_ARGS,
    ]);
    expect(code).toBe(0);
    expect(JSON.parse(stdout).sun.zenith).toBeCloseTo(50.111622, 6); // NREL SPA worked example
  });

  it('reports swapped taps with a typed status, exit 3 and the measurements kept', async () => {
    const { code, stdout, stderr } = await lumbra(['estimate', '--image', join(dir, 'swapped.png'), ...ARGS]);
    expect(code).toBe(3);
    const out = JSON.parse(stdout);
    expect(out.status).toBe('no-valid-pair');
    expect(out.pairs[0].status).toBe('patches-swapped');
    expect(out.sun.irradiance).toBeNull();
    expect(out.pairs[0].lit.pixels).toBe(576);
    expect(stderr).toMatch(/swapped/);
  });

  it('has no sun term with the sun below the horizon, and keeps the pairs', async () => {
    const { code, stdout } = await lumbra([
      'estimate',
      '--image',
      join(dir, 'scene.png'),
      '--lit',
      '4,4,24,24',
      '--shadow',
      '36,4,24,24',
      '--sun-zenith',
      '95',
    ]);
    expect(code).toBe(0);
    const out = JSON.parse(stdout);
    expect(out.status).toBe('sun-below-horizon');
    expect(out.sun.irradiance).toEqual([0, 0, 0]);
    expect(out.pairs).toHaveLength(1);
  });

  it.each([
    [
      ['--image', 'IMG', '--lit', '40,4,30,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      2,
      /--lit #1: rectangle 40,4,30,24 is outside the 64×32 image/,
    ],
    [['--image', 'IMG', '--lit', '4,4,24,24', '--sun-zenith', '40'], 2, /at least one pair/],
    [
      [
        '--image',
        'IMG',
        '--lit',
        '4,4,24,24',
        '--shadow',
        '1,1,2,2',
        '--lit',
        '1,1,2,2',
        '--sun-zenith',
        '40',
      ],
      2,
      /every --lit needs a --shadow/,
    ],
    [
      ['--image', 'IMG', '--lit', '4,4,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      2,
      /expected a rectangle x,y,w,h/,
    ],
    [['--image', 'IMG', '--lit', '4,4,24,24', '--shadow', '36,4,24,24'], 2, /give the sun/],
    [
      [
        '--image',
        'IMG',
        '--lit',
        '4,4,24,24',
        '--shadow',
        '36,4,24,24',
        '--sun-zenith',
        '40',
        '--time',
        '2026-01-01T00:00:00Z',
      ],
      2,
      /one way only/,
    ],
    [
      ['--image', 'IMG', '--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', 'NaN'],
      2,
      /'NaN' is not a number/,
    ],
    [
      [
        '--image',
        'IMG',
        '--lit',
        '4,4,24,24',
        '--shadow',
        '36,4,24,24',
        '--sun-zenith',
        '40',
        '--mean-albedo',
        '0',
      ],
      2,
      /--mean-albedo: 0 is out of range/,
    ],
    [
      ['--image', '/nonexistent.png', '--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      1,
      /nonexistent.png: no such file/,
    ],
    [
      ['--image', 'TRUNC', '--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      1,
      /truncated.png: not a readable PNG/,
    ],
    [
      ['--image', 'JUNK', '--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      1,
      /not a PNG or JPEG/,
    ],
    [
      ['--image', 'IMG', '--linear', '--lit', '4,4,24,24', '--shadow', '36,4,24,24', '--sun-zenith', '40'],
      1,
      /--linear needs a 16-bit PNG/,
    ],
  ])('refuses %j with one clear line', async (args, status, message) => {
    const files: Record<string, string> = {
      IMG: join(dir, 'scene.png'),
      TRUNC: join(dir, 'truncated.png'),
      JUNK: join(dir, 'not-an-image.png'),
    };
    const { code, stderr } = await lumbra(['estimate', ...args.map((a) => files[a] ?? a)]);
    expect(code).toBe(status);
    expect(stderr).toMatch(message);
    expect(stderr.trim().split('\n')).toHaveLength(1);
  });
});

describe('lumbra estimate --recording', () => {
  const fixture = new URL('../fixtures/recordings/tiny', import.meta.url).pathname;

  it('gives one row per frame with the ground truth beside it; the sun/sky ratio within 2 %', async () => {
    const plot = join(dir, 'plot.svg');
    const { code, stdout } = await lumbra(['estimate', '--recording', fixture, '--raw', '--plot', plot]);
    expect(code).toBe(0);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    const manifest = JSON.parse(readFileSync(join(fixture, 'recording.json'), 'utf8'));
    expect(rows).toHaveLength(manifest.frames.length);
    for (const row of rows) {
      for (const c of ['r', 'g', 'b']) {
        const trueSun = Number(row[`true_sun_${c}`]);
        const trueSky = Number(row[`true_sky_${c}`]);
        const ratio = Number(row[`sun_${c}`]) / Number(row[`sky_${c}`]);
        // The absolute scale rests on Eq. 10's mean albedo; the ratio (Eq. 8) does not.
        if (trueSun > 0) expect(Math.abs(ratio / (trueSun / trueSky) - 1)).toBeLessThan(0.02);
        else expect(ratio).toBeLessThan(0.02);
      }
    }
    const svg = readFileSync(plot, 'utf8');
    expect(svg).toMatch(/^<svg/);
    expect((svg.match(/<path /g) ?? []).length).toBe(12); // 3 channels × (sun, sky) × (estimate, truth)
  });

  it('filters by default and says so in filter_status', async () => {
    const { stdout } = await lumbra(['estimate', '--recording', fixture]);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    expect(rows[0]!.filter_status).toBe('tracking');
  });

  it('keeps going past an unreadable frame, with a row that says so', async () => {
    const copy = join(dir, 'broken-recording');
    cpSync(fixture, copy, { recursive: true });
    const manifest = JSON.parse(readFileSync(join(copy, 'recording.json'), 'utf8'));
    writeFileSync(join(copy, manifest.frames[1].image), 'not a png');
    const { code, stdout, stderr } = await lumbra(['estimate', '--recording', copy]);
    // Exit status 4: some frames could not be used, the others were estimated.
    expect(code).toBe(4);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    expect(rows.map((r) => r.status)).toEqual([
      'ok',
      'unreadable-frame',
      ...rows.slice(2).map((r) => r.status),
    ]);
    expect(rows[1]!.reason).toMatch(/001\.png: not a PNG or JPEG/);
    expect(rows.slice(2).every((r) => r.status === 'ok')).toBe(true);
    expect(stderr).toMatch(/1 of \d+ frames could not be used, first frame 1: .*001\.png: not a PNG/);
    expect(stderr.trim().split('\n')).toHaveLength(1);
  });

  it('refuses a malformed recording with the file and field named', async () => {
    const bad = join(dir, 'bad-recording');
    cpSync(fixture, bad, { recursive: true });
    const manifest = JSON.parse(readFileSync(join(bad, 'recording.json'), 'utf8'));
    manifest.frames[0].camera.intrinsics.fx = -1;
    writeFileSync(join(bad, 'recording.json'), JSON.stringify(manifest));
    const { code, stderr } = await lumbra(['estimate', '--recording', bad]);
    expect(code).toBe(1);
    expect(stderr).toMatch(/recording\.json/);
    expect(stderr).toMatch(/frames\[0\]\.camera\.intrinsics\.fx/);
    const missing = await lumbra(['estimate', '--recording', join(dir, 'nothing-here')]);
    expect(missing.code).toBe(1);
    expect(missing.stderr).toMatch(/no such file/);
  });
});

describe('lumbra estimate --ground-albedo', () => {
  const lum = (c: ArrayLike<number>) => 0.2126 * c[0]! + 0.7152 * c[1]! + 0.0722 * c[2]!; // Eq. 11

  it('scales from the lit patch: Eq. 6 with the estimate gives the decoded lit luminance; a material name is its albedo', async () => {
    const run = async (extra: string[]) => {
      const r = await lumbra(['estimate', '--image', join(dir, 'scene.png'), ...ARGS, ...extra]);
      expect(r.code).toBe(0);
      return JSON.parse(r.stdout);
    };
    const off = await run([]);
    const on = await run(['--ground-albedo', '0.3']);
    const paving = await run(['--ground-albedo', 'paving']); // GROUND_MATERIALS.paving: 0.3
    expect(off.scale_source).toBe('mean-albedo');
    expect(on.scale_source).toBe('ground-albedo');
    expect(on.ground_albedo).toEqual([0.3]);
    expect(paving.sun.irradiance).toEqual(on.sun.irradiance);
    const decodedLit = LIT.map((v) => srgbDecode(Math.round(srgbEncode(v) * 255) / 255));
    const ns = Math.cos((40 * Math.PI) / 180);
    const predicted = [0, 1, 2].map(
      (c) => (0.3 / Math.PI) * (ns * on.sun.irradiance[c] + on.sky.irradiance[c]),
    ); // Eq. 6
    // 1e-6: lumbra decodes 8-bit sRGB through a float32 table (SRGB8_TO_LINEAR), as the test above.
    expect(lum(predicted) / lum(decodedLit) - 1).toBeCloseTo(0, 6);
    for (let c = 0; c < 3; c++) expect(on.sun_to_sky_ratio[c]).toBeCloseTo(off.sun_to_sky_ratio[c], 12);
  });

  it('recovers the fixture recording’s absolute truth with the ground’s albedo (its generator’s mean albedo, as luminance)', async () => {
    const fixture = new URL('../fixtures/recordings/tiny', import.meta.url).pathname;
    const manifest = JSON.parse(readFileSync(join(fixture, 'recording.json'), 'utf8'));
    const albedo = lum(manifest.frames[0].ground_truth.albedo_mean);
    const { code, stdout } = await lumbra([
      'estimate',
      '--recording',
      fixture,
      '--raw',
      '--ground-albedo',
      String(albedo),
    ]);
    expect(code).toBe(0);
    const rows = parse(stdout, { columns: true }) as Record<string, string>[];
    const of = (row: Record<string, string>, name: string) =>
      ['r', 'g', 'b'].map((c) => Number(row[`${name}_${c}`]));
    for (const row of rows.slice(0, 2)) {
      // Sunny frames: 8-bit noisy texture, light 4 % off white balance; measured 0.6 % (sun), 1.0 % (sky).
      expect(Math.abs(lum(of(row, 'sun')) / lum(of(row, 'true_sun')) - 1)).toBeLessThan(0.03);
      expect(Math.abs(lum(of(row, 'sky')) / lum(of(row, 'true_sky')) - 1)).toBeLessThan(0.03);
    }
  });

  it.each([
    [['--ground-albedo', 'tarmac'], /--ground-albedo: unknown material 'tarmac'; known: asphalt, concrete/],
    [['--ground-albedo', '0'], /--ground-albedo: 0 is out of range/],
    [['--ground-albedo', '1.5'], /--ground-albedo: 1.5 is out of range/],
    [['--ground-albedo', '0.3', '--mean-albedo', '0.3'], /give --mean-albedo or --ground-albedo, not both/],
  ])('refuses %j with one clear line (exit 2)', async (extra, message) => {
    const { code, stderr } = await lumbra(['estimate', '--image', join(dir, 'scene.png'), ...ARGS, ...extra]);
    expect(code).toBe(2);
    expect(stderr).toMatch(message);
    expect(stderr.trim().split('\n')).toHaveLength(1);
  });
});

describe('lumbra estimate --ground-albedo PAIR=…', () => {
  const fixture = new URL('../fixtures/recordings/tiny', import.meta.url).pathname;

  it('sets one pair’s albedo by its name; the same as a value for all when it is the only pair', async () => {
    const run = async (extra: string[]) => {
      const r = await lumbra(['estimate', '--recording', fixture, '--raw', ...extra]);
      expect(r.code).toBe(0);
      return r.stdout;
    };
    expect(await run(['--ground-albedo', 'ground=0.3'])).toBe(await run(['--ground-albedo', '0.3']));
    expect(await run(['--ground-albedo', 'ground=0.3'])).not.toBe(await run([]));
  });

  it.each([
    [['--ground-albedo', 'lawn=grass'], /there is no pair 'lawn' \(pairs: ground\)/],
    [['--ground-albedo', 'ground=0.3', '--ground-albedo', 'ground=0.2'], /pair 'ground' is given twice/],
    [['--ground-albedo', '0.3', '--ground-albedo', '0.2'], /give one value for all pairs/],
    [['--ground-albedo', '=0.3'], /names no pair before '='/],
  ])('refuses %j with one clear line (exit 2)', async (extra, message) => {
    const { code, stderr } = await lumbra(['estimate', '--recording', fixture, '--raw', ...extra]);
    expect(code).toBe(2);
    expect(stderr).toMatch(message);
    expect(stderr.trim().split('\n')).toHaveLength(1);
  });
});
