// The participant pages of `gesturelab study serve` (docs/study-runner.md, "JSON API"):
// consent -> instructions (of the study's blocks; one labelled example per dimension unless the
// definition has them off) -> the trials the server hands
// out one at a time (practice, forced choice, attention checks, ranking) -> optional
// questionnaire -> completion code and redirect (or, after too many failed attention checks, a
// polite end without a code). The server decides
// everything: which trial is next (so a reload resumes there), whether answering is open (every
// clip has ended once), and when the study is complete. Texts come from text-LANG.json.
'use strict';
(() => {
  const TOKEN_KEY = 'gesturelab-session';
  const app = document.getElementById('app');
  let T = {};  // the texts
  let S = {};  // the study (GET /api/study): its blocks, practice trials, examples
  const fmt = (s, vars) => s.replace(/\{(\w+)\}/g, (_, k) => (k in vars ? vars[k] : ''));
  const el = (tag, attrs = {}, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else if (v !== false && v !== undefined) e.setAttribute(k, v === true ? '' : v);
    }
    for (const kid of kids) if (kid) e.append(kid);
    return e;
  };
  // A video's box follows the video's own aspect ratio (style.css: aspect-ratio and a width
  // that keeps its height under --video-max-h), so the card shows no black bars. 4:3 until the
  // metadata says otherwise.
  const fitVideo = (video) => {
    const fit = () => {
      if (!video.videoWidth || !video.videoHeight) return;
      video.style.setProperty('--ar-w', video.videoWidth);
      video.style.setProperty('--ar-h', video.videoHeight);
    };
    video.addEventListener('loadedmetadata', fit);
    fit();
    return video;
  };
  const show = (...nodes) => { app.replaceChildren(...nodes.filter(Boolean)); const h = app.querySelector('h1'); if (h) { h.tabIndex = -1; h.focus(); } };

  async function api(method, path, body) {
    const headers = { 'Content-Type': 'application/json' };
    const token = localStorage.getItem(TOKEN_KEY);
    if (token) headers.Authorization = 'Bearer ' + token;
    const r = await fetch(path, { method, headers, body: body === undefined ? (method === 'POST' ? '' : undefined) : JSON.stringify(body) });
    let json = null;
    try { json = await r.json(); } catch (e) { json = null; }
    return { status: r.status, json };
  }
  const fail = (msg) => show(el('p', { role: 'alert', text: fmt(T.error || 'Error: {message}', { message: msg }) }));

  async function start() {
    const lang = (document.documentElement.lang || 'en').slice(0, 2);
    T = await (await fetch('/static/text-' + lang + '.json')).json();
    // The study definition's texts (docs/study-runner.md, GET /api/study) over the page's own.
    const study = await api('GET', '/api/study');
    if (study.status === 200 && study.json) S = study.json;
    if (S.texts && S.texts[lang]) Object.assign(T, S.texts[lang]);
    document.title = T.title;
    if (localStorage.getItem(TOKEN_KEY)) {
      const r = await api('GET', '/api/trial');
      if (r.status === 200) return render(r.json);
      localStorage.removeItem(TOKEN_KEY);  // an unknown session: start again
    }
    consent();
  }

  function consent() {
    show(el('h1', { text: T.consent_heading }), el('p', { text: T.consent_body }),
      el('button', { id: 'consent-agree', class: 'primary', text: T.consent_agree, onclick: async () => {
        const q = new URLSearchParams(location.search);
        const keep = new URLSearchParams();
        for (const k of ['PROLIFIC_PID', 'STUDY_ID', 'SESSION_ID']) if (q.has(k)) keep.set(k, q.get(k));
        const r = await api('POST', '/api/session?' + keep.toString());
        if (r.status !== 201) return fail(r.json ? r.json.message : 'HTTP ' + r.status);
        localStorage.setItem(TOKEN_KEY, r.json.token);
        instructions();
      } }));
  }

  // The instructions of the study's blocks: the forced choice's (the dimensions, then the
  // labelled examples unless the study has them off) and the ranking's.
  async function instructions() {
    const blocks = S.blocks || ['forced_choice', 'ranking'];
    const choice = blocks.includes('forced_choice'), rank = blocks.includes('ranking');
    const list = el('ul');
    for (const [, d] of Object.entries(T.dimensions))
      list.append(el('li', { text: d.name + ': ' + d.increase.replace(/^B /, '') + ' / ' + d.decrease.replace(/^B /, '') }));
    // One labelled example per dimension of the study, from pairs outside the participant's tasks.
    const examples = el('section', { id: 'examples', 'aria-labelledby': 'examples-heading' });
    const r = choice && S.examples !== false ? await api('GET', '/api/examples') : null;
    if (r && r.status === 200 && r.json.examples.length) {
      examples.append(el('h2', { id: 'examples-heading', text: T.examples_heading }), el('p', { text: T.examples_intro }));
      for (const ex of r.json.examples) {
        const d = T.dimensions[ex.dimension] || { name: ex.dimension };
        const label = fmt(T.example_label, { name: d.name, answer: d[ex.direction] || ex.direction });
        const clips = el('div', { class: 'clips' }, ...ex.clips.map((c, i) => el('div', { class: 'clip' },
          el('div', { class: 'label', text: fmt(T.clip_label, { label: 'AB'[i] }) }),
          fitVideo(el('video', { src: c.url, controls: true, preload: 'metadata', playsinline: true, muted: true, 'aria-label': label + ' ' + fmt(T.clip_label, { label: 'AB'[i] }) })))));
        examples.append(el('figure', { class: 'example', 'data-dimension': ex.dimension, 'data-direction': ex.direction },
          el('figcaption', { text: label }), clips));
      }
    }
    const start = (S.practice_trials === 0 && T.instructions_start_tasks) || T.instructions_start;
    show(el('h1', { text: T.instructions_heading }),
      choice ? el('p', { text: T.instructions_body }) : null, choice ? list : null,
      examples.childElementCount ? examples : null,
      rank ? el('p', { text: choice ? T.instructions_ranking : T.instructions_ranking_only }) : null,
      el('button', { id: 'instructions-start', class: 'primary', text: start, onclick: next }));
  }

  async function next() {
    const r = await api('GET', '/api/trial');
    if (r.status !== 200) return fail(r.json ? r.json.message : 'HTTP ' + r.status);
    render(r.json);
  }

  function render(trial) {
    if (trial.done && trial.ended) return ended(trial);
    const items = trial.questionnaire_items || ['age_range', 'gender', 'agent_experience'];
    if (trial.done) return trial.questionnaire || !items.length ? done(trial) : questionnaire(trial, items);
    if (trial.kind === 'ranking') return ranking(trial);
    return forcedChoice(trial);
  }

  // A clip's video with its play/replay button and playback events (sent to the server, which
  // answers whether the trial is now answerable). `side` (the ranking's place and moves) goes
  // beside the video with the clip's own controls; box.restart() plays it from the start.
  function clipView(trial, clip, label, onAnswerable, side) {
    const video = el('video', { src: clip.url, preload: 'auto', playsinline: true, muted: true, 'aria-label': fmt(T.clip_label, { label }) });
    video.muted = true;
    fitVideo(video);
    const send = (type, extra = {}) => api('POST', '/api/event', { trial: trial.index, position: clip.position, type, media_time: video.currentTime || 0, ...extra })
      .then((r) => { if (r.status === 200 && r.json.answerable) onAnswerable(); });
    const box = el('div', { class: 'clip' + (clip.ended ? ' ended' : ''), 'data-position': clip.position });
    box.restart = () => { video.currentTime = 0; return video.play().catch(() => {}); };
    const play = el('button', { class: 'play', type: 'button', text: fmt(clip.ended ? T.replay : T.play, { label }), onclick: () => box.restart() });
    video.addEventListener('play', () => send('play'));
    video.addEventListener('pause', () => { if (!video.ended) send('pause'); });
    video.addEventListener('seeked', () => { if (video.currentTime > 0.05) send('seek'); });
    video.addEventListener('stalled', () => send('stall'));
    video.addEventListener('error', () => send('error', { detail: video.error ? 'MediaError ' + video.error.code : 'error' }));
    video.addEventListener('ended', () => {
      box.classList.add('ended');
      play.textContent = fmt(T.replay, { label });
      send('ended');
    });
    const report = el('button', { type: 'button', class: 'report', text: T.does_not_play, onclick: () => { send('no_play'); report.replaceWith(el('span', { text: T.reported })); } });
    const name = el('div', { class: 'label', text: fmt(T.clip_label, { label }) });
    if (side) box.append(video, el('div', { class: 'side' }, side[0], name, play, side[1], report));
    else box.append(name, video, el('div', { class: 'row' }, play, report));
    return box;
  }

  function header(trial) {
    return [el('h1', { text: fmt(T.progress, { n: trial.index + 1, count: trial.count }) }),
      trial.kind === 'practice' ? el('p', { class: 'banner', text: T.practice_banner }) : null,
      trial.kind === 'attention' ? el('p', { class: 'banner attention', id: 'attention-instruction', 'data-dimension': trial.required.dimension, 'data-direction': trial.required.direction, text: attentionText(trial) }) : null];
  }

  // The attention check's instruction in this page's language (the server's English text
  // otherwise).
  function attentionText(trial) {
    const d = trial.required && T.dimensions[trial.required.dimension];
    if (!d || !T.attention_instruction) return trial.instruction;
    return fmt(T.attention_instruction, { dimension: d.name, answer: d[trial.required.direction] });
  }

  function forcedChoice(trial) {
    let answerable = trial.answerable;
    const submit = el('button', { id: 'submit', class: 'primary', type: 'submit', text: T.submit, disabled: true });
    const hint = el('p', { class: 'hint', text: T.play_first, hidden: answerable });
    const dims = el('fieldset', {}, el('legend', { text: T.choice_question }));
    const dirs = el('fieldset', { hidden: true }, el('legend', { text: T.direction_question }));
    const update = () => {
      const dim = form.querySelector('input[name=dimension]:checked');
      const dir = form.querySelector('input[name=direction]:checked');
      hint.hidden = answerable;
      submit.disabled = !(answerable && dim && dir);
    };
    for (const [key, d] of Object.entries(T.dimensions)) {
      dims.append(el('label', { class: 'option' }, el('input', { type: 'radio', name: 'dimension', value: key, onchange: () => {
        dirs.replaceChildren(el('legend', { text: T.direction_question }));
        for (const dir of ['increase', 'decrease'])
          dirs.append(el('label', { class: 'option' }, el('input', { type: 'radio', name: 'direction', value: dir, onchange: update }), ' ' + d[dir]));
        dirs.hidden = false;
        update();
      } }), ' ' + d.name));
    }
    const onAnswerable = () => { answerable = true; update(); };
    const clips = el('div', { class: 'clips' }, ...trial.clips.map((c, i) => clipView(trial, c, 'AB'[i], onAnswerable)));
    const form = el('form', { onsubmit: async (ev) => {
      ev.preventDefault();
      submit.disabled = true;
      const body = { trial: trial.index, dimension: form.querySelector('input[name=dimension]:checked').value,
                     direction: form.querySelector('input[name=direction]:checked').value };
      answer(body);
    } }, dims, dirs, hint, submit);
    show(...header(trial), clips, form);
  }

  function ranking(trial) {
    let answerable = trial.answerable;
    const intent = T.intents[trial.intent] || trial.intent;
    const submit = el('button', { id: 'submit', class: 'primary', type: 'button', text: T.submit, disabled: !answerable });
    const hint = el('p', { class: 'hint', text: T.play_first, hidden: answerable });
    const onAnswerable = () => { answerable = true; submit.disabled = false; hint.hidden = true; };
    // The study's question in this page's language (the server's English text otherwise).
    const question = T.ranking_question ? fmt(T.ranking_question, { intent }) : trial.question;
    // The four places, 1 to 4 in reading order (a 2x2 grid on wide screens, one column on a
    // phone). Each place card is focusable and named "Place N: video L"; Alt (or Ctrl) with
    // ArrowUp moves it one place earlier, with ArrowDown one place later, as do its Move earlier
    // / Move later buttons; a status line says where it went. (Not Alt+ArrowLeft/Right: those
    // are the browsers' Back and Forward.)
    const list = el('ol', { class: 'ranking', 'aria-label': question });
    const status = el('p', { id: 'ranking-status', class: 'visually-hidden', role: 'status' });
    const renumber = () => list.querySelectorAll('li').forEach((li, i) => {
      li.querySelector('.place').textContent = fmt(T.position, { n: i + 1 });
      li.setAttribute('aria-label', fmt(T.place_name, { n: i + 1, label: li.dataset.label }));
    });
    const announce = (li) => {
      const n = [...list.children].indexOf(li) + 1;
      status.textContent = fmt(T.moved, { n, label: li.dataset.label });
    };
    // Focus stays on what moved it: the place, or the button pressed.
    const move = (li, delta, focus = li) => {
      const sib = delta < 0 ? li.previousElementSibling : li.nextElementSibling;
      if (!sib) return;
      if (delta < 0) list.insertBefore(li, sib); else list.insertBefore(sib, li);
      renumber();
      announce(li);
      focus.focus();
    };
    const boxes = [];
    trial.clips.forEach((c, i) => {
      const label = String(i + 1);
      const li = el('li', { tabindex: 0, 'data-position': c.position, 'data-label': label, 'aria-describedby': 'ranking-keys', onkeydown: (ev) => {
        if (ev.target !== li || !(ev.altKey || ev.ctrlKey)) return;
        if (ev.key === 'ArrowUp') { ev.preventDefault(); move(li, -1); }
        if (ev.key === 'ArrowDown') { ev.preventDefault(); move(li, 1); }
      } });
      const moves = el('div', { class: 'moves' },
        el('button', { type: 'button', class: 'up', text: T.move_up, 'aria-label': fmt(T.move_up_name, { label }), onclick: (ev) => move(li, -1, ev.currentTarget) }),
        el('button', { type: 'button', class: 'down', text: T.move_down, 'aria-label': fmt(T.move_down_name, { label }), onclick: (ev) => move(li, 1, ev.currentTarget) }));
      const box = clipView(trial, c, label, onAnswerable, [el('span', { class: 'place' }), moves]);
      boxes.push(box);
      li.append(box);
      list.append(li);
    });
    renumber();
    if (window.Sortable) window.Sortable.create(list, { animation: 120, forceFallback: true, filter: 'button, video', preventOnFilter: false,
      onEnd: (ev) => { renumber(); if (ev.oldIndex !== ev.newIndex) announce(ev.item); } });
    // forceFallback: SortableJS's own pointer dragging, the same for mouse and touch.
    const playAll = el('button', { id: 'play-all', type: 'button', text: T.play_all, onclick: () => boxes.forEach((b) => b.restart()) });
    submit.addEventListener('click', () => {
      submit.disabled = true;
      answer({ trial: trial.index, order: [...list.querySelectorAll('li')].map((li) => Number(li.dataset.position)) });
    });
    show(...header(trial), el('p', { id: 'ranking-question', text: question }),
      el('div', { class: 'ranking-tools' }, playAll, el('p', { id: 'ranking-keys', class: 'keys-hint', text: T.ranking_keys })),
      list, status, hint, submit);
  }

  async function answer(body) {
    const r = await api('POST', '/api/answer', body);
    if (r.status === 200) return render(r.json.next);
    if (r.status === 409 && r.json && r.json.error === 'already_answered') return next();
    if (r.status === 409 && r.json && r.json.error === 'session_ended') return render(r.json.next);
    fail(r.json ? r.json.message : 'HTTP ' + r.status);
  }

  function questionnaire(trial, items) {
    const form = el('form', { id: 'questionnaire' });
    for (const q of items) {
      const select = el('select', { name: q, id: 'q-' + q }, el('option', { value: '', text: '—' }));
      for (const [v, label] of Object.entries(T.answers[q])) select.append(el('option', { value: v, text: label }));
      select.append(el('option', { value: 'no_answer', text: T.no_answer }));
      form.append(el('p', {}, el('label', { for: 'q-' + q, text: T[q] }), el('br'), select));
    }
    const send = async (skip) => {
      const body = {};
      if (!skip) for (const s of form.querySelectorAll('select')) if (s.value) body[s.name] = s.value;
      const r = await api('POST', '/api/questionnaire', body);
      if (r.status === 200) return done(r.json.next);
      if (r.status === 409) return done(trial);
      fail(r.json ? r.json.message : 'HTTP ' + r.status);
    };
    form.append(el('button', { id: 'q-submit', class: 'primary', type: 'submit', text: T.questionnaire_submit }), ' ',
      el('button', { id: 'q-skip', type: 'button', text: T.questionnaire_skip, onclick: () => send(true) }));
    form.addEventListener('submit', (ev) => { ev.preventDefault(); send(false); });
    show(el('h1', { text: T.questionnaire_heading }), form);
  }

  // The session ended early (too many failed attention checks): no code, no redirect.
  function ended(trial) {
    show(el('h1', { text: T.ended_heading }),
      el('p', { id: 'ended', text: fmt(T.ended_body, { failed: trial.attention_failed }) }));
  }

  // Reached only from the server's "done" (the last answer is committed).
  function done(trial) {
    if (!trial.completion_code) return show(el('h1', { text: T.done_heading }), el('p', { text: T.done_no_code }));
    show(el('h1', { text: T.done_heading }),
      el('p', { id: 'done-code', text: fmt(T.done_code, { code: trial.completion_code }) }),
      el('p', { text: T.done_redirect }), el('p', {}, el('a', { href: trial.redirect, text: trial.redirect })));
    if (!window.GESTURELAB_NO_REDIRECT) setTimeout(() => { location.href = trial.redirect; }, 3000);
  }

  start().catch((e) => fail(String(e)));
})();
