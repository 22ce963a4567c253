// Headless Chromium for the browser tests: Debian's chromium (or
// PANOPREP_CHROMIUM) driven by puppeteer-core from .tools/ (scripts/setup
// installs both), with no network of its own and, for WebGL, SwiftShader.
// Exits 2 with the reason when either is missing or the browser cannot start.
const path = require('path');

function puppeteer() {
  try {
    return require(path.join(__dirname, '..', '..', '.tools', 'node_modules', 'puppeteer-core'));
  } catch (e) {
    console.error('puppeteer-core is not installed (run scripts/setup): ' + e.message);
    process.exit(2);
  }
}

async function launch({webgl = false} = {}) {
  const args = ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
                '--no-first-run', '--disable-quic'];
  args.push(...(webgl ? ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist']
                      : ['--disable-gpu']));
  const executablePath = process.env.PANOPREP_CHROMIUM || '/usr/bin/chromium';
  try {
    return await puppeteer().launch({executablePath, headless: true, args});
  } catch (e) {
    console.error('chromium cannot start (' + executablePath + '): ' + e.message);
    process.exit(2);
  }
}

module.exports = {launch};
