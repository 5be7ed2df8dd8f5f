// The studio page with accounts (docs/studio.md, "Accounts"), in headless
// Chromium: the sign-in form until a sign-in succeeds, the signed-in user as
// the transcriber, writes that need the session's CSRF token, and a reviewer
// approving a revision from the history.
//   node --test accounts.test.mjs   (HANDSHAPE_CLI names the built binary)
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { launchBrowser, startStudio } from './browser.mjs';

const CLI = process.env.HANDSHAPE_CLI;
if (!CLI) throw new Error('set HANDSHAPE_CLI to the built handshape binary');

const PASSWORDS = { ana: 'ana-password-1', rui: 'rui-password-1' };

// Opens the page and signs in as `name` through the form.
async function signInAs(context, url, name, password = PASSWORDS[name]) {
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', e => page.errors.push(e.message));
  await page.goto(url);
  await page.waitForSelector('#sign-in:not([hidden])');
  await page.fill('#sign-in-name', name);
  await page.fill('#sign-in-password', password);
  await page.click('#sign-in-form button[type=submit]');
  return page;
}
const ready = page => page.waitForFunction(() => document.getElementById('status').textContent === 'Ready',
                                           null, { timeout: 30000 });

describe('handshape studio with accounts', () => {
  let studio, browser, dir;
  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'handshape-accounts-'));
    const db = path.join(dir, 'lexicon.sqlite');
    for (const [name, role] of [['ana', 'transcriber'], ['rui', 'reviewer']])
      execFileSync(CLI, ['lexicon', 'user', 'add', name, '--role', role, '--db', db], { input: `${PASSWORDS[name]}\n` });
    studio = await startStudio(CLI, { db, dir, args: ['--accounts'] });
    browser = await launchBrowser();
  });
  after(async () => {
    await browser?.close();
    await studio?.stop();
    fs.rmSync(dir, { recursive: true, force: true });
  });

  test('sign in, save as yourself, and a reviewer approves the revision', async () => {
    // A wrong password is refused on the form; nothing else loads.
    let page = await signInAs(browser.context, studio.url, 'ana', 'not-her-password');
    await page.waitForFunction(() => document.getElementById('sign-in-error').textContent !== '', null, { timeout: 10000 });
    assert.equal(await page.isVisible('#sign-in'), true);
    await page.fill('#sign-in-password', PASSWORDS.ana);
    await page.click('#sign-in-form button[type=submit]');
    await ready(page);
    assert.equal(await page.isVisible('#sign-in'), false);
    assert.match(await page.textContent('#signed-in-as'), /Signed in as ana \(transcriber\)/);
    assert.equal(await page.inputValue('#transcriber'), 'ana');
    assert.equal(await page.getAttribute('#transcriber', 'readonly'), '');

    // A save is recorded as hers; a transcriber gets no review buttons.
    await page.fill('#gloss', 'ACCOUNT-TEST');
    await page.click('#save');
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved'));
    const sign = (await page.textContent('#editing')).match(/#(\d+)/)[1];
    assert.match(await page.textContent('#history li[data-revision="1"]'), /ana/);
    assert.equal(await page.locator('#history').getByRole('button', { name: 'Approve' }).count(), 0);
    // The same request without the session's CSRF token is refused.
    const status = await page.evaluate(async () => (await fetch('/api/signs', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ gloss: 'NO-TOKEN', dominant: { format: 'handshape/1' } }) })).status);
    assert.equal(status, 403);
    await page.click('#sign-out');
    await page.waitForSelector('#sign-in:not([hidden])');
    await page.close();

    // The reviewer opens it and approves revision 1 with a comment.
    page = await signInAs(browser.context, studio.url, 'rui');
    await ready(page);
    assert.match(await page.textContent('#signed-in-as'), /rui \(reviewer\)/);
    await page.fill('#sign-search', 'ACCOUNT-TEST');
    await page.locator(`#sign-results li[data-sign="${sign}"]`).getByRole('button', { name: 'Open' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent === 'Opened ACCOUNT-TEST');
    await page.fill('#review-comment', 'thumb as signed');
    await page.locator('#history li[data-revision="1"]').getByRole('button', { name: 'Approve' }).click();
    await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Reviewed revision 1'));
    assert.match(await page.textContent('#history li[data-revision="1"]'), /Approved by rui .*thumb as signed/);
    assert.deepEqual(page.errors, []);
    await page.close();
  });
});
