// What the browser tests share: the paths of the real server, worker and chromium,
// child processes whose logs are kept for the failure report, polling, headless
// chromium, and the run that prints the logs on failure and stops every child.
//
// Exit 77 (CTest: skipped) only when tests/browser/node_modules is missing
// (`npm ci --prefix tests/browser` installs it); anything else that goes wrong fails.
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
export const repo = resolve(here, '..', '..');
if (!existsSync(join(here, 'node_modules', 'playwright-core'))) {
  console.log('SKIP: tests/browser/node_modules is missing (run: npm ci --prefix tests/browser)');
  process.exit(77);
}
const { chromium } = await import('playwright-core');

export const SERVER = process.env.PHOTONFARM_SERVER || join(repo, 'build/server/photonfarm-server');
export const BIN = process.env.PHOTONFARM_BIN || join(repo, 'build/worker/photonfarm');
export const ARTIFACTS = process.env.PHOTONFARM_ARTIFACTS || join(repo, 'build', 'browser-artifacts');
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

const started = Date.now();
// The test's scratch folder (server data, worker cache), removed at the end.
export const tmp = mkdtempSync(join(tmpdir(), 'photonfarm-browser-'));
const children = [];
export const logs = {};
let browser = null;

export function log(msg) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1)}s] ${msg}`);
}

export function check(cond, msg) {
  if (!cond) throw new Error(`check failed: ${msg}`);
  log(`ok: ${msg}`);
}

// A child process whose output is kept (the last 20 kB) under logs[name].
export function start(name, cmd, args) {
  const child = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env } });
  logs[name] = '';
  const keep = (d) => (logs[name] = (logs[name] + d).slice(-20000));
  child.stdout.on('data', keep);
  child.stderr.on('data', keep);
  child.on('exit', (code, sig) => keep(`\n[${name} exited: ${code ?? sig}]\n`));
  children.push(child);
  return child;
}

// fn()'s first truthy value, polled every everyMs; throws naming `what` after timeoutMs.
export async function waitFor(what, fn, timeoutMs = 30000, everyMs = 50) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, everyMs));
  }
}

// Headless chromium, closed by run().
export async function launchChromium() {
  check(existsSync(CHROMIUM), `chromium at ${CHROMIUM} (scripts/install-deps installs it)`);
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run'],
  });
  return browser;
}

// Runs main(); on failure prints the stack and every child's log tail. Then closes the
// browser, stops the children, calls atEnd() (e.g. to save the logs), removes tmp and
// exits 0 or 1.
export async function run(name, main, atEnd = () => {}) {
  let failed = false;
  try {
    await main();
  } catch (e) {
    failed = true;
    console.error(`FAILED: ${e.stack || e}`);
    for (const [child, text] of Object.entries(logs)) console.error(`--- ${child} log (tail) ---\n${text.slice(-4000)}`);
  } finally {
    if (browser) await browser.close().catch(() => {});
    const running = (c) => c.exitCode === null && c.signalCode === null;
    for (const c of children) if (running(c)) c.kill('SIGTERM');
    await Promise.all(children.map((c) => (running(c) ? new Promise((r) => c.on('exit', r)) : null)));
    try {
      atEnd();
    } catch (e) {
      console.error(`${name}: at the end: ${e.message}`);
    }
    rmSync(tmp, { recursive: true, force: true });
    log(failed ? `${name}: FAILED` : `${name}: passed`);
    process.exit(failed ? 1 : 0);
  }
}
