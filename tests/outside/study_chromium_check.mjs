// Drives one participant through the study runner's pages in Chromium and checks the database.
// Usage: node study_chromium_check.mjs URL DB.sqlite [SCREENSHOT_DIR]
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [base, db, shots] = process.argv.slice(2);
const sql = (q) => execFileSync('sqlite3', ['-readonly', db, q], { encoding: 'utf8' }).trim();
const fail = (msg) => { throw new Error(`study_chromium_check: ${msg}`); };
if (shots) fs.mkdirSync(shots, { recursive: true });
const shot = async (page, name) => { if (shots) await page.screenshot({ path: path.join(shots, name + '.png'), fullPage: true }); };

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--autoplay-policy=no-user-gesture-required'],
});
const errors = [];
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.addInitScript(() => { window.GESTURELAB_NO_REDIRECT = true; });
  const page = await context.newPage();
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`${r.status()} ${r.url()}`); });
  page.on('request', (r) => { if (!r.url().startsWith(base)) errors.push('outside request ' + r.url()); });
  await page.goto(base + '?PROLIFIC_PID=pw-participant&STUDY_ID=st-1&SESSION_ID=se-1');
  await page.waitForSelector('#consent-agree');
  await shot(page, '1-consent');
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
  await shot(page, '2-instructions');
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
      await playAll();
      await shot(page, '5-ranking-before');
      const positions = () => page.$$eval('ol.ranking li', (lis) => lis.map((li) => Number(li.dataset.position)));
      const before = await positions();
      // Drag the last clip to the top (SortableJS), then move the (new) third one up by keyboard.
      // The whole list in view while dragging (at 1280x720 the page scrolls).
      await page.setViewportSize({ width: 1280, height: 1400 });
      // Drags the clip at `position` to the top of the list with the mouse, slowly (SortableJS
      // animates every reorder for 120 ms); a machine under load may need a second try.
      const dragToTop = async (position) => {
        const from = await page.locator(`ol.ranking li[data-position="${position}"] .place`).boundingBox();
        const to = await page.locator('ol.ranking li:nth-child(1)').boundingBox();
        const x = from.x + from.width / 2;
        await page.mouse.move(x, from.y + from.height / 2);
        await page.mouse.down();
        for (let k = 1; k <= 40; ++k) {
          await page.mouse.move(x, from.y + from.height / 2 + (to.y + 4 - from.y - from.height / 2) * k / 40);
          await page.waitForTimeout(25);
        }
        await page.waitForTimeout(300);
        await page.mouse.move(x + 1, to.y + 3);
        await page.waitForTimeout(300);
        await page.mouse.up();
        await page.waitForTimeout(300);
      };
      for (let attempt = 0; attempt < 3 && (await positions())[0] !== before[3]; ++attempt) await dragToTop(before[3]);
      const dragged = await positions();
      await page.setViewportSize({ width: 1280, height: 720 });
      if (dragged[0] !== before[3]) fail(`drag did not move the last clip first: ${before} -> ${dragged}`);
      await page.focus('ol.ranking li:nth-child(3)');
      await page.keyboard.press('Alt+ArrowUp');
      order = await positions();
      const expect = [dragged[0], dragged[2], dragged[1], dragged[3]];
      if (String(order) !== String(expect)) fail(`keyboard move: ${dragged} -> ${order}, expected ${expect}`);
      await shot(page, '6-ranking-after');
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
        await shot(page, '3-attention-check');
        await page.check(`input[name=dimension][value=${dim}]`);
        await page.check(`input[name=direction][value=${dir}]`);
      } else {
        await page.check('input[name=dimension][value=spc]');
        await page.check('input[name=direction][value=increase]');
      }
      if (i === 1) {
        await shot(page, '3-forced-choice');
        await page.setViewportSize({ width: 390, height: 844 });
        await shot(page, '4-forced-choice-phone');
        await page.setViewportSize({ width: 1280, height: 720 });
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
  await shot(page, '7-questionnaire');
  await page.click('#q-submit');
  await page.waitForSelector('#done-code');
  const code = await page.textContent('#done-code');
  if (!code.includes('TESTCODE')) fail(`completion text '${code}'`);
  await shot(page, '8-done');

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
  console.log(`study_chromium_check: ${count} tasks (one attention check passed, ${examples.length} examples), reload resumed at the fourth task, ranking ${stored}`);
} finally {
  await browser.close();
}
