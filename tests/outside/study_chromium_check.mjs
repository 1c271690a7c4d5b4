// Drives one participant through the study runner's pages in Chromium and checks the database.
// On every page kind (consent, instructions, practice, forced choice, attention check, ranking,
// questionnaire, end), at 1280x800 and at 390x844: axe-core's rules (no serious or critical
// violation), no horizontal scroll, no video box more than 10 % black bars (study_layout.mjs),
// and a screenshot of the viewport (and of the whole page at 390x844); the forced choice's A and
// B side by side at 1280x800 and stacked at 390x844; the ranking's four places and their videos
// inside the 1280x800 viewport as the trial first shows (scroll 0).
// Usage: node study_chromium_check.mjs URL DB.sqlite SCREENSHOT_DIR
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { videoBars, rankingInView, choiceArrangement, horizontalScroll } from './study_layout.mjs';

const [base, db, shots] = process.argv.slice(2);
const sql = (q) => execFileSync('sqlite3', ['-readonly', db, q], { encoding: 'utf8' }).trim();
const fail = (msg) => { throw new Error(`study_chromium_check: ${msg}`); };
if (!shots) fail('usage: study_chromium_check.mjs URL DB.sqlite SCREENSHOT_DIR');
fs.mkdirSync(shots, { recursive: true });
const axeSource = fs.readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const WIDE = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };
const written = [];
const shot = async (page, name, fullPage = false) => {
  const file = path.join(shots, name + '.png');
  await page.screenshot({ path: file, fullPage });
  written.push(file);
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--autoplay-policy=no-user-gesture-required'],
});
const errors = [];
try {
  const context = await browser.newContext({ viewport: WIDE });
  await context.addInitScript(() => { window.GESTURELAB_NO_REDIRECT = true; });
  const page = await context.newPage();
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`${r.status()} ${r.url()}`); });
  page.on('request', (r) => { if (!r.url().startsWith(base)) errors.push('outside request ' + r.url()); });
  // One page kind at both sizes: axe, the layout, the screenshots; `atSize` adds checks of its own.
  const kinds = [];
  const inspect = async (kind, atSize = async () => []) => {
    kinds.push(kind);
    for (const size of [WIDE, PHONE]) {
      const label = `${kind} at ${size.width}x${size.height}`;
      await page.setViewportSize(size);
      // From the top of the page, as it first shows.
      await page.evaluate(() => new Promise((r) => { window.scrollTo(0, 0); requestAnimationFrame(() => requestAnimationFrame(r)); }));
      await page.evaluate(axeSource);
      const found = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations
        .map((v) => [v.impact, `${v.id} (${v.impact}) at ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`]));
      const violations = found.filter(([impact]) => impact === 'serious' || impact === 'critical').map(([, text]) => text);
      if (violations.length) fail(`${label}: axe-core: ${violations.join('; ')}`);
      // The lesser ones are printed, not failed.
      for (const [, text] of found) console.log(`study_chromium_check: ${label}: axe-core (not failed): ${text}`);
      const problems = [...await horizontalScroll(page), ...await videoBars(page), ...await atSize(size)];
      if (problems.length) fail(`${label}: ${problems.join('; ')}`);
      await shot(page, `${kind}-${size.width}x${size.height}`);
      if (size === PHONE) await shot(page, `${kind}-${size.width}x${size.height}-full`, true);
    }
    await page.setViewportSize(WIDE);
    await page.evaluate(() => window.scrollTo(0, 0));
  };
  const inspectOnce = async (kind, atSize) => { if (!kinds.includes(kind)) await inspect(kind, atSize); };
  // The forced choice's A and B: side by side on the wide screen, stacked on the phone.
  const arranged = async (size) => {
    const a = await choiceArrangement(page);
    const want = size === WIDE ? 'side' : 'stacked';
    return a === want ? [] : [`A and B not ${want === 'side' ? 'side by side' : 'stacked'}: ${a}`];
  };

  await page.goto(base + '?PROLIFIC_PID=pw-participant&STUDY_ID=st-1&SESSION_ID=se-1');
  await page.waitForSelector('#consent-agree');
  await inspect('1-consent');
  await page.click('#consent-agree');
  await page.waitForSelector('#instructions-start');
  // One labelled example per dimension of the set (spc, tmp), each a playable pair.
  const examples = await page.$$eval('#examples figure.example', (fs) => fs.map((f) => [f.dataset.dimension, f.dataset.direction, f.querySelectorAll('video').length, f.querySelector('figcaption').textContent]));
  if (examples.length !== 2 || String(examples.map((e) => e[0]).sort()) !== 'spc,tmp' || examples.some((e) => e[2] !== 2 || !e[3].startsWith('Example: ')))
    fail(`instructions' examples: ${JSON.stringify(examples)}`);
  const played = await page.$eval('#examples video', (v) => new Promise((resolve) => {
    v.addEventListener('ended', () => resolve(true), { once: true });
    v.addEventListener('error', () => resolve(false), { once: true });
    v.play().catch(() => resolve(false));
  }));
  if (!played) fail('an example video does not play');
  await inspect('2-instructions', arranged);
  await page.click('#instructions-start');

  const heading = async () => (await page.textContent('h1')).trim();
  const playAll = async () => {
    const n = await page.locator('.clip').count();
    for (let k = 0; k < n; ++k) {
      await page.locator('.clip').nth(k).locator('button.play').click();
      await page.locator('.clip').nth(k).and(page.locator('.ended')).waitFor({ timeout: 15000 });
    }
    await page.waitForFunction(() => !document.querySelector('.hint') || document.querySelector('.hint').hidden);
  };
  const count = 6;  // 1 practice (a pair set aside), 3 pairs, 1 attention check, 1 ranking group
  let attention = 0;
  let reloaded = false;
  let order = null;
  for (let i = 0; i < count; ++i) {
    await page.waitForFunction((t) => document.querySelector('h1') && document.querySelector('h1').textContent.trim() === t,
      `Task ${i + 1} of ${count}`, { timeout: 15000 }).catch(async () => fail(`expected task ${i + 1}, page shows '${await heading()}'`));
    if (await page.locator('ol.ranking').count()) {
      // As the trial first shows, before anything is played: all four places in view.
      const view = await rankingInView(page);
      if (view.length) fail(`ranking at 1280x800: ${view.join('; ')}`);
      await inspect('6-ranking');
      const positions = () => page.$$eval('ol.ranking li', (lis) => lis.map((li) => Number(li.dataset.position)));
      const names = () => page.$$eval('ol.ranking li', (lis) => lis.map((li) => li.getAttribute('aria-label')));
      // Each place is named by its place and its video, in reading order (a 2x2 grid).
      const initial = await names();
      if (String(initial) !== 'Place 1: video 1,Place 2: video 2,Place 3: video 3,Place 4: video 4') fail(`place names ${initial}`);
      const grid = await page.$$eval('ol.ranking li', (lis) => lis.map((li) => { const r = li.getBoundingClientRect(); return [Math.round(r.left), Math.round(r.top)]; }));
      if (!(grid[0][1] === grid[1][1] && grid[2][1] === grid[3][1] && grid[0][0] === grid[2][0] && grid[1][0] === grid[3][0] && grid[1][0] > grid[0][0] && grid[2][1] > grid[0][1]))
        fail(`the places are not a 2x2 grid in reading order: ${JSON.stringify(grid)}`);
      // "Play all" starts the four together: each has started before any has ended.
      await page.evaluate(() => {
        window.playLog = [];
        document.querySelectorAll('ol.ranking video').forEach((v) => {
          v.addEventListener('play', () => window.playLog.push('play'));
          v.addEventListener('ended', () => window.playLog.push('ended'));
        });
      });
      await page.click('#play-all');
      await page.waitForFunction(() => document.querySelectorAll('ol.ranking .clip.ended').length === 4, null, { timeout: 15000 })
        .catch(() => fail('play all: not every clip ended'));
      await page.waitForFunction(() => document.querySelector('.hint').hidden);
      const log = await page.evaluate(() => window.playLog);
      if (log.indexOf('ended') < 4 || log.filter((e) => e === 'play').length < 4) fail(`play all did not start the four together: ${log}`);
      await shot(page, '6-ranking-played-1280x800');
      const before = await positions();
      // Drag the last clip (place 4, bottom right) onto place 1 (top left), then move the (new)
      // third one a place earlier by keyboard (Alt+ArrowUp), the first a place later
      // (Alt+ArrowDown) and the fourth a place earlier (its button). Drags the clip at
      // `position` to place 1 with the mouse, slowly (SortableJS animates every reorder for
      // 120 ms); a machine under load may need a second try.
      const dragToTop = async (position) => {
        const from = await page.locator(`ol.ranking li[data-position="${position}"] .place`).boundingBox();
        const to = await page.locator('ol.ranking li:nth-child(1) .place').boundingBox();
        const [x0, y0] = [from.x + from.width / 2, from.y + from.height / 2];
        const [x1, y1] = [to.x + 4, to.y + 3];
        await page.mouse.move(x0, y0);
        await page.mouse.down();
        for (let k = 1; k <= 40; ++k) {
          await page.mouse.move(x0 + (x1 - x0) * k / 40, y0 + (y1 - y0) * k / 40);
          await page.waitForTimeout(25);
        }
        await page.waitForTimeout(300);
        await page.mouse.move(x1 + 1, y1);
        await page.waitForTimeout(300);
        await page.mouse.up();
        await page.waitForTimeout(300);
      };
      for (let attempt = 0; attempt < 3 && (await positions())[0] !== before[3]; ++attempt) await dragToTop(before[3]);
      const dragged = await positions();
      if (dragged[0] !== before[3]) fail(`drag did not move the last clip to place 1: ${before} -> ${dragged}`);
      const draggedNames = await names();
      if (!draggedNames[0].startsWith('Place 1: video 4')) fail(`after the drag, place 1 is named '${draggedNames[0]}'`);
      await page.focus('ol.ranking li:nth-child(3)');
      await page.keyboard.press('Alt+ArrowUp');
      const up = await positions();
      const expectUp = [dragged[0], dragged[2], dragged[1], dragged[3]];
      if (String(up) !== String(expectUp)) fail(`Alt+ArrowUp: ${dragged} -> ${up}, expected ${expectUp}`);
      const status = (await page.textContent('#ranking-status')).trim();
      const moved = await page.evaluate(() => document.activeElement.getAttribute('aria-label'));
      if (!moved.startsWith('Place 2: ') || status !== `Video ${moved.slice('Place 2: video '.length)} is now in place 2.`)
        fail(`after Alt+ArrowUp focus on '${moved}', status '${status}'`);
      await page.focus('ol.ranking li:nth-child(1)');
      await page.keyboard.press('Alt+ArrowDown');
      order = await positions();
      const expect = [up[1], up[0], up[2], up[3]];
      if (String(order) !== String(expect)) fail(`Alt+ArrowDown: ${up} -> ${order}, expected ${expect}`);
      // Place 4's Move earlier by Enter: the video to place 3, the focus still on that button.
      const right = order;
      await page.focus('ol.ranking li:nth-child(4) button.up');
      await page.keyboard.press('Enter');
      order = await positions();
      const expectEarlier = [right[0], right[1], right[3], right[2]];
      if (String(order) !== String(expectEarlier)) fail(`Move earlier: ${right} -> ${order}, expected ${expectEarlier}`);
      const focusAfter = await page.evaluate(() => [document.activeElement.className, document.activeElement.closest('li').dataset.position]);
      if (String(focusAfter) !== `up,${right[3]}`) fail(`after Move earlier the focus is on ${focusAfter}`);
      await shot(page, '6-ranking-after-1280x800');
      await page.click('#submit');
    } else {
      const submit = page.locator('#submit');
      if (!(await submit.isDisabled())) fail(`task ${i + 1}: answering open before the clips played`);
      await playAll();
      const check = page.locator('#attention-instruction');
      if (await check.count()) {
        // Answered as the check asks, from what the page says.
        ++attention;
        const [dim, dir, text] = await check.evaluate((b) => [b.dataset.dimension, b.dataset.direction, b.textContent]);
        if (!text.startsWith('Attention check: ')) fail(`attention instruction '${text}'`);
        await inspectOnce('5-attention-check', arranged);
        await page.check(`input[name=dimension][value=${dim}]`);
        await page.check(`input[name=direction][value=${dir}]`);
      } else {
        await page.check('input[name=dimension][value=spc]');
        await page.check('input[name=direction][value=increase]');
        await inspectOnce((await page.locator('.banner:not(.attention)').count()) ? '3-practice' : '4-forced-choice', arranged);
      }
      await submit.click();
    }
    if (i === 2 && !reloaded) {
      // Reload in the middle: the page must continue at the fourth task (index 3), without consent.
      await page.waitForFunction(() => document.querySelector('h1').textContent.includes('Task 4'));
      await page.reload();
      reloaded = true;
      if (await page.locator('#consent-agree').count()) fail('the reload went back to consent');
    }
  }
  await page.waitForSelector('#q-submit');
  await page.selectOption('#q-age_range', '25-34');
  await page.selectOption('#q-agent_experience', 'some');
  await inspect('7-questionnaire');
  await page.click('#q-submit');
  await page.waitForSelector('#done-code');
  const code = await page.textContent('#done-code');
  if (!code.includes('TESTCODE')) fail(`completion text '${code}'`);
  await inspect('8-end');

  // The database: every answer, the participant's identifiers, the ranking as roles.
  if (sql('SELECT count(*) FROM responses') !== String(count)) fail(`responses: ${sql('SELECT count(*) FROM responses')}`);
  if (sql("SELECT count(*) FROM participants WHERE external_id = 'pw-participant' AND completed_at IS NOT NULL") !== '1')
    fail('participant not completed or external_id missing');
  if (sql("SELECT study_id || '/' || session_id FROM sessions") !== 'st-1/se-1') fail('STUDY_ID/SESSION_ID not recorded');
  if (sql("SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind IN ('practice', 'forced_choice') AND r.dimension = 'spc' AND r.direction = 'increase' AND r.plays >= 2") !== String(count - 2))
    fail('forced-choice answers');
  if (attention !== 1) fail(`${attention} attention checks shown`);
  if (sql("SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind = 'attention' AND r.attention_passed = 1 AND r.dimension = t.correct_dimension AND r.direction = t.correct_direction") !== '1')
    fail('the attention check is not recorded as passed');
  const stim = JSON.parse(sql("SELECT stimulus_ids FROM trials WHERE kind = 'ranking'"));
  const roles = order.map((p) => sql(`SELECT role FROM stimuli WHERE id = '${stim[p]}'`));
  const stored = sql("SELECT r.ranking FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE t.kind = 'ranking'");
  if (stored !== JSON.stringify(roles)) fail(`ranking stored ${stored}, expected ${JSON.stringify(roles)}`);
  if (sql("SELECT count(*) FROM playback_events WHERE type = 'ended'") < String(4 * 2 + 2 + 4)) fail('ended events');
  if (sql("SELECT age_range || '/' || agent_experience FROM questionnaire") !== '25-34/some') fail('questionnaire');
  if (errors.length) fail('page errors: ' + errors.join('; '));
  if (kinds.length !== 8) fail(`${kinds.length} page kinds inspected: ${kinds}`);
  console.log(`study_chromium_check: axe-core (no serious or critical violations), no horizontal scroll and no black bars over 10 % on ${kinds.length} page kinds at 1280x800 and 390x844: ${kinds.join(', ')}`);
  console.log('study_chromium_check: forced choice side by side at 1280x800, stacked at 390x844; the four ranking places in the 1280x800 viewport at scroll 0');
  console.log(`study_chromium_check: ${written.length} screenshots in ${shots}:\n  ${written.join('\n  ')}`);
  console.log(`study_chromium_check: ${count} tasks (one attention check passed, ${examples.length} examples), reload resumed at the fourth task, ranking ${stored}`);
} finally {
  await browser.close();
}
