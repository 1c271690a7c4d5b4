// Chromium's view of a stimulus set's preview.html: the page loads from file:// without a
// console error, a page error or a failed request; every still is decoded (naturalWidth > 0);
// every video's source and clip link is one of the set's files, and the first two videos' metadata
// load with the manifest's duration. Optionally a full-page screenshot.
// Usage: node stimuli_preview_check.mjs SET_DIR [SCREENSHOT.png]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';

const [dir, shot] = process.argv.slice(2);
const manifest = JSON.parse(fs.readFileSync(path.join(dir, 'manifest.json'), 'utf8'));
const fail = (msg) => { console.error(`stimuli_preview_check: ${msg}`); process.exitCode = 1; };
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--allow-file-access-from-files'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  // The media pipeline cancels its first read of a video once it has the metadata (a longer
  // file is then read in ranges): net::ERR_ABORTED on a media request is not a failure.
  page.on('requestfailed', (r) => {
    const why = r.failure() ? r.failure().errorText : '?';
    if (r.resourceType() === 'media' && why === 'net::ERR_ABORTED') return;
    problems.push(`request failed: ${r.url()} (${why})`);
  });
  await page.goto('file://' + path.resolve(dir, 'preview.html'), { waitUntil: 'load' });
  const images = await page.evaluate(() => [...document.images].map((i) => ({
    src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })));
  const stills = new Set(manifest.clips.map((c) => c.still));
  if (images.length === 0) fail('no still on the page');
  for (const i of images) {
    if (!i.ok) fail(`still ${i.src} did not load`);
    if (!stills.has(i.src)) fail(`still ${i.src} is not in the manifest`);
  }
  const files = new Set([...manifest.clips, ...manifest.composites].map((e) => e.path));
  const videos = await page.evaluate(() => [...document.querySelectorAll('video')].map((v) => v.getAttribute('src')));
  for (const v of videos) if (!files.has(v)) fail(`video ${v} is not in the manifest`);
  const links = await page.evaluate(() => [...document.querySelectorAll('figure a')].map((a) => a.getAttribute('href')));
  for (const l of links) if (!files.has(l)) fail(`link ${l} is not in the manifest`);
  const pairs = await page.evaluate(() => document.querySelectorAll('section').length);
  if (pairs !== manifest.pairs.length + manifest.rankings.length) {
    fail(`${pairs} sections for ${manifest.pairs.length} pairs and ${manifest.rankings.length} ranking groups`);
  }
  const byPath = new Map([...manifest.clips, ...manifest.composites].map((e) => [e.path, e]));
  const probe = [...new Set(videos)].slice(0, 2);
  if (probe.length === 0) fail('no video on the page');
  for (const src of probe) {
    const meta = await page.evaluate((s) => new Promise((resolve) => {
      const v = [...document.querySelectorAll('video')].find((x) => x.getAttribute('src') === s);
      v.addEventListener('loadedmetadata', () => resolve({ d: v.duration, w: v.videoWidth }));
      v.addEventListener('error', () => resolve({ error: v.error ? v.error.code : -1 }));
      v.preload = 'metadata';
      v.load();
    }), src);
    if (meta.error !== undefined) fail(`${src}: MediaError ${meta.error}`);
    else if (Math.abs(meta.d - byPath.get(src).duration) > 0.1) fail(`${src}: duration ${meta.d}, manifest ${byPath.get(src).duration}`);
  }
  if (shot) await page.screenshot({ path: shot, fullPage: false });
  for (const p of problems) fail(p);
} finally {
  await browser.close();
}
