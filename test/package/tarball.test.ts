/**
 * The package as a user gets it: `npm pack`, then installed (offline, test/package/offlineInstall.ts)
 * into a fresh CommonJS project and a fresh ESM project, each type-checked with the repository's
 * tsc (strict, NodeNext, the package's own .d.ts checked too) and run with node:
 * - CommonJS: `require('lumbra')` (Node ≥ 20.19's require(esm)) gives the NREL SPA paper's
 *   worked example (Reda & Andreas 2004, Table A4.1: topocentric zenith 50.11162°, azimuth
 *   194.34024°) and an estimate;
 * - ESM: the same through `import`, `lumbra/node` and `lumbra/recording/schema.json`, and the
 *   `lumbra` bin from node_modules/.bin;
 * - every ```ts block of the shipped README.md, docs/app.md and docs/rendering.md compiles
 *   against the installed package, as a user would paste it;
 * - Vite builds pages from the installed package: one importing only `DaylightFilter` carries no
 *   World Magnetic Model (one importing `magneticDeclination` does: the check can fail), and
 *   examples/three-minimal builds, with its size for lumbra alone (three external) printed;
 * - that example, served as built, renders in Chromium (WebGL2 on SwiftShader): the background is
 *   the frame (median difference ≤ 2/255), the sphere's brightest pixel is ρ/π·(E⊥sun + E⊥sky·
 *   (1 + cos θ)/2) within −10 %/+12 % (θ the sun's zenith; specular on top), and its shadow on
 *   the paving has Eq. 15's colour: in the umbra, ratio_blue / ratio_red = β_b / β_r ±15 %,
 *   β_c = V*E⊥sky,c / ((n·ŝ)E⊥sun,c + V*E⊥sky,c), and depth between 0.4 β and 1.15 β (the
 *   sphere also hides part of the sky there).
 * Also: the tarball's source maps carry their sources, and the README's links and images point
 * at files in the package.
 */
import { execFile } from 'node:child_process';
import {
  cpSync,
  existsSync,
  mkdirSync,
  mkdtempSync,
  readdirSync,
  readFileSync,
  rmSync,
  statSync,
  writeFileSync,
} from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative } from 'node:path';
import { gzipSync } from 'node:zlib';
import { promisify } from 'node:util';
import jpeg from 'jpeg-js';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { Matrix4, PerspectiveCamera, Vector3 } from 'three';
import { build, preview } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { CHROMIUM_ARGS, CHROMIUM_PATH, REPO_ROOT, srgb8ToLinear } from '../browser/harness.js';
import { installOffline } from './offlineInstall.js';

const run = promisify(execFile);
const TSC = join(REPO_ROOT, 'node_modules/typescript/bin/tsc');
// Versions the repository's lock holds (offlineInstall checks them).
const THREE = { three: '0.187.0', '@types/three': '0.187.0', '@types/node': '20.19.43' };

let work: string;
let tarball: string;
const cjs = () => join(work, 'cjs');
const esm = () => join(work, 'esm');
const installed = () => join(esm(), 'node_modules/lumbra');

beforeAll(async () => {
  if (!existsSync(join(REPO_ROOT, 'dist/index.js')))
    throw new Error('dist/ is missing: run `npm run build` first');
  work = mkdtempSync(join(tmpdir(), 'lumbra-package-'));
  const { stdout } = await run('npm', ['pack', '--json', '--pack-destination', work, '--loglevel=error'], {
    cwd: REPO_ROOT,
  });
  tarball = join(work, (JSON.parse(stdout) as { filename: string }[])[0]!.filename);
  mkdirSync(cjs());
  mkdirSync(esm());
  await Promise.all([
    installOffline(REPO_ROOT, tarball, {
      dir: cjs(),
      packageJson: { name: 'cjs-check', private: true, type: 'commonjs' },
      extra: { '@types/node': THREE['@types/node'] },
    }),
    installOffline(REPO_ROOT, tarball, {
      dir: esm(),
      packageJson: { name: 'esm-check', private: true, type: 'module' },
      extra: THREE,
    }),
  ]);
  // Every TypeScript source of each project, checked by one tsc run per project, both at once.
  writeFileSync(join(cjs(), 'script.ts'), SCRIPT);
  writeFileSync(join(esm(), 'script.ts'), ESM_SCRIPT);
  snippetCount = writeSnippets(join(esm(), 'snippets'));
  cpSync(join(REPO_ROOT, 'examples/three-minimal'), join(esm(), 'three-minimal'), { recursive: true });
  // The user's own .d.ts settings: the CommonJS project checks the package's .d.ts too
  // (skipLibCheck off); the ESM one, with @types/three in it, skips them as Vite's templates do.
  cjsTypes = settle(typecheck(cjs(), tsconfig(cjs(), ['script.ts'], { skipLibCheck: false })));
  esmTypes = settle(
    typecheck(
      esm(),
      tsconfig(esm(), ['script.ts', 'snippets', 'three-minimal/main.ts'], { skipLibCheck: true }),
    ),
  );
  await Promise.all([cjsTypes, esmTypes]);
}, 420_000);

let snippetCount = 0;
let cjsTypes: Promise<string | null>;
let esmTypes: Promise<string | null>;

/** The error's message, or null when it resolved. */
function settle(promise: Promise<void>): Promise<string | null> {
  return promise.then(
    () => null,
    (error: Error) => error.message,
  );
}

/** Writes every ```ts block of the shipped docs as its own module; returns how many. */
function writeSnippets(dir: string): number {
  mkdirSync(dir, { recursive: true });
  let count = 0;
  for (const doc of ['README.md', 'docs/app.md', 'docs/rendering.md']) {
    const text = readFileSync(join(installed(), doc), 'utf8');
    for (const [, code] of text.matchAll(/```ts\n([\s\S]*?)```/g))
      writeFileSync(join(dir, `${doc.replace(/\W/g, '_')}_${count++}.ts`), `${code}\nexport {};\n`);
  }
  return count;
}

afterAll(() => {
  if (work) rmSync(work, { recursive: true, force: true });
});

function tsconfig(dir: string, include: string[], options: Record<string, unknown> = {}): string {
  const file = join(dir, `tsconfig.${include[0]!.replace(/\W/g, '_')}.json`);
  const compilerOptions = {
    target: 'ES2022',
    module: 'NodeNext',
    moduleResolution: 'NodeNext',
    lib: ['ES2022', 'DOM', 'DOM.Iterable'],
    strict: true,
    types: ['node'],
    outDir: 'out',
    ...options,
  };
  writeFileSync(file, JSON.stringify({ compilerOptions, include }, null, 2));
  return file;
}

/** tsc's limit: a strict check of the installed package took over 120 s once at load 20. */
const TSC_TIMEOUT_MS = 300_000;

async function typecheck(dir: string, project: string): Promise<void> {
  try {
    await run('node', [TSC, '-p', project], { cwd: dir, timeout: TSC_TIMEOUT_MS });
  } catch (error) {
    const e = error as { stdout?: string; stderr?: string; killed?: boolean; signal?: string };
    const how = e.killed
      ? ` (killed by ${e.signal ?? 'a signal'}: the ${TSC_TIMEOUT_MS / 1000} s limit)`
      : '';
    throw new Error(`tsc -p ${relative(dir, project)} failed${how}:\n${e.stdout ?? ''}${e.stderr ?? ''}`, {
      cause: error,
    });
  }
}

function filesUnder(dir: string): string[] {
  return readdirSync(dir, { recursive: true, encoding: 'utf8' })
    .map((f) => join(dir, f))
    .filter((f) => statSync(f).isFile());
}

// The user's script, the same source for both projects (tsc emits require() or import).
const SCRIPT = `
import { DaylightFilter, estimateDaylight, solarPosition } from 'lumbra';

const p = solarPosition({
  timeMs: Date.UTC(2003, 9, 17, 19, 30, 30), latitudeDeg: 39.742476, longitudeDeg: -105.1786,
  elevationM: 1830.14, pressureMbar: 820, temperatureC: 11, deltaTSeconds: 67,
});
const estimate = estimateDaylight({
  pairs: [{ lit: { meanLinear: [0.42, 0.36, 0.27], pixelCount: 400 }, shadow: { meanLinear: [0.07, 0.075, 0.085], pixelCount: 400 } }],
  sunDirectionWorld: [0.3, 0.8, -0.5],
  frameMeanLuminance: 0.21,
});
const live = new DaylightFilter().update(estimate);
console.log(JSON.stringify({ zenithDeg: p.apparentZenithDeg, azimuthDeg: p.azimuthDeg, status: estimate.status, hasEstimate: live.hasEstimate }));
`;

const ESM_SCRIPT = `${SCRIPT}
import { decodeImageFile } from 'lumbra/node';
import schema from 'lumbra/recording/schema.json' with { type: 'json' };
const image = await decodeImageFile(process.argv[2]!);
console.error(JSON.stringify({ width: image.width, height: image.height, schema: typeof schema }));
`;

function expectScriptOutput(stdout: string): void {
  const out = JSON.parse(stdout) as {
    zenithDeg: number;
    azimuthDeg: number;
    status: string;
    hasEstimate: boolean;
  };
  expect(out.zenithDeg).toBeCloseTo(50.11162, 5);
  expect(out.azimuthDeg).toBeCloseTo(194.34024, 5);
  expect(out.status).toBe('ok');
  expect(out.hasEstimate).toBe(true);
}

describe('the packed package', () => {
  it('ships source maps that carry their sources, and every file the README links to', () => {
    const maps = filesUnder(installed()).filter((f) => f.endsWith('.map'));
    expect(maps.length).toBeGreaterThan(50);
    for (const file of maps) {
      const map = JSON.parse(readFileSync(file, 'utf8')) as {
        sources: string[];
        sourcesContent?: (string | null)[];
      };
      expect(map.sourcesContent?.length, file).toBe(map.sources.length);
      expect(
        map.sourcesContent!.every((s) => typeof s === 'string' && s.length > 0),
        file,
      ).toBe(true);
    }
    const readme = readFileSync(join(installed(), 'README.md'), 'utf8');
    const links = [...readme.matchAll(/\]\(([^)\s#]+)(?:#[^)]*)?\)/g)]
      .map((m) => m[1]!)
      .filter((l) => !/^[a-z]+:/.test(l));
    expect(links.length).toBeGreaterThan(10);
    const missing = links.filter((l) => !existsSync(join(installed(), l)));
    expect(missing).toEqual([]);
    for (const file of filesUnder(join(installed(), 'dist')).filter((f) => f.endsWith('.d.ts'))) {
      for (const [, doc] of readFileSync(file, 'utf8').matchAll(/\b(docs\/[\w./-]+\.md)\b/g))
        expect(existsSync(join(installed(), doc!)), `${relative(installed(), file)} cites ${doc}`).toBe(true);
      expect(readFileSync(file, 'utf8'), file).not.toMatch(/\bDESIGN\.md\b/);
    }
  });

  it('works from a fresh CommonJS project: type-checks, then require("lumbra") runs', async () => {
    expect(await cjsTypes).toBeNull();
    const emitted = readFileSync(join(cjs(), 'out/script.js'), 'utf8');
    expect(emitted).toContain('require("lumbra")');
    const { stdout } = await run('node', ['out/script.js'], { cwd: cjs() });
    expectScriptOutput(stdout);
  });

  it('works from a fresh ESM project: import, lumbra/node, the schema and the bin', async () => {
    expect(await esmTypes).toBeNull();
    const frame = join(REPO_ROOT, 'examples/three-minimal/frame.jpg');
    const { stdout, stderr } = await run('node', ['out/script.js', frame], { cwd: esm() });
    expectScriptOutput(stdout);
    expect(JSON.parse(stderr)).toEqual({ width: 480, height: 270, schema: 'object' });
    const sun = await run(
      join(esm(), 'node_modules/.bin/lumbra'),
      ['sun', '--time', '2003-10-17T19:30:30Z', '--lat', '39.742476', '--lon', '-105.1786'],
      { cwd: esm() },
    );
    expect(sun.stdout).toMatch(/apparent_zenith/);
  });

  it('compiles every ```ts block of the shipped README.md, docs/app.md and docs/rendering.md', async () => {
    // (Checked in beforeAll with the project's other sources: the error names the block's file.)
    expect(snippetCount).toBeGreaterThanOrEqual(5);
    expect(await esmTypes).toBeNull();
  });
});

interface Bundle {
  bytes: number;
  gzipBytes: number;
  text: string;
}

async function viteBuild(root: string, external: string[] = []): Promise<Bundle> {
  await build({
    root,
    configFile: false,
    logLevel: 'error',
    build: { outDir: 'dist', emptyOutDir: true, rollupOptions: { external } },
  });
  const js = filesUnder(join(root, 'dist')).filter((f) => f.endsWith('.js'));
  const text = js.map((f) => readFileSync(f, 'utf8')).join('\n');
  return { bytes: Buffer.byteLength(text), gzipBytes: gzipSync(text).length, text };
}

function page(dir: string, code: string): string {
  const root = join(esm(), 'pages', dir);
  mkdirSync(root, { recursive: true });
  writeFileSync(join(root, 'index.html'), '<!doctype html><script type="module" src="./main.js"></script>\n');
  writeFileSync(join(root, 'main.js'), code);
  return root;
}

describe('Vite pages built from the installed package', () => {
  it('a page that imports only DaylightFilter carries no World Magnetic Model', async () => {
    const filterOnly = await viteBuild(
      page('filter', "import { DaylightFilter } from 'lumbra';\nwindow.f = new DaylightFilter();\n"),
    );
    const magnetic = await viteBuild(
      page('magnetic', "import { magneticDeclination } from 'lumbra';\nwindow.f = magneticDeclination;\n"),
    );
    console.log(
      `Vite, lumbra's DaylightFilter alone: ${filterOnly.bytes} B (${filterOnly.gzipBytes} B gzip); with magneticDeclination: ${magnetic.bytes} B (${magnetic.gzipBytes} B gzip)`,
    );
    expect(magnetic.text.includes('WMM-2025'), 'the control has the WMM').toBe(true); // the model's name
    expect(filterOnly.text.includes('WMM'), 'DaylightFilter alone has the WMM').toBe(false);
    expect(filterOnly.bytes).toBeLessThan(10_000);
  });

  it("a page's WorkerPatchSampler (lumbra/gpu) starts its worker from the installed package", async () => {
    // The worker module is found by `new URL('./samplerWorker.js', import.meta.url)` inside the
    // package: Vite must emit it as its own chunk, and the worker must get its WebGL2 context.
    const root = page(
      'worker-sampler',
      [
        "import { WorkerPatchSampler } from 'lumbra/gpu';",
        'const sampler = new WorkerPatchSampler();',
        'sampler.ready.then(',
        '  () => { window.result = { status: sampler.status, renderer: sampler.renderer }; },',
        '  (e) => { window.result = { status: sampler.status, problem: String(e) }; },',
        ');',
        '',
      ].join('\n'),
    );
    await viteBuild(root);
    const chunks = filesUnder(join(root, 'dist')).filter((f) => f.endsWith('.js'));
    expect(chunks.length, 'the page and its worker, two scripts').toBeGreaterThanOrEqual(2);
    const server = await preview({
      root,
      configFile: false,
      logLevel: 'error',
      preview: { host: '127.0.0.1', port: 0 },
    });
    const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
    const messages: string[] = [];
    try {
      const tab = await browser.newPage();
      tab.on('pageerror', (e) => messages.push(`error: ${e.message}`));
      tab.on('response', (r) => {
        if (r.status() >= 400 && !r.url().endsWith('/favicon.ico'))
          messages.push(`${r.status()}: ${r.url()}`);
      });
      await tab.goto(server.resolvedUrls!.local[0]!);
      await tab.waitForFunction(() => (window as { result?: unknown }).result !== undefined, undefined, {
        timeout: 60_000,
      });
      const result = (await tab.evaluate(() => (window as { result?: unknown }).result)) as {
        status: string;
        renderer?: string;
        problem?: string;
      };
      console.log(`WorkerPatchSampler from the installed package: ${JSON.stringify(result)}`);
      expect(result.status, result.problem).toBe('ready');
    } finally {
      await browser.close();
      await new Promise<void>((resolve) => server.httpServer.close(() => resolve()));
    }
    expect(messages).toEqual([]);
  });

  it('builds examples/three-minimal and renders it in Chromium: the frame, a sunlit sphere, an Eq. 15 shadow', async () => {
    const root = join(esm(), 'three-minimal');
    expect(await esmTypes).toBeNull(); // main.ts type-checks against the installed package
    const lumbraAlone = await viteBuild(root, ['three']);
    expect(lumbraAlone.text.includes('THREE.WebGLRenderer:'), 'three.js is bundled').toBe(false); // it is outside
    const full = await viteBuild(root);
    console.log(
      `Vite, examples/three-minimal: lumbra/three alone (three external) ${lumbraAlone.bytes} B (${lumbraAlone.gzipBytes} B gzip); whole page with three ${full.bytes} B (${full.gzipBytes} B gzip)`,
    );
    const server = await preview({
      root,
      configFile: false,
      logLevel: 'error',
      preview: { host: '127.0.0.1', port: 0 },
    });
    const browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
    let png: Buffer;
    const messages: string[] = [];
    try {
      const context = await browser.newContext({
        viewport: { width: 480, height: 320 },
        deviceScaleFactor: 1,
      });
      const tab = await context.newPage();
      // Every console line and failed request, except the browser's own favicon probe.
      tab.on('console', (m) => {
        if (!m.text().startsWith('Failed to load resource')) messages.push(`${m.type()}: ${m.text()}`);
      });
      tab.on('response', (r) => {
        if (r.status() >= 400 && !r.url().endsWith('/favicon.ico'))
          messages.push(`${r.status()}: ${r.url()}`);
      });
      tab.on('pageerror', (e) => messages.push(`error: ${e.message}`));
      await tab.goto(server.resolvedUrls!.local[0]!);
      await tab.waitForFunction(() => document.querySelector('#status')?.textContent === 'ready', undefined, {
        timeout: 60_000,
      });
      await tab.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      png = await tab.locator('#view').screenshot();
    } finally {
      await browser.close();
      await new Promise<void>((resolve) => server.httpServer.close(() => resolve()));
    }
    expect(messages.filter((m) => !m.startsWith('debug'))).toEqual([]); // no warning, no error
    const shot = PNG.sync.read(png);
    const frame = jpeg.decode(readFileSync(join(root, 'frame.jpg')), { useTArray: true });
    expect([shot.width, shot.height]).toEqual([480, 270]);
    expect([frame.width, frame.height]).toEqual([480, 270]);

    // The sphere's outline on screen, from the example's own camera (projected here in Node).
    const source = readFileSync(join(root, 'main.ts'), 'utf8');
    const worldFromCamera = JSON.parse(
      /worldFromCamera: (\[[^\]]+\])/.exec(source)![1]!.replace(/,\s*\]/, ']'),
    ) as number[];
    const camera = new PerspectiveCamera(
      (2 * Math.atan(135 / 369.567591315) * 180) / Math.PI,
      480 / 270,
      0.05,
      100,
    );
    new Matrix4().fromArray(worldFromCamera).decompose(camera.position, camera.quaternion, camera.scale);
    camera.updateMatrixWorld();
    const centre = new Vector3(0.3, 0.25, -2.954);
    const toPx = (v: Vector3) => {
      const p = v.clone().project(camera);
      return [(p.x + 1) * 240, (1 - p.y) * 135];
    };
    const [cx, cy] = toPx(centre);
    const right = new Vector3().setFromMatrixColumn(camera.matrixWorld, 0).multiplyScalar(0.25);
    const radiusPx =
      Math.hypot(toPx(centre.clone().add(right))[0]! - cx!, toPx(centre.clone().add(right))[1]! - cy!) * 1.1 +
      2;
    const inSphere = (x: number, y: number) => Math.hypot(x + 0.5 - cx!, y + 0.5 - cy!) < radiusPx;

    const E_SUN = [4.854, 4.704, 4.53];
    const E_SKY = [0.815, 0.941, 1.087];
    const SUN = [0.165311034, 0.837456413, 0.52090212];
    const V_BEFORE = 0.62;
    const beta = E_SUN.map((sun, c) => (V_BEFORE * E_SKY[c]!) / (SUN[1]! * sun + V_BEFORE * E_SKY[c]!));
    const differences: number[] = [];
    let brightest = 0;
    const umbra: { r: number; g: number; b: number }[] = [];
    for (let y = 0; y < 270; y++) {
      for (let x = 0; x < 480; x++) {
        const i = 4 * (y * 480 + x);
        const render = [shot.data[i]!, shot.data[i + 1]!, shot.data[i + 2]!];
        const video = [frame.data[i]!, frame.data[i + 1]!, frame.data[i + 2]!];
        if (inSphere(x, y)) {
          brightest = Math.max(brightest, srgb8ToLinear(render[1]!));
          continue;
        }
        differences.push(Math.abs(render[1]! - video[1]!));
        const ratio = render.map((v, c) => srgb8ToLinear(v) / Math.max(srgb8ToLinear(video[c]!), 1e-6));
        if (video[1]! > 60 && ratio[1]! < 1.5 * beta[1]!)
          umbra.push({ r: ratio[0]!, g: ratio[1]!, b: ratio[2]! });
      }
    }
    const median = (values: number[]) => values.sort((a, b) => a - b)[values.length >> 1]!;
    // Background: the frame itself (two JPEG decoders, ±1–2 levels).
    expect(median(differences)).toBeLessThanOrEqual(2);
    // Lit: ρ/π·((n·ŝ)E⊥sun + E⊥sky·(1 + cos θ)/2) at the normal facing the sun, green channel.
    const albedo = srgb8ToLinear(0xbc);
    const expected = (albedo / Math.PI) * (E_SUN[1]! + (E_SKY[1]! * (1 + SUN[1]!)) / 2);
    expect(brightest).toBeGreaterThan(0.9 * expected);
    expect(brightest).toBeLessThan(1.12 * expected);
    // Shadow: present, as deep as Eq. 15 makes it, and bluer by β_b/β_r.
    expect(umbra.length).toBeGreaterThan(150);
    const depth = median(umbra.map((u) => u.g));
    expect(depth).toBeGreaterThan(0.4 * beta[1]!);
    expect(depth).toBeLessThan(1.15 * beta[1]!);
    const blueOverRed = median(umbra.map((u) => u.b / u.r));
    expect(blueOverRed / (beta[2]! / beta[0]!)).toBeGreaterThan(0.85);
    expect(blueOverRed / (beta[2]! / beta[0]!)).toBeLessThan(1.15);
    console.log(
      `examples/three-minimal rendered: background median |Δ| ${median(differences)}/255, sphere peak ${brightest.toFixed(3)} (expected ${expected.toFixed(3)}), umbra ${umbra.length} px, depth ${depth.toFixed(3)} (β_g ${beta[1]!.toFixed(3)}), blue/red ${blueOverRed.toFixed(3)} (β_b/β_r ${(beta[2]! / beta[0]!).toFixed(3)})`,
    );
  }, 180_000);
});
