/**
 * A test file's scenario page (test/browser/pages/*.html, whose script sets `window.scenarios`):
 * the browser harness starts and opens the page once before the file's tests and closes after
 * them; `run(name, args)` calls one scenario and returns its plain-data result, typed by the
 * page's scenario map S.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll } from 'vitest';
import { runScenario, startBrowserHarness, type BrowserHarness } from './harness.js';

type ScenarioArgs<F> = F extends (args: infer A) => unknown ? A : never;
type ScenarioResult<F> = F extends (...args: never[]) => infer R ? R : never;

export function useScenarioPage<S>(
  path: string,
  options?: Parameters<typeof startBrowserHarness>[0],
): <K extends keyof S & string>(name: K, args?: ScenarioArgs<S[K]>) => Promise<ScenarioResult<S[K]>> {
  let harness: BrowserHarness | undefined;
  let page: Page | undefined;
  beforeAll(async () => {
    harness = await startBrowserHarness(options);
    page = await harness.openPage(path);
  }, 180_000);
  afterAll(async () => {
    await harness?.close();
  });
  return (name, args) => {
    if (!page) throw new Error(`the scenario page ${path} is not open (used outside a test?)`);
    return runScenario(page, name, args);
  };
}
