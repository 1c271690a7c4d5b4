// Chromium's view of a GestureLab MP4: the page loads it with a <video> element (file://), the
// metadata must give the expected duration and size, the audio must decode while it plays, and
// frames seeked to and drawn on a canvas must match the frames GestureLab rendered (raw RGBA of
// the same clip) within H.264's loss — which also checks the BT.601 limited-range tags.
// Usage: node mp4_chromium_check.mjs CLIP.mp4 FRAMES.rgba WIDTH HEIGHT FPS
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';

const [clip, rawPath, W, H, FPS] = process.argv.slice(2);
const width = Number(W), height = Number(H), fps = Number(FPS);
const raw = fs.readFileSync(rawPath);
const frameBytes = width * height * 4;
const frameCount = raw.length / frameBytes;
if (!Number.isInteger(frameCount) || frameCount < 10) throw new Error(`bad raw file ${rawPath}`);

const dir = path.dirname(path.resolve(clip));
const page_html = path.join(dir, 'play.html');
fs.writeFileSync(page_html, `<!doctype html><video id="v" muted playsinline
  src="${path.basename(clip)}"></video><canvas id="c" width="${width}" height="${height}"></canvas>`);

const fail = (msg) => { console.error(`mp4_chromium_check: ${msg}`); process.exitCode = 1; };
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--allow-file-access-from-files', '--autoplay-policy=no-user-gesture-required'],
});
try {
  const page = await browser.newPage();
  await page.goto('file://' + page_html);
  const meta = await page.evaluate(() => new Promise((resolve) => {
    const v = document.getElementById('v');
    const done = () => resolve({ duration: v.duration, w: v.videoWidth, h: v.videoHeight,
                                 error: v.error ? v.error.code : 0 });
    if (v.readyState >= 1) done();
    v.addEventListener('loadedmetadata', done);
    v.addEventListener('error', done);
  }));
  if (meta.error) throw new Error(`Chromium cannot play ${clip}: MediaError ${meta.error}`);
  if (meta.w !== width || meta.h !== height) fail(`size ${meta.w}x${meta.h}, expected ${width}x${height}`);
  if (Math.abs(meta.duration - frameCount / fps) > 1.5 / fps) {
    fail(`duration ${meta.duration} s, expected ${frameCount / fps} s within a frame`);
  }

  // Play until the AAC track has decoded (polled, so that a loaded machine, where half a second
  // of wall time may pass before the decoder starts, does not fail the check; at most 20 s).
  const audioBytes = await page.evaluate(() => new Promise((resolve, reject) => {
    const v = document.getElementById('v');
    const started = performance.now();
    const poll = () => {
      const bytes = v.webkitAudioDecodedByteCount;
      if (bytes > 0 || performance.now() - started > 20000) {
        v.pause();
        resolve(bytes);
      } else {
        setTimeout(poll, 100);
      }
    };
    v.play().then(() => setTimeout(poll, 100), reject);
  }));
  if (!(audioBytes > 0)) fail(`no audio decoded while playing (${audioBytes} bytes)`);

  // Frames at the start, the middle and the end: seek into the middle of frame k, draw, compare.
  for (const k of [0, Math.floor(frameCount / 2), frameCount - 2]) {
    const pixels = await page.evaluate((t) => new Promise((resolve) => {
      const v = document.getElementById('v');
      v.addEventListener('seeked', () => {
        const c = document.getElementById('c').getContext('2d', { willReadFrequently: true });
        c.drawImage(v, 0, 0);
        resolve(Array.from(c.getImageData(0, 0, v.videoWidth, v.videoHeight).data));
      }, { once: true });
      v.currentTime = t;
    }), (k + 0.5) / fps);
    const want = raw.subarray(k * frameBytes, (k + 1) * frameBytes);
    // Over the pixels where either image is not background: the mean difference, and how many
    // differ by more than 24 levels in some channel (a hand in another place, a wrong colour).
    // Measured on fig2: the right frame 1.5-2.1 levels and ~1% (edges: crf 23, 4:2:0 chroma);
    // the next frame instead 5.8-6.9 levels and 7-10%.
    let sum = 0, body = 0, off = 0;
    const isBody = (p, i) => Math.abs(p[i] - 128) + Math.abs(p[i + 1] - 128) + Math.abs(p[i + 2] - 128) > 24;
    for (let i = 0; i < frameBytes; i += 4) {
      if (!isBody(want, i) && !isBody(pixels, i)) continue;
      ++body;
      let worst = 0;
      for (let c = 0; c < 3; ++c) {
        const d = Math.abs(pixels[i + c] - want[i + c]);
        sum += d;
        worst = Math.max(worst, d);
      }
      if (worst > 24) ++off;
    }
    const mean = sum / (3 * Math.max(body, 1));
    console.log(`frame ${k}: ${body} body pixels, mean |Chromium - rendered| ${mean.toFixed(2)} levels, ${off} off by > 24`);
    if (body < width * height / 50) fail(`frame ${k} shows no body`);
    if (mean > 4) fail(`frame ${k} differs from the rendered frame by ${mean.toFixed(2)} levels on average`);
    if (off > body * 0.04) fail(`frame ${k}: ${off} of ${body} body pixels differ by more than 24 levels`);
  }
  console.log(`Chromium plays ${path.basename(clip)}: ${meta.w}x${meta.h}, ${meta.duration.toFixed(3)} s, audio ${audioBytes} bytes decoded`);
} finally {
  await browser.close();
}
