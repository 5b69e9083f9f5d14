// SPDX-License-Identifier: Apache-2.0
// adom view's page in a real browser: Debian's chromium, headless, driven by puppeteer-core
// (src/view/package.json). A hand-built pile (a support, a box on it, a lone box) is removed
// with its poses recorded, viewed with KBA's ranks, and the page loaded from its file with no
// network: the pick's pixel on the canvas is the highlight red, and playing the removal to its
// end leaves every box where the recording's last frame has it. Strings from outside stay text:
// a scene whose path holds the page's own template tokens and markup, ranked by a plug-in whose
// rank unit is a script (test/plugins/hostile_unit.cc), gives a page that becomes ready, runs
// no script of theirs and shows both as written.
//   node view_page_test.mjs ADOM_CLI SRC_VIEW_DIR TEST_PLUGIN_DIR
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [adom, viewDir, pluginDir] = process.argv.slice(2);
const puppeteer = createRequire(join(viewDir, 'package.json'))('puppeteer-core');
const work = mkdtempSync(join(tmpdir(), 'adom-view-'));
const box = (id, [x, y, z], bottom) => ({
  id, density: 2300, size: { x, y, z },
  pose: { position: { x: id === 3 ? 1 : 0, y: 0, z: bottom + z / 2 }, orientation: { w: 1, x: 0, y: 0, z: 0 } },
});
const scene = { objects: [box(1, [0.4, 0.4, 0.4], 0), box(2, [0.3, 0.3, 0.2], 0.4), box(3, [0.3, 0.3, 0.3], 0)] };
writeFileSync(join(work, 'pile.json'), JSON.stringify(scene));
const run = (...args) => execFileSync(adom, args, { stdio: ['ignore', 'pipe', 'inherit'] });
run('remove', '--engine', 'mujoco', '--scene', join(work, 'pile.json'), '--object', '1',
    '--record-poses', join(work, 'poses.json'));
run('view', '--scene', join(work, 'pile.json'), '--selector', 'kba', '--poses', join(work, 'poses.json'),
    '--out', join(work, 'pile.html'));
const recording = JSON.parse(readFileSync(join(work, 'poses.json'), 'utf8'));
// From behind box 1 and low, box 3 is hidden: partial knowledge does not rank it.
run('view', '--scene', join(work, 'pile.json'), '--selector', 'kba', '--knowledge', 'partial',
    '--viewpoint', '-3,0,1', '--out', join(work, 'unseen.html'));
// A whole clearing, played back step by step.
run('clear', '--engine', 'mujoco', '--scene', join(work, 'pile.json'), '--scenes', '--out',
    join(work, 'clear.json'));
run('view', '--task', join(work, 'clear.json'), '--out', join(work, 'clear.html'));
const clearing = JSON.parse(readFileSync(join(work, 'clear.json'), 'utf8'));
// A clearing with two hands (docs/two-hands.md): the counterweighted plank, its counterweight
// (3) lifted while the plank (2) is held, then the plank, on the support (1).
const aligned = (id, [x, y, z], cx, bottom) => ({
  id, density: 2300, size: { x, y, z },
  pose: { position: { x: cx, y: 0, z: bottom + z / 2 }, orientation: { w: 1, x: 0, y: 0, z: 0 } },
});
writeFileSync(join(work, 'plank.json'), JSON.stringify({ objects: [
  aligned(1, [0.4, 0.4, 0.4], 0, 0), aligned(2, [1.0, 0.3, 0.1], 0.3, 0.4),
  aligned(3, [0.2, 0.3, 0.4], -0.1, 0.5)] }));
run('clear', '--engine', 'mujoco', '--scene', join(work, 'plank.json'), '--planner', 'oracle',
    '--hands', '2', '--scenes', '--out', join(work, 'held.json'));
run('view', '--task', join(work, 'held.json'), '--out', join(work, 'held.html'));
const hostileName = '%ADOM_DATA%<img src=x onerror="window.pwned=2">%ADOM_IMPORTMAP%%ADOM_TITLE%.json';
writeFileSync(join(work, hostileName), JSON.stringify(scene));
run('--plugin-dir', pluginDir, 'view', '--scene', join(work, hostileName), '--selector', 'hostile',
    '--out', join(work, 'hostile.html'));

function fail(message) {
  console.error('view page: FAILED: ' + message);
  process.exit(1);
}

const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium',
  headless: 'new',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--window-size=800,600'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 800, height: 600 });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  // Offline: any request but the file itself fails the test.
  await page.setRequestInterception(true);
  page.on('request', (r) => (r.url().startsWith('file:') || r.url().startsWith('data:')
    ? r.continue() : (errors.push('fetched ' + r.url()), r.abort())));
  await page.goto('file://' + join(work, 'pile.html'));
  await page.waitForFunction('window.adom && window.adom.ready', { timeout: 30000 });
  if (errors.length) fail(errors.join('; '));

  const picked = await page.evaluate(() => window.adom.data.selected);
  if (picked !== 2 && picked !== 3) fail(`KBA picked box ${picked}, not 2 or 3`);
  const rgb = await page.evaluate((id) => { const p = window.adom.project(id); return window.adom.pixel(p.x, p.y); }, picked);
  // Red whatever the lighting: no palette colour (all channels >= 140) nor the rank ramp (dark
  // violet, teal, yellow) is three times as red as green and blue.
  const red = (c) => c[0] > 60 && c[0] > 3 * c[1] && c[0] > 3 * c[2];
  if (!red(rgb)) fail(`the pick's pixel is ${rgb}, not the highlight red`);
  const other = picked === 2 ? 3 : 2;
  const rgbOther = await page.evaluate((id) => { const p = window.adom.project(id); return window.adom.pixel(p.x, p.y); }, other);
  if (red(rgbOther)) fail(`box ${other} is red too: ${rgbOther}`);

  // Boxes 2 and 3 are both free (2 pi sr): the one KBA did not pick is outlined as tied, and the
  // legend names it.
  const tiedSeen = await page.evaluate(() => ({ tied: window.adom.data && window.adom.tied,
    legend: document.getElementById('legend').textContent }));
  if (JSON.stringify(tiedSeen.tied) !== JSON.stringify([other])) fail(`tied with the pick: ${tiedSeen.tied}, not [${other}]`);
  if (!tiedSeen.legend.includes(`tied with it, outlined: box ${other}`)) fail(`the legend does not name the tie: ${tiedSeen.legend}`);
  // Every box's id is on the canvas without hovering: its tag, white with dark digits, above it.
  for (const id of [1, 2, 3]) {
    const around = await page.evaluate((id) => {
      const p = window.adom.project(id, 'tag'), out = [];
      for (let dx = -6; dx <= 6; dx += 2) for (let dy = -4; dy <= 4; dy += 2) out.push(window.adom.pixel(p.x + dx, p.y + dy));
      return out;
    }, id);
    const white = around.some((c) => c.every((v) => v >= 250)), dark = around.some((c) => c.every((v) => v <= 160));
    if (!white || !dark) fail(`box ${id}'s id tag is not drawn: ${JSON.stringify(around)}`);
  }
  // The playback names the box it removes.
  await page.evaluate(() => window.adom.seek(0.5));
  const clockText = await page.evaluate(() => document.getElementById('clock').textContent);
  if (!clockText.startsWith('box 1 removed: ')) fail(`the playback's clock reads '${clockText}'`);
  await page.evaluate(() => window.adom.seek(1));
  const positions = await page.evaluate(() => window.adom.positions());
  const last = recording.frames[recording.frames.length - 1].scene.objects;
  if ('1' in positions) fail('the removed box is still shown at the end');
  for (const o of last) {
    const p = positions[o.id], q = o.pose.position;
    if (!p) fail(`box ${o.id} is not shown at the end`);
    const d = Math.hypot(p[0] - (q.x ?? 0), p[1] - (q.y ?? 0), p[2] - (q.z ?? 0));
    if (d > 1e-6) fail(`box ${o.id} ends ${d} m from the recording's last pose`);
  }

  // The clearing: after its first step only that box is gone, the label names it; at the end
  // no box is left.
  const played = await browser.newPage();
  played.on('pageerror', (e) => errors.push(String(e)));
  await played.goto('file://' + join(work, 'clear.html'));
  await played.waitForFunction('window.adom && window.adom.ready', { timeout: 30000 });
  if (errors.length) fail(errors.join('; '));
  const first = clearing.steps[0].removed;
  await played.evaluate(() => window.adom.seek(1e-3));
  const afterFirst = await played.evaluate(() => ({ shown: Object.keys(window.adom.positions()),
    label: document.getElementById('clock').textContent }));
  if (afterFirst.shown.includes(String(first)) || afterFirst.shown.length !== 2)
    fail(`after step 1 (box ${first} removed) the page shows ${afterFirst.shown}`);
  if (!afterFirst.label.includes(`removed box ${first}`)) fail(`step 1 is labelled '${afterFirst.label}'`);
  await played.evaluate(() => window.adom.seek(1));
  const atEnd = await played.evaluate(() => Object.keys(window.adom.positions()));
  if (atEnd.length) fail(`boxes ${atEnd} are still shown after the clearing`);
  console.log(`view page: a clearing of ${clearing.steps.length} steps plays back box by box`);

  // The held step: after it the lifted box and the held one are gone, and the label says so.
  const held = await browser.newPage();
  held.on('pageerror', (e) => errors.push(String(e)));
  await held.goto('file://' + join(work, 'held.html'));
  await held.waitForFunction('window.adom && window.adom.ready', { timeout: 30000 });
  if (errors.length) fail(errors.join('; '));
  await held.evaluate(() => window.adom.seek(1e-3));
  const afterHold = await held.evaluate(() => ({ shown: Object.keys(window.adom.positions()),
    label: document.getElementById('clock').textContent }));
  if (afterHold.shown.join() !== '1') fail(`after the held step the page shows ${afterHold.shown}`);
  if (!afterHold.label.includes('removed box 3 holding box 2'))
    fail(`the held step is labelled '${afterHold.label}'`);
  console.log('view page: a held step shows both boxes gone and names the held one');

  // A box the selector did not see is grey, neither a palette colour nor on the rank ramp.
  const unseen = await browser.newPage();
  unseen.on('pageerror', (e) => errors.push(String(e)));
  await unseen.goto('file://' + join(work, 'unseen.html'));
  await unseen.waitForFunction('window.adom && window.adom.ready', { timeout: 30000 });
  if (errors.length) fail(errors.join('; '));
  const grey = await unseen.evaluate(() => ({ ranked: Object.keys(window.adom.data.ranks),
    rgb: (() => { const p = window.adom.project(3); return window.adom.pixel(p.x, p.y); })() }));
  if (grey.ranked.includes('3')) fail(`box 3 was ranked from behind box 1: ${grey.ranked}`);
  if (Math.max(...grey.rgb) - Math.min(...grey.rgb) > 24) fail(`the unseen box 3 is coloured ${grey.rgb}, not grey`);
  console.log(`view page: the unseen box is grey (${grey.rgb}), the tie outlined, every id tagged`);

  const hostile = await browser.newPage();
  hostile.on('pageerror', (e) => errors.push(String(e)));
  await hostile.goto('file://' + join(work, 'hostile.html'));
  await hostile.waitForFunction('window.adom && window.adom.ready', { timeout: 30000 });
  if (errors.length) fail(errors.join('; '));
  const seen = await hostile.evaluate(() => ({
    pwned: window.pwned, images: document.images.length, title: document.title,
    heading: document.getElementById('title').textContent,
    legend: document.getElementById('legend').textContent,
  }));
  if (seen.pwned !== undefined || seen.images) fail(`a string from outside ran as markup: ${JSON.stringify(seen)}`);
  if (!seen.heading.includes(hostileName) || !seen.title.includes(hostileName))
    fail(`the path is not shown as written: ${JSON.stringify(seen)}`);
  if (!seen.legend.includes('<img src=x onerror="window.pwned=1">'))
    fail(`the rank unit is not shown as written: ${seen.legend}`);
  console.log(`view page: markup from the path and a plug-in's rank unit shown as text`);
  console.log(`view page: box ${picked} drawn red at its pixel (${rgb}), ${last.length} boxes end at the recorded poses`);
} finally {
  await browser.close();
}
