#!/usr/bin/env node
// Loads a `panoprep check` report.html in headless Chromium (Debian's
// chromium, driven by puppeteer-core from .tools/, installed by
// scripts/setup) from the file system, offline, and checks what a lead
// needs of it: no console errors or failed requests, a section for every
// scene of the report.json beside it with its status, every image loaded
// (decoded, non-empty), a plot for every measured check, and the summary's
// counts equal to report.json's. Prints one line a finding; exit 0 when all
// hold, 1 when one does not, 2 when the browser cannot run.
// Usage: check_report_page.js REPORT_DIR [SCREENSHOT.png]
const fs = require('fs');
const path = require('path');

const {launch} = require('./browser');
const dir = path.resolve(process.argv[2]);
const shot = process.argv[3];
const report = JSON.parse(fs.readFileSync(path.join(dir, 'report.json'), 'utf8'));

(async () => {
  const browser = await launch();
  const problems = [];
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('requestfailed', (r) => problems.push('request failed: ' + r.url().slice(0, 80)));
  // Only the page itself may be fetched: everything else is embedded.
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('data:') || u === 'file://' + path.join(dir, 'report.html')) r.continue();
    else { problems.push('fetched beyond the page: ' + u.slice(0, 80)); r.abort(); }
  });
  await page.setViewport({width: 1400, height: 900});
  await page.goto('file://' + path.join(dir, 'report.html'), {waitUntil: 'load'});
  const seen = await page.evaluate(() => ({
    sections: [...document.querySelectorAll('section.scene')].map((s) => ({
      name: s.dataset.scene,
      status: s.querySelector('h3').className,
      images: s.querySelectorAll('img').length,
    })),
    images: [...document.images].map((i) => ({ok: i.complete && i.naturalWidth > 0, alt: i.alt})),
    plots: [...document.querySelectorAll('figure.plot')].map((f) => f.dataset.code),
    summary: document.getElementById('summary').textContent,
    rows: document.querySelectorAll('#checks tr').length - 1,
  }));
  if (shot) await page.screenshot({path: shot, fullPage: true});
  await browser.close();

  const byName = new Map(seen.sections.map((s) => [s.name, s]));
  let checks = 0;
  const codes = new Set();
  for (const s of report.scenes) {
    checks += s.checks.length;
    for (const c of s.checks) if (!['input', 'probe_image', 'probe_placement'].includes(c.code)) codes.add(c.code);
    const shown = byName.get(s.name);
    if (!shown) { problems.push('scene ' + s.name + ' is not shown'); continue; }
    if (shown.status !== s.status) problems.push('scene ' + s.name + ' shown as ' + shown.status + ', not ' + s.status);
    if (shown.images !== s.pictures.length)
      problems.push('scene ' + s.name + ' shows ' + shown.images + ' images of its ' + s.pictures.length);
  }
  if (seen.sections.length !== report.scenes.length)
    problems.push(seen.sections.length + ' scenes shown, ' + report.scenes.length + ' in report.json');
  seen.images.forEach((i) => { if (!i.ok) problems.push('image not loaded: ' + i.alt); });
  for (const c of codes) if (!seen.plots.includes(c)) problems.push('no plot of ' + c);
  if (seen.rows !== checks) problems.push(seen.rows + ' check rows, ' + checks + ' checks in report.json');
  const n = report.counts;
  const want = 'Checks: ' + n.fail + ' fail, ' + n.warn + ' warn, ' + n.pass + ' pass.';
  if (!seen.summary.includes(want)) problems.push('summary "' + seen.summary + '" lacks "' + want + '"');

  for (const p of problems) console.log('FAIL ' + p);
  console.log((problems.length ? 'report page: ' + problems.length + ' problems' : 'report page: ok') + ' (' +
              seen.sections.length + ' scenes, ' + seen.images.length + ' images, ' + seen.plots.length + ' plots)');
  process.exit(problems.length ? 1 : 0);
})().catch((e) => { console.error('report page check failed: ' + e.stack); process.exit(2); });
