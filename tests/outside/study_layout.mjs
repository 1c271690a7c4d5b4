// Layout checks of the study runner's participant pages, shared by study_chromium_check.mjs
// (playwright-core) and study_firefox_check.mjs (puppeteer-core): each takes the page and uses
// only page.evaluate, which both drivers have. Each returns a list of problems (empty: fine).

// Waits until every <video> of the page has its metadata (videoWidth/videoHeight), at most 15 s.
export async function videosReady(page) {
  for (let k = 0; k < 150; ++k) {
    const waiting = await page.evaluate(() => [...document.querySelectorAll('video')].filter((v) => !v.videoWidth).length);
    if (!waiting) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error('study_layout: videos without metadata after 15 s');
}

// Black bars: for every <video>, the share of its box that the picture does not cover, from
// videoWidth/videoHeight and the element's object-fit (contain, the default, letterboxes;
// fill stretches: then the picture's distortion counts instead). More than `max` (0.10) is a
// problem, as is a video with no box at all.
export async function videoBars(page, max = 0.10) {
  await videosReady(page);
  const videos = await page.evaluate(() => [...document.querySelectorAll('video')].map((v) => {
    const r = v.getBoundingClientRect();
    const cs = getComputedStyle(v);
    // The content box (object-fit works in it).
    const w = r.width - parseFloat(cs.borderLeftWidth) - parseFloat(cs.borderRightWidth) - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
    const h = r.height - parseFloat(cs.borderTopWidth) - parseFloat(cs.borderBottomWidth) - parseFloat(cs.paddingTop) - parseFloat(cs.paddingBottom);
    return { name: v.getAttribute('aria-label'), w, h, vw: v.videoWidth, vh: v.videoHeight, fit: cs.objectFit, visible: v.checkVisibility() };
  }));
  const problems = [];
  for (const v of videos) {
    if (!v.visible) continue;
    if (!(v.w > 0 && v.h > 0)) { problems.push(`${v.name}: no box (${v.w}x${v.h})`); continue; }
    let s;  // the picture's scale in the box
    const contain = Math.min(v.w / v.vw, v.h / v.vh);
    if (v.fit === 'fill') {
      const distortion = Math.abs((v.w / v.h) / (v.vw / v.vh) - 1);
      if (distortion > max) problems.push(`${v.name}: stretched by ${(100 * distortion).toFixed(1)} % (box ${v.w.toFixed(0)}x${v.h.toFixed(0)}, video ${v.vw}x${v.vh})`);
      continue;
    } else if (v.fit === 'cover') {
      continue;  // no bars (the picture is cropped instead)
    } else if (v.fit === 'none') {
      s = 1;
    } else if (v.fit === 'scale-down') {
      s = Math.min(1, contain);
    } else {
      s = contain;
    }
    const covered = Math.min(v.w, v.vw * s) * Math.min(v.h, v.vh * s);
    const bars = 1 - covered / (v.w * v.h);
    if (bars > max) problems.push(`${v.name}: ${(100 * bars).toFixed(1)} % black bars (box ${v.w.toFixed(0)}x${v.h.toFixed(0)}, video ${v.vw}x${v.vh}, object-fit ${v.fit})`);
  }
  return problems;
}

// Every ranking place (li) and its video entirely inside the viewport, at the current scroll.
export async function rankingInView(page) {
  const r = await page.evaluate(() => ({
    scrollY: window.scrollY, vw: window.innerWidth, vh: window.innerHeight,
    places: [...document.querySelectorAll('ol.ranking li')].map((li) => {
      const box = (e) => { const b = e.getBoundingClientRect(); return [b.left, b.top, b.right, b.bottom]; };
      return { name: li.getAttribute('aria-label'), li: box(li), video: box(li.querySelector('video')) };
    }),
  }));
  const problems = [];
  if (r.places.length !== 4) problems.push(`${r.places.length} ranking places, not 4`);
  const inside = ([l, t, rt, b]) => l >= 0 && t >= 0 && rt <= r.vw + 0.5 && b <= r.vh + 0.5;
  for (const p of r.places) {
    for (const what of ['li', 'video'])
      if (!inside(p[what])) problems.push(`${p.name}: its ${what === 'li' ? 'place' : 'video'} [${p[what].map((x) => x.toFixed(0))}] is not inside the ${r.vw}x${r.vh} viewport (scrollY ${r.scrollY})`);
  }
  return problems;
}

// The forced choice's clips A and B: 'side' (B right of A, tops level), 'stacked' (B below A),
// or a description of something else.
export async function choiceArrangement(page) {
  const [a, b] = await page.evaluate(() => Array.from([...document.querySelectorAll('.clips')].at(-1).querySelectorAll(':scope > .clip'))
    .map((c) => { const r = c.getBoundingClientRect(); return { l: r.left, t: r.top, r: r.right, b: r.bottom }; }));
  if (!a || !b) return 'fewer than two clips';
  if (b.l >= a.r - 1 && Math.abs(b.t - a.t) < 2) return 'side';
  if (b.t >= a.b - 1 && Math.abs(b.l - a.l) < 2) return 'stacked';
  return `A [${[a.l, a.t, a.r, a.b].map(Math.round)}], B [${[b.l, b.t, b.r, b.b].map(Math.round)}]`;
}

// The page fits the viewport's width.
export async function horizontalScroll(page) {
  const over = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  return over > 1 ? [`scrolls horizontally by ${over} px`] : [];
}
