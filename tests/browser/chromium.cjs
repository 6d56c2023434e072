// Debian's Chromium as the 3D view's tests and benchmark start it: headless, WebGL through
// SwiftShader (no GPU here, none in CI), 1280 x 800, driven by view/web's puppeteer-core.
'use strict';
const path = require('path');
const { createRequire } = require('module');

const web = path.resolve(__dirname, '../../view/web');
const puppeteer = createRequire(path.join(web, 'package.json'))('puppeteer-core');

function launch() {
  return puppeteer.launch({
    executablePath: process.env.JB_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--ignore-gpu-blocklist', '--window-size=1280,800'],
    defaultViewport: { width: 1280, height: 800 },
  });
}

module.exports = { launch };
