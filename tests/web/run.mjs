#!/usr/bin/env node
// ctest's entry for the web tests: exits 77 (ctest SKIP_RETURN_CODE) with the reason when this
// machine cannot run them, else runs page.test.mjs under node's test runner.
//   node run.mjs --unit | [--server mock|real] [--test-name-pattern=RE]   (real: HG_CLI names handguide-cli)
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { chromiumPath, distDir, here, webDir } from './paths.mjs';

const SKIP = 77;
const skip = (why) => { console.log(`SKIP: ${why}`); process.exit(SKIP); };

if (process.argv.includes('--unit')) {
  if (!existsSync(join(webDir, 'node_modules', 'three', 'package.json'))) {
    skip('three is not installed in resources/web/node_modules (packaging/install-deps runs npm ci there)');
  }
  const r = spawnSync(process.execPath, ['--test-reporter=spec', join(here, 'unit.test.mjs')], { stdio: 'inherit' });
  process.exit(r.status ?? 1);
}

const i = process.argv.indexOf('--server');
const server = i > 0 ? process.argv[i + 1] : 'mock';
if (!existsSync(chromiumPath)) skip(`no Chromium at ${chromiumPath} (packaging/install-deps installs Debian's chromium)`);
for (const m of ['puppeteer-core', 'iwer', '@iwer/sem', 'esbuild', 'ws']) {
  if (!existsSync(join(webDir, 'node_modules', m, 'package.json'))) {
    skip(`${m} is not installed in resources/web/node_modules (packaging/install-deps runs npm ci there)`);
  }
}
if (!existsSync(join(distDir, 'index.html'))) skip(`the web client is not bundled at ${distDir} (build the handguide_web target)`);
const env = { ...process.env, HG_WEB_DIST: distDir };
if (server === 'real') {
  if (!process.env.HG_CLI || !existsSync(process.env.HG_CLI)) skip('HG_CLI does not name a built handguide-cli');
} else {
  delete env.HG_CLI;
}
const r = spawnSync(process.execPath, ['--test-reporter=spec', ...process.argv.filter((a) => a.startsWith('--test-name-pattern=')),
  join(here, 'page.test.mjs')],
  { stdio: 'inherit', env });
process.exit(r.status ?? 1);
