// Where things are; the one place the tests learn which server they talk to.
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const here = dirname(fileURLToPath(import.meta.url));
export const repo = resolve(here, '../..');
export const webDir = join(repo, 'resources/web');
export const robotDir = join(repo, 'resources/robots/kr5_arc');
export const urdfPath = join(robotDir, 'urdf/kr5_arc.urdf');
export const srdfPath = join(robotDir, 'urdf/kr5_arc.srdf');
/** The bundled page (HG_WEB_DIST, set by CMake, or resources/web/dist). */
export const distDir = process.env.HG_WEB_DIST ?? join(webDir, 'dist');
/** Modules come from the web client's own node_modules (its package-lock.json). */
export const requireWeb = createRequire(join(webDir, 'package.json'));
export const chromiumPath = process.env.HG_CHROMIUM ?? '/usr/bin/chromium';
