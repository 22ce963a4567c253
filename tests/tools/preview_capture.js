#!/usr/bin/env node
// Captures frames of a `panoprep preview` site in headless Chromium with
// SwiftShader WebGL (Debian's chromium driven by puppeteer-core from
// .tools/) and compares each with a CPU render of the same place and mode
// (`panoprep render`, a PNG): over the pixels both cover, WS-PSNR (rows
// weighted by cos latitude) in the shaded view, and for categorical views
// the share of pixels whose category agrees (probe-index: the probe, by the
// nearest palette hue, as shading scales brightness only). Also the share of
// pixels whose coverage (mesh or sky) agrees, the frame's time, and console
// errors. One line a case; exit 0 when every case meets its threshold, 1
// when one does not, 2 when the browser cannot run.
// Usage: preview_capture.js SITE_DIR CASES.json [SAVE_DIR]
//   SAVE_DIR: each capture also written there as <name or index>.png
//   CASES.json: [{"query": "at=..&mode=..&capture=equirect&width=W", "reference": "ref.png",
//                 "min_ws_psnr_db": 30 | "min_agree": 0.99, "min_coverage_agree": 0.99}, ...]
//   (reference paths relative to CASES.json; "reference" may be absent: time only)
const fs = require('fs');
const http = require('http');
const path = require('path');

const {launch} = require('./browser');
const site = path.resolve(process.argv[2]);
const casesPath = path.resolve(process.argv[3]);
const cases = JSON.parse(fs.readFileSync(casesPath, 'utf8'));
const refDir = path.dirname(casesPath);
const saveDir = process.argv[4] ? path.resolve(process.argv[4]) : null;
const types = {'.html': 'text/html', '.js': 'text/javascript', '.json': 'application/json', '.png': 'image/png'};

// The site and the references from one loopback server: /ref/... are the references.
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  const file = url.startsWith('/ref/') ? path.join(refDir, url.slice(5)) : path.join(site, url === '/' ? 'index.html' : url);
  if (!file.startsWith(site) && !file.startsWith(refDir)) { res.writeHead(404); return res.end(); }
  fs.readFile(file, (err, data) => {
    if (err) { res.writeHead(404); return res.end(); }
    res.writeHead(200, {'Content-Type': types[path.extname(file)] || 'application/octet-stream'});
    res.end(data);
  });
});

// In the page: the reference's pixels and the comparison with the capture.
function compareInPage(refUrl, mode) {
  return (async () => {
    const cap = window.panoprepCapture;
    const blob = await (await fetch(refUrl)).blob();
    const bmp = await createImageBitmap(blob, {premultiplyAlpha: 'none', colorSpaceConversion: 'none'});
    if (bmp.width !== cap.width || bmp.height !== cap.height)
      return {error: 'reference is ' + bmp.width + ' x ' + bmp.height + ', capture ' + cap.width + ' x ' + cap.height};
    const c = new OffscreenCanvas(bmp.width, bmp.height);
    const ctx = c.getContext('2d', {colorSpace: 'srgb'});
    ctx.drawImage(bmp, 0, 0);
    const ref = ctx.getImageData(0, 0, bmp.width, bmp.height).data;
    const got = cap.pixels, W = cap.width, H = cap.height;
    const palette = [[0.9, 0.1, 0.29], [0.24, 0.71, 0.29], [0.26, 0.39, 0.85], [1, 0.88, 0.1], [0.96, 0.51, 0.19],
                     [0.57, 0.12, 0.71], [0.27, 0.94, 0.94], [0.94, 0.2, 0.9], [0.74, 0.96, 0.05], [0.98, 0.75, 0.83],
                     [0, 0.5, 0.5], [0.67, 0.43, 0.16], [0.15, 0.15, 0.15]];
    const lin = (v) => { v /= 255; return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };
    const hues = palette.map((p) => { const m = Math.max(...p); return p.map((x) => x / m); });
    const category = (px, i) => {  // the palette entry of nearest chromaticity (brightness divided out)
      const rgb = [lin(px[i]), lin(px[i + 1]), lin(px[i + 2])];
      const m = Math.max(...rgb, 1e-6);
      let best = 0, bd = 1e9;
      hues.forEach((h, k) => {
        const d = (h[0] - rgb[0] / m) ** 2 + (h[1] - rgb[1] / m) ** 2 + (h[2] - rgb[2] / m) ** 2;
        if (d < bd) bd = d, best = k;
      });
      return best;
    };
    let both = 0, coverAgree = 0, agree = 0, se = 0, wsum = 0;
    for (let y = 0; y < H; ++y) {
      const w = Math.cos(Math.PI * (y + 0.5 - H / 2) / H);
      for (let x = 0; x < W; ++x) {
        const i = (y * W + x) * 4;
        const a = ref[i + 3] > 127, b = got[i + 3] > 127;
        coverAgree += a === b;
        if (!a || !b) continue;
        ++both;
        for (let k = 0; k < 3; ++k) se += w * ((ref[i + k] - got[i + k]) / 255) ** 2;
        wsum += 3 * w;
        if (mode === 'probe-index') agree += category(ref, i) === category(got, i);
      }
    }
    const mse = se / Math.max(wsum, 1e-12);
    return {both, coverage_agree: coverAgree / (W * H), agree: mode === 'probe-index' ? agree / Math.max(both, 1) : null,
            ws_psnr_db: mse > 0 ? 10 * Math.log10(1 / mse) : Infinity};
  })();
}

(async () => {
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const base = 'http://127.0.0.1:' + server.address().port + '/';
  const browser = await launch({webgl: true});
  let failed = 0;
  for (const c of cases) {
    const page = await browser.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(base + 'index.html?' + c.query);
    await page.waitForFunction(() => document.title.startsWith('panoprep-'), {timeout: 300000});
    const title = await page.title();
    const mode = new URLSearchParams(c.query).get('mode') || 'shaded';
    let line = c.query;
    let ok = title === 'panoprep-ready' && errors.length === 0;
    if (title === 'panoprep-ready') {
      const ms = await page.evaluate(() => window.panoprepCapture.ms);
      line += ': ' + ms.toFixed(0) + ' ms';
      if (saveDir) {
        const url = await page.evaluate(() => document.getElementById('capture').toDataURL('image/png'));
        fs.mkdirSync(saveDir, {recursive: true});
        fs.writeFileSync(path.join(saveDir, (c.name || String(cases.indexOf(c))) + '.png'),
                         Buffer.from(url.split(',')[1], 'base64'));
      }
      if (c.reference) {
        const r = await page.evaluate(compareInPage, base + 'ref/' + c.reference, mode);
        if (r.error) { ok = false; line += ', ' + r.error; }
        else {
          line += ', coverage agrees ' + (100 * r.coverage_agree).toFixed(2) + ' %';
          if (r.coverage_agree < (c.min_coverage_agree ?? 0.99)) ok = false;
          line += ', WS-PSNR ' + r.ws_psnr_db.toFixed(2) + ' dB';
          if (c.min_ws_psnr_db !== undefined && r.ws_psnr_db < c.min_ws_psnr_db) ok = false;
          if (r.agree !== null) {
            line += ', probe agrees ' + (100 * r.agree).toFixed(2) + ' %';
            if (c.min_agree !== undefined && r.agree < c.min_agree) ok = false;
          }
        }
      }
    } else {
      line += ': ' + title;
    }
    for (const e of errors) line += '\n  console error: ' + e;
    console.log((ok ? 'ok   ' : 'FAIL ') + line);
    failed += !ok;
    await page.close();
  }
  await browser.close();
  server.close();
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error('preview capture failed: ' + e.stack); process.exit(2); });
