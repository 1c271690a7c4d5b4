// Whole participant sessions of the study runner's pages, KEYBOARD ONLY (Tab, Shift+Tab, Enter,
// Space, arrow keys, typing into a select), in Firefox (Debian's firefox-esr over WebDriver BiDi)
// and in Chromium (Debian's, over CDP), both driven by puppeteer-core, at a phone-sized viewport
// (390x844) and at 1280x800. On every page: no horizontal scroll, no video box more than 10 %
// black bars, and every visible control is reached by Tab (one radio per group: the arrow keys
// reach the others); the forced choice's A and B stacked on the phone and side by side at
// 1280x800; at 1280x800 (and at 1280x720) the ranking's four places inside the viewport as the
// trial first shows (study_layout.mjs). Then the database rows of each session.
// Usage: node study_firefox_check.mjs URL DB.sqlite [SCREENSHOT_DIR]
import puppeteer from 'puppeteer-core';
import { videoBars, rankingInView, choiceArrangement } from './study_layout.mjs';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const [base, db, shots] = process.argv.slice(2);
const sql = (q) => execFileSync('sqlite3', ['-readonly', db, q], { encoding: 'utf8' }).trim();
if (shots) fs.mkdirSync(shots, { recursive: true });
const COUNT = 5;  // the test's set: 1 practice pair (set aside from the list), 3 pairs, 1 ranking group
const MAX_TABS = 80;  // presses before a control counts as unreachable

const RUNS = [
  { browser: 'firefox', width: 390, height: 844 },
  { browser: 'firefox', width: 1280, height: 800 },
  { browser: 'chrome', width: 390, height: 844 },
  { browser: 'chrome', width: 1280, height: 800 },
];

async function launch(kind) {
  if (kind === 'firefox') {
    return puppeteer.launch({
      browser: 'firefox', executablePath: process.env.FIREFOX || '/usr/bin/firefox-esr', headless: true,
      // Muted videos may play (they are started by a key press anyway).
      extraPrefsFirefox: { 'media.autoplay.default': 0 },
    });
  }
  return puppeteer.launch({
    browser: 'chrome', executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
    args: ['--no-sandbox', '--autoplay-policy=no-user-gesture-required'],
  });
}

async function session(browser, run, pid) {
  const name = `${run.browser} ${run.width}x${run.height}`;
  const fail = (msg) => { throw new Error(`study_firefox_check (${name}): ${msg}`); };
  const context = await browser.createBrowserContext();  // its own localStorage
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`${r.status()} ${r.url()}`); });
  await page.setViewport({ width: run.width, height: run.height });
  await page.evaluateOnNewDocument(() => { window.GESTURELAB_NO_REDIRECT = true; });
  const shot = async (label) => {
    if (shots) await page.screenshot({ path: path.join(shots, `${run.browser}-${run.width}-${label}.png`), fullPage: true });
  };
  const active = () => page.evaluate(() => {
    const a = document.activeElement;
    return a ? a.outerHTML.slice(0, 80) : '(none)';
  });
  // One Tab or Shift+Tab.
  const press = async (back) => {
    if (back) await page.keyboard.down('Shift');
    await page.keyboard.press('Tab');
    if (back) await page.keyboard.up('Shift');
  };
  // Whether Tab (or Shift+Tab) from the focused element stays in the page: a later (earlier)
  // focusable element exists that is not in the focused radio's group (Tab leaves a group).
  // Focus that leaves the page for the browser's own UI does not come back by keyboard in
  // headless Firefox, so the walks below never press Tab past the page's last control.
  const hasStop = (back) => page.evaluate((b) => {
    const a = document.activeElement || document.body;
    const all = [...document.querySelectorAll('button, input, select, textarea, a[href], [tabindex]')]
      .filter((e) => !e.disabled && e.tabIndex >= 0 && e.checkVisibility() && e !== a);
    const side = b ? Node.DOCUMENT_POSITION_PRECEDING : Node.DOCUMENT_POSITION_FOLLOWING;
    return all.some((e) => (a.compareDocumentPosition(e) & side) &&
      !(a.type === 'radio' && e.type === 'radio' && e.name === a.name));
  }, back);
  const focused = (selector) => page.evaluate((s) => !!document.activeElement && document.activeElement.matches(s), selector);
  // Tabs forwards to the page's last control, then Shift+Tabs back to its first; each control
  // focused on the way is passed to `visit`, which returns true to stop there.
  const walk = async (visit) => {
    if (await visit()) return true;
    for (const back of [false, true]) {
      for (let k = 0; k < MAX_TABS && (await hasStop(back)); ++k) {
        await press(back);
        if (await visit()) return true;
      }
    }
    return false;
  };
  // Tab or Shift+Tab until the focused element matches `selector`.
  const tabTo = async (selector) => {
    if (!(await walk(() => focused(selector))))
      fail(`'${selector}' is not reachable by Tab (focus on ${await active()})`);
  };
  // The page fits the viewport's width, its videos show no black bars, and Tab reaches every
  // visible, enabled control.
  const wide = run.width >= 1000;
  const checkPage = async (label) => {
    const over = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    if (over > 1) fail(`${label}: scrolls horizontally by ${over} px`);
    const bars = await videoBars(page);
    if (bars.length) fail(`${label}: ${bars.join('; ')}`);
    if (await page.$('.clips')) {
      const a = await choiceArrangement(page);
      if (a !== (wide ? 'side' : 'stacked')) fail(`${label}: A and B not ${wide ? 'side by side' : 'stacked'}: ${a}`);
    }
    const controls = await page.evaluate(() => {
      const keys = [];
      document.querySelectorAll('button, input, select, textarea, a[href], [tabindex="0"]').forEach((e, i) => {
        if (e.disabled || !e.checkVisibility()) return;
        e.dataset.kbdKey = e.type === 'radio' ? 'radio:' + e.name : 'c' + i;
        keys.push(e.dataset.kbdKey);
      });
      return [...new Set(keys)];
    });
    const seen = new Set();
    await walk(async () => {
      const at = await page.evaluate(() => document.activeElement && document.activeElement.dataset.kbdKey);
      if (at) seen.add(at);
      return seen.size === controls.length;
    });
    const missing = controls.filter((c) => !seen.has(c));
    if (missing.length) fail(`${label}: ${missing.length} of ${controls.length} controls not reached by Tab`);
  };
  const waitHeading = (text) => page.waitForFunction((t) => {
    const h = document.querySelector('h1');
    return h && h.textContent.trim() === t;
  }, { timeout: 20000 }, text).catch(async () => fail(`expected '${text}', page shows '${await page.evaluate(() => (document.querySelector('h1') || {}).textContent)}'`));
  // Plays every clip of the trial with its Play button (Enter), waits for each to end.
  const playAll = async () => {
    const positions = await page.$$eval('.clip', (cs) => cs.map((c) => c.dataset.position));
    for (const p of positions) {
      await tabTo(`.clip[data-position="${p}"] button.play`);
      await page.keyboard.press('Enter');
      await page.waitForSelector(`.clip[data-position="${p}"].ended`, { timeout: 20000 })
        .catch(() => fail(`clip ${p} did not play to its end`));
    }
    await page.waitForFunction(() => !document.querySelector('.hint') || document.querySelector('.hint').hidden, { timeout: 10000 });
  };
  const checked = (group) => page.evaluate((g) => (document.querySelector(`input[name=${g}]:checked`) || {}).value, group);

  await page.goto(`${base}?PROLIFIC_PID=${pid}&STUDY_ID=kbd&SESSION_ID=${run.browser}-${run.width}`);
  await page.waitForSelector('#consent-agree');
  await checkPage('consent');
  await shot('1-consent');
  await tabTo('#consent-agree');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#instructions-start');
  await checkPage('instructions');
  await tabTo('#instructions-start');
  await page.keyboard.press('Enter');

  let order = null;
  for (let i = 0; i < COUNT; ++i) {
    await waitHeading(`Task ${i + 1} of ${COUNT}`);
    if (await page.$('ol.ranking')) {
      if (wide) {
        // As the trial first shows: the four places in view, at 1280x800 and at 1280x720.
        for (const height of [run.height, 720]) {
          await page.setViewport({ width: run.width, height });
          const view = await rankingInView(page);
          if (view.length) fail(`ranking at ${run.width}x${height}: ${view.join('; ')}`);
        }
        await page.setViewport({ width: run.width, height: run.height });
      }
      await playAll();
      await checkPage('ranking');
      const positions = () => page.$$eval('ol.ranking li', (lis) => lis.map((li) => Number(li.dataset.position)));
      const before = await positions();
      // The third clip up by its keyboard shortcut (focus on the item, Alt+ArrowUp) ...
      await tabTo('ol.ranking li:nth-child(3)');
      await page.keyboard.down('Alt');
      await page.keyboard.press('ArrowUp');
      await page.keyboard.up('Alt');
      const moved = await positions();
      const expect1 = [before[0], before[2], before[1], before[3]];
      if (String(moved) !== String(expect1)) fail(`Alt+ArrowUp: ${before} -> ${moved}, expected ${expect1}`);
      // ... and the first one down by its Move down button (Enter).
      await tabTo('ol.ranking li:nth-child(1) button.down');
      await page.keyboard.press('Enter');
      order = await positions();
      const expect2 = [moved[1], moved[0], moved[2], moved[3]];
      if (String(order) !== String(expect2)) fail(`Move down: ${moved} -> ${order}, expected ${expect2}`);
      await shot('3-ranking');
      await tabTo('#submit');
      await page.keyboard.press('Enter');
    } else {
      if (!(await page.$eval('#submit', (b) => b.disabled))) fail(`task ${i + 1}: answering open before the clips played`);
      await playAll();
      // Space (' ') checks the first dimension the group's Tab stop lands on, ArrowDown the next (spc).
      await tabTo('input[name=dimension]');
      await page.keyboard.press(' ');
      await page.keyboard.press('ArrowDown');
      if ((await checked('dimension')) !== 'spc') fail(`task ${i + 1}: the arrow key chose '${await checked('dimension')}', not spc`);
      await tabTo('input[name=direction]');
      await page.keyboard.press(' ');
      if ((await checked('direction')) !== 'increase') fail(`task ${i + 1}: direction '${await checked('direction')}'`);
      if (i === 1) {
        await checkPage('forced choice');
        await shot('2-forced-choice');
      }
      await tabTo('#submit');
      await page.keyboard.press('Enter');
    }
  }
  await page.waitForSelector('#q-submit');
  await checkPage('questionnaire');
  // A closed select's type-ahead: "25" picks 25–34, "A" picks "A little" (value some).
  await tabTo('#q-age_range');
  await page.keyboard.type('25', { delay: 50 });
  await tabTo('#q-agent_experience');
  await page.keyboard.type('A');
  const values = await page.evaluate(() => [document.querySelector('#q-age_range').value, document.querySelector('#q-agent_experience').value]);
  if (String(values) !== '25-34,some') fail(`questionnaire by keyboard: ${values}`);
  await shot('4-questionnaire');
  await tabTo('#q-submit');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#done-code', { timeout: 20000 });
  const code = await page.$eval('#done-code', (e) => e.textContent);
  if (!code.includes('TESTCODE')) fail(`completion text '${code}'`);
  await checkPage('done');
  await shot('5-done');
  if (errors.length) fail('page errors: ' + errors.join('; '));
  await context.close();

  // The database: this participant's rows.
  const pidOf = sql(`SELECT id FROM participants WHERE external_id = '${pid}' AND completed_at IS NOT NULL`);
  if (!pidOf) fail('participant not completed or external_id missing');
  const where = `r.participant_id = '${pidOf}'`;
  const n = sql(`SELECT count(*) FROM responses r WHERE ${where}`);
  if (n !== String(COUNT)) fail(`responses: ${n}`);
  const fc = sql(`SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE ${where} AND t.kind != 'ranking' AND r.dimension = 'spc' AND r.direction = 'increase' AND r.plays >= 2`);
  if (fc !== String(COUNT - 1)) fail(`forced-choice answers: ${fc}`);
  const stim = JSON.parse(sql(`SELECT stimulus_ids FROM trials WHERE participant_id = '${pidOf}' AND kind = 'ranking'`));
  const roles = order.map((p) => sql(`SELECT role FROM stimuli WHERE id = '${stim[p]}'`));
  const stored = sql(`SELECT r.ranking FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = r.trial_idx WHERE ${where} AND t.kind = 'ranking'`);
  if (stored !== JSON.stringify(roles)) fail(`ranking stored ${stored}, expected ${JSON.stringify(roles)}`);
  const ended = Number(sql(`SELECT count(*) FROM playback_events WHERE participant_id = '${pidOf}' AND type = 'ended'`));
  if (ended < 2 * (COUNT - 1) + 4) fail(`ended events: ${ended}`);
  if (sql(`SELECT age_range || '/' || agent_experience FROM questionnaire WHERE participant_id = '${pidOf}'`) !== '25-34/some') fail('questionnaire row');
  console.log(`study_firefox_check: ${name}: ${COUNT} tasks by keyboard, ranking ${stored}`);
}

let k = 0;
// ONLY=BROWSER-WIDTH (e.g. firefox-390) runs that session alone.
const wanted = (r) => !process.env.ONLY || process.env.ONLY === `${r.browser}-${r.width}`;
for (const kind of ['firefox', 'chrome']) {
  if (!RUNS.some((r) => r.browser === kind && wanted(r))) continue;
  const browser = await launch(kind);
  try {
    for (const run of RUNS.filter((r) => r.browser === kind && wanted(r))) await session(browser, run, `kbd-${++k}`);
  } finally {
    await browser.close();
  }
}
