/**
 * The app as a static site (`make app-build`, app/build.ts): built into a temporary folder, served
 * by Vite's static preview server at a sub-path (as GitHub Pages would, so absolute URLs would
 * break it), opened in Debian's chromium. It must do what the dev-server demo does: open the
 * bundled sample, play, and estimate — under the site's Content-Security-Policy
 * (app/contentSecurityPolicy.ts) with no violation reported, and the policy must be in force: an
 * inline script, eval, an image and a fetch from elsewhere are refused and reported.
 *
 * Tolerance: E⊥sun/E⊥sky per channel within 15 % of the recording's ground truth on clear frames,
 * the same bound and reasons as demoPlayback.test.ts (JPEG 85 sample; docs/accuracy.md).
 */
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser, type Page } from 'playwright-core';
import { preview, type PreviewServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { buildApp } from '../../app/build.js';
import { contentSecurityPolicyText } from '../../app/contentSecurityPolicy.js';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from '../browser/harness.js';
import { APP_VIEWPORT, collectEstimates, collectedEstimates, type LumbraEstimate } from './appHarness.js';
import { CLOUD_START_S } from './sampleCloud.js';

const SUB_PATH = '/lumbra/';

describe('the app as a static site', () => {
  let dir = '';
  let server: PreviewServer | null = null;
  let browser: Browser | null = null;

  beforeAll(async () => {
    dir = mkdtempSync(join(tmpdir(), 'lumbra-app-build-'));
    const out = await buildApp(join(dir, 'site'));
    writeFileSync(
      join(out, 'csp-eval-probe.js'),
      "try { window.__evalProbe = String(new Function('return 1')()); } catch (e) { window.__evalProbe = e.name; }\n",
    );
    server = await preview({
      configFile: false,
      root: dir,
      logLevel: 'error',
      base: SUB_PATH,
      build: { outDir: out },
      preview: { host: '127.0.0.1', port: 0, strictPort: false },
    });
    browser = await chromium.launch({ executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS] });
  }, 180_000);

  afterAll(async () => {
    await browser?.close();
    await new Promise<void>((done) => (server ? server.httpServer.close(() => done()) : done()));
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  it('opens the bundled sample from a sub-path, plays it and estimates within tolerance', async () => {
    const address = server!.httpServer.address();
    if (!address || typeof address === 'string') throw new Error('the preview server has no TCP address');
    const context = await browser!.newContext({ viewport: APP_VIEWPORT, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(error.message));
    await recordViolations(page);
    // Every frame in turn (not real time), so that a loaded machine still measures the clear part.
    await page.goto(`http://127.0.0.1:${address.port}${SUB_PATH}app/index.html?pace=every-frame`);
    await page.waitForFunction(() => !!(window as unknown as { lumbra?: unknown }).lumbra, undefined, {
      timeout: 60_000,
    });
    await collectEstimates(page);
    await page.waitForFunction(
      () => (window as unknown as { __estimates: unknown[] }).__estimates.length >= 20,
      undefined,
      { timeout: 120_000, polling: 200 },
    );
    const estimates: LumbraEstimate[] = await collectedEstimates(page);
    const message = await page.evaluate(() =>
      (window as unknown as { lumbra: { message(): string } }).lumbra.message(),
    );
    const violations = await page.evaluate(() => window.__cspViolations);
    const policy = await page.evaluate(
      () =>
        document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute('content') ?? null,
    );
    await context.close();

    expect(errors).toEqual([]);
    expect(message).toBe('');
    expect(policy).toBe(contentSecurityPolicyText());
    expect(violations).toEqual([]);
    const clear = estimates.filter((e) => e.raw.hasEstimate && e.groundTruth && e.timeS < CLOUD_START_S);
    expect(clear.length).toBeGreaterThan(5);
    for (const e of clear) {
      const truth = e.groundTruth!;
      for (let c = 0; c < 3; c++) {
        const trueRatio = truth.sunIrradiance[c]! / truth.skyIrradiance[c]!;
        expect(Math.abs(e.raw.sunToSkyRatio[c]! / trueRatio - 1)).toBeLessThan(0.15);
      }
    }
  }, 240_000);

  it('enforces the policy: inline scripts, eval, and images and fetches from elsewhere are refused and reported', async () => {
    const address = server!.httpServer.address();
    if (!address || typeof address === 'string') throw new Error('the preview server has no TCP address');
    const context = await browser!.newContext({ viewport: APP_VIEWPORT, deviceScaleFactor: 1 });
    const page = await context.newPage();
    await recordViolations(page);
    await page.goto(`http://127.0.0.1:${address.port}${SUB_PATH}app/index.html`);
    await page.waitForFunction(() => !!(window as unknown as { lumbra?: unknown }).lumbra, undefined, {
      timeout: 60_000,
    });
    // Each attempt runs as the page's own code would: from a module loaded by the page (a blob:
    // script is not 'self', so it goes through an inline element, which the policy must also stop).
    const outcome = await page.evaluate(async () => {
      const w = window as unknown as { __inlineRan?: boolean };
      const script = document.createElement('script');
      script.textContent = 'window.__inlineRan = true';
      document.head.append(script);
      // eval as the page's own code would call it: from a script of the site (a file written
      // into the built site for this test), not from the test's evaluate, which the browser exempts.
      const probe = document.createElement('script');
      probe.src = '../csp-eval-probe.js';
      await new Promise(
        (done, fail) => ((probe.onload = done), (probe.onerror = fail), document.head.append(probe)),
      );
      const evalOutcome = (window as unknown as { __evalProbe?: string }).__evalProbe;
      const image = new Image();
      const imageDone = new Promise((done) => ((image.onerror = done), (image.onload = done)));
      image.src = 'http://127.0.0.2:9/elsewhere.png';
      document.body.append(image);
      let fetchOutcome = 'fetched';
      try {
        await fetch('http://127.0.0.2:9/elsewhere.json');
      } catch (error) {
        fetchOutcome = (error as Error).name;
      }
      await imageDone;
      await new Promise((done) => setTimeout(done, 200)); // violation events are queued as tasks
      return { inlineRan: w.__inlineRan === true, evalOutcome, fetchOutcome };
    });
    const violations = await page.evaluate(() => window.__cspViolations);
    await context.close();

    expect(outcome).toEqual({ inlineRan: false, evalOutcome: 'EvalError', fetchOutcome: 'TypeError' });
    const directives = new Set(violations.map((v) => v.directive));
    for (const directive of ['script-src-elem', 'script-src', 'img-src', 'connect-src'])
      expect(directives, JSON.stringify(violations)).toContain(directive);
    expect(violations.filter((v) => v.directive === 'img-src').map((v) => v.blocked)).toEqual([
      'http://127.0.0.2:9/elsewhere.png',
    ]);
  }, 120_000);
});

declare global {
  interface Window {
    __cspViolations: { directive: string; blocked: string; source: string }[];
  }
}

/** Collects every securitypolicyviolation event the page reports, from before its first script. */
async function recordViolations(page: Page): Promise<void> {
  await page.addInitScript(() => {
    window.__cspViolations = [];
    document.addEventListener('securitypolicyviolation', (event) =>
      window.__cspViolations.push({
        directive: event.effectiveDirective,
        blocked: event.blockedURI,
        source: `${event.sourceFile}:${event.lineNumber}`,
      }),
    );
  });
}
