// Opens octoarm's pages in headless Chromium (puppeteer-core) as a person
// would, offline, and fails when one does not work there:
//   node check_pages.js CHROMIUM SCREENSHOT_DIR PAGE.html...
// A page fails on a console error, a page error, a failed request or any
// request that is not the page itself or a data: URL (a page fetches
// nothing); on an http(s) URL in its text; when a Vega embed drew no SVG or
// canvas. A page with a time slider must show another frame once the slider
// moves, and a sortable table must sort. Each page's screenshot is written
// to SCREENSHOT_DIR for a person to look at.
'use strict';
const fs = require('fs');
const path = require('path');
const puppeteer = require(path.join(process.env.OCTOARM_WEB, 'node_modules', 'puppeteer-core'));

async function checkPage(browser, file, screenshots) {
  const problems = [];
  const text = fs.readFileSync(file, 'utf8');
  const url = text.match(/https?:\/\/[^\s"'<>)]*/);
  if (url) problems.push(`names a URL: ${url[0]}`);

  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 900});
  const address = 'file://' + path.resolve(file);
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('requestfailed', (request) => problems.push(`failed request: ${request.url().slice(0, 80)}`));
  page.on('request', (request) => {
    const target = request.url();
    if (target !== address && !target.startsWith('data:')) problems.push(`fetches ${target.slice(0, 80)}`);
  });
  await page.goto(address, {waitUntil: 'load'});
  try {
    await page.waitForSelector('body[data-plots="drawn"]', {timeout: 60000});
  } catch (error) {
    problems.push('the plots were not drawn within 60 s');
  }
  const plots = await page.evaluate(() => Array.from(document.querySelectorAll('div.vl')).map((div) => {
    const svg = div.querySelector('svg');
    const canvas = div.querySelector('canvas');
    return (svg !== null && svg.querySelectorAll('path, rect, line, text').length > 0) ||
        (canvas !== null && canvas.width > 0 && canvas.height > 0);
  }));
  const empty = plots.filter((drawn) => !drawn).length;
  if (empty > 0) problems.push(`${empty} of ${plots.length} plots drew nothing`);

  if (await page.$('.scrub')) {
    const before = await page.$eval('.scrub', (scrub) => [scrub.dataset.frame, scrub.querySelector('img').src]);
    await page.$eval('.scrub input[type="range"]', (slider) => {
      slider.value = slider.max;
      slider.dispatchEvent(new Event('input'));
    });
    const after = await page.$eval('.scrub', (scrub) => [scrub.dataset.frame, scrub.querySelector('img').src]);
    if (before[0] === after[0] || before[1] === after[1]) {
      problems.push(`the slider did not change the frame (frame ${before[0]} -> ${after[0]})`);
    }
    // The screenshot shows the middle of the movement.
    await page.$eval('.scrub input[type="range"]', (slider) => {
      slider.value = String(Math.floor(slider.max / 2));
      slider.dispatchEvent(new Event('input'));
    });
  }
  if (await page.$('table.sortable')) {
    await page.click('table.sortable th:nth-child(2)');
    const order = await page.$eval('table.sortable th:nth-child(2)', (header) => header.dataset.order);
    if (order !== 'ascending') problems.push('a click on a column heading did not sort the table');
  }

  const name = path.basename(path.dirname(file)) + '_' + path.basename(file, '.html');
  const shot = path.join(screenshots, name + '.png');
  await page.screenshot({path: shot, fullPage: true});
  // The frames at full size, where the full page is too tall to read them.
  const instants = await page.$('.instants');
  if (instants) await instants.screenshot({path: path.join(screenshots, name + '_instants.png')});
  await page.close();
  return {file, plots: plots.length, bytes: text.length, shot, problems};
}

async function main() {
  const [chromium, screenshots, ...pages] = process.argv.slice(2);
  fs.mkdirSync(screenshots, {recursive: true});
  const args = ['--allow-file-access-from-files', '--disable-gpu'];
  if (process.getuid && process.getuid() === 0) args.push('--no-sandbox');  // root has no sandbox
  const browser = await puppeteer.launch({executablePath: chromium, headless: true, args});
  let failed = false;
  try {
    for (const file of pages) {
      const result = await checkPage(browser, file, screenshots);
      console.log(`${result.file}: ${result.bytes} bytes, ${result.plots} plots, screenshot ${result.shot}`);
      for (const problem of result.problems) {
        console.log(`  FAIL ${problem}`);
        failed = true;
      }
    }
  } finally {
    await browser.close();
  }
  process.exit(failed ? 1 : 0);
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
