// Assembles the application the server serves (`serve --web-root web/build`): index.html, the
// plugin's ES modules as they are, and Open MCT's prebuilt bundle (without its source maps).
// No bundler: the browser loads the modules itself.
import { cpSync, mkdirSync, rmSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, 'build');
rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
cpSync(join(here, 'public'), out, { recursive: true });
cpSync(join(here, 'src'), join(out, 'src'), { recursive: true });
cpSync(join(here, 'node_modules', 'openmct', 'dist'), join(out, 'openmct'), {
  recursive: true,
  filter: (source) => !source.endsWith('.map') && !source.includes(`${join('dist', 'types')}`)
});
console.log(`built ${out}`);
