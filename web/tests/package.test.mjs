// The browser package and the page in headless Chromium (WebGPU through its
// SwiftShader adapter), against the native CLI on the same pixels.
// Run by `npm test` in web/ after web/build.sh; test.sh runs both.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { serve, launch, chromiumPath, WEB, ROOT } from "./browser.mjs";
import { scene, writeNetpbm } from "./scenes.mjs";

const CI = process.env.CI === "true";
const CLI = process.env.OPTCORNER_CLI ?? path.join(ROOT, "target/debug/optcorner");
const SAMPLE = path.join(ROOT, "examples/data/blocks.png");
// Off CI, a machine without Chromium skips these; in CI it is a failure.
const missing = !chromiumPath() ? "no Chromium (apt-get install chromium)" : null;
const skip = missing && !CI ? missing : false;

// name -> scene(width, height, seed, options)
const SCENES = {
  odd: [333, 257, 1, {}],
  colour: [640, 480, 2, { colour: true }],
  wide: [1280, 720, 3, { shapes: 90 }],
};

let server, url, browser, page, dir;

before(async () => {
  if (skip) return;
  assert.ok(!missing, `${missing}: CI needs it`);
  assert.ok(fs.existsSync(path.join(WEB, "pkg/optcorner.js")), "web/pkg is not built: run web/build.sh");
  assert.ok(fs.existsSync(CLI), `no CLI at ${CLI}: cargo build --bin optcorner (or set OPTCORNER_CLI)`);
  dir = fs.mkdtempSync(path.join(os.tmpdir(), "optcorner-web-"));
  for (const [name, s] of Object.entries(SCENES)) {
    const made = scene(...s);
    writeNetpbm(path.join(dir, `${name}.${made.channels === 1 ? "pgm" : "ppm"}`), made);
    fs.writeFileSync(path.join(dir, `${name}.rgba`), made.rgba);
  }
  ({ server, url } = await serve({ "/gen/": dir }));
  browser = await launch();
  page = await browser.newPage();
  await page.goto(`${url}/tests/blank.html`);
  await page.evaluate(PAGE_HELPERS);
});

after(async () => {
  await browser?.close();
  server?.close();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

function sceneFile(name) {
  return path.join(dir, `${name}.${SCENES[name][3].colour ? "ppm" : "pgm"}`);
}

// In the page: the package, and images as ImageData (a PNG decoded by the
// browser, without colour management, or a scene's RGBA bytes).
const PAGE_HELPERS = `(async () => {
  const m = await import("/pkg/optcorner.js");
  await m.default();
  window.optcorner = m;
  window.detectors = {};
  window.imageData = async (name) => {
    if (name.endsWith(".png")) {
      const blob = await (await fetch(name)).blob();
      const bitmap = await createImageBitmap(blob, { colorSpaceConversion: "none", premultiplyAlpha: "none" });
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext("2d");
      ctx.drawImage(bitmap, 0, 0);
      return ctx.getImageData(0, 0, bitmap.width, bitmap.height);
    }
    const [w, h] = name.split(":").slice(1).map(Number);
    const bytes = new Uint8ClampedArray(await (await fetch(name.split(":")[0])).arrayBuffer());
    return new ImageData(bytes, w, h);
  };
  window.detectIn = async (knobs, name, mask) => {
    const key = JSON.stringify(knobs);
    window.detectors[key] ??= await m.Detector.create(knobs);
    return window.detectors[key].detect(await imageData(name), mask);
  };
})()`;

function browserName(name) {
  const [w, h] = SCENES[name];
  return `/gen/${name}.rgba:${w}:${h}`;
}

function cliCorners(file, flags = []) {
  const out = execFileSync(CLI, ["detect", file, "--format", "jsonl", "-q", ...flags], { encoding: "utf8" });
  return JSON.parse(out.split("\n")[0]).corners;
}

/// The same list: equal counts, and each corner matched by one of the same
/// type within 0.01 px.
function assertSameCorners(got, want, what) {
  assert.equal(got.length, want.length, `${what}: ${got.length} corners in the browser, ${want.length} native`);
  const unused = new Set(want.keys());
  for (const c of got) {
    const match = [...unused].find((i) =>
      Math.abs(want[i].x - c.x) <= 0.01 && Math.abs(want[i].y - c.y) <= 0.01 && want[i].type === c.type);
    assert.ok(match !== undefined, `${what}: no native corner of type ${c.type} within 0.01 px of (${c.x}, ${c.y})`);
    unused.delete(match);
  }
}

async function rejection(expression) {
  return page.evaluate(`(async () => { try { await (${expression}); return null; } catch (e) {
    return (e instanceof Error ? "Error: " : "not an Error: ") + e.message; } })()`);
}

test("the package lists the CLI's corners on the bundled sample", { skip }, async () => {
  const got = await page.evaluate(`detectIn({}, "/examples/data/blocks.png")`);
  assert.ok(got.length > 0);
  assertSameCorners(got, cliCorners(SAMPLE), "blocks.png");
  const fields = Object.keys(got[0]);
  assert.deepEqual(fields, ["x", "y", "response", "type", "type_name", "opening_angle", "bisector"]);
});

for (const name of Object.keys(SCENES)) {
  test(`the package lists the CLI's corners on the ${name} scene`, { skip }, async () => {
    const got = await page.evaluate(`detectIn({}, ${JSON.stringify(browserName(name))})`);
    assert.ok(got.length > 20, `${got.length} corners`);
    assertSameCorners(got, cliCorners(sceneFile(name)), name);
  });
}

test("knobs, tiles and a mask give the CLI's corners", { skip }, async () => {
  const odd = browserName("odd");
  const spaced = await page.evaluate(`detectIn({ max_corners: 40, min_distance: 9 }, ${JSON.stringify(odd)})`);
  assert.equal(spaced.length, 40);
  assertSameCorners(spaced, cliCorners(sceneFile("odd"), ["--max-corners", "40", "--min-distance", "9"]), "max_corners");
  const tiled = await page.evaluate(`detectIn({ tile_size: 64 }, ${JSON.stringify(odd)})`);
  assertSameCorners(tiled, cliCorners(sceneFile("odd"), ["--tile-size", "64"]), "tile_size 64");
  const [w, h] = SCENES.colour;
  const maskFile = path.join(dir, "mask.pgm");
  const mask = new Uint8Array(w * h);
  for (let y = 100; y < 380; y++) mask.fill(255, y * w + 150, y * w + 500);
  writeNetpbm(maskFile, { width: w, height: h, channels: 1, raw: mask });
  const masked = await page.evaluate(
    ([name, data]) => detectIn({}, name, { width: 640, height: 480, data: new Uint8Array(data) }),
    [browserName("colour"), [...mask]]);
  assert.ok(masked.every((c) => c.x >= 150 && c.x < 500 && c.y >= 100 && c.y < 380));
  assertSameCorners(masked, cliCorners(sceneFile("colour"), ["--mask", maskFile]), "mask");
});

test("the reference backend runs in WebAssembly and matches the CLI's", { skip }, async () => {
  const got = await page.evaluate(`detectIn({ backend: "reference" }, "/examples/data/blocks.png")`);
  assertSameCorners(got, cliCorners(SAMPLE, ["--backend", "reference"]), "reference");
});

test("bad knobs reject with an Error naming the knob", { skip }, async () => {
  const cases = [
    ["optcorner.Detector.create({ bogus: 1 })", /bogus.*no such knob/],
    ["optcorner.Detector.create({ max_corners: 0 })", /max_corners/],
    ["optcorner.Detector.create({ max_corners: 'many' })", /max_corners/],
    ["optcorner.Detector.create({ nms_radius: -1 })", /nms_radius/],
    ["optcorner.Detector.create({ backend: 'cuda' })", /backend: must be "gpu" or "reference", got "cuda"/],
    ["optcorner.Detector.create(42)", /takes an object of knobs/],
  ];
  for (const [call, message] of cases) {
    const got = await rejection(call);
    assert.ok(got?.startsWith("Error: "), `${call}: ${got}`);
    assert.match(got, message, call);
  }
});

test("bad images reject with an Error saying what is wrong", { skip }, async () => {
  await page.evaluate(`window.detectors.plain = detectors["{}"]`);
  const cases = [
    ["detectors.plain.detect(null)", /image must be an ImageData or \{ width, height, data \}.*got null/],
    ["detectors.plain.detect('photo.png')", /got the string "photo.png"/],
    ["detectors.plain.detect({ width: 4, height: 4, data: new Uint8Array(10) })", /image.data has 10 bytes, but a 4×4 grey image needs 16/],
    ["detectors.plain.detect({ width: 4, height: 4, data: new Uint8Array(64) })", /that is RGBA/],
    ["detectors.plain.detect({ width: 2.5, height: 4, data: new Uint8Array(10) })", /image.width must be a whole number/],
    ["detectors.plain.detect({ width: 0, height: 0, data: new Uint8Array(0) })", /image has no pixels \(0×0\)/],
    ["detectors.plain.detect(new ImageData(8, 8), { width: 4, height: 4, data: new Uint8Array(16) })", /region of interest is 4×4 but the image is 8×8/],
  ];
  for (const [call, message] of cases) {
    const got = await rejection(call);
    assert.ok(got?.startsWith("Error: "), `${call}: ${got}`);
    assert.match(got, message, call);
  }
  const overlapping = await page.evaluate(`(async () => {
    const image = await imageData("/examples/data/blocks.png");
    const first = detectors.plain.detect(image);
    const second = detectors.plain.detect(image).then(() => "ran", (e) => e.message);
    return [(await first).length, await second];
  })()`);
  assert.ok(overlapping[0] > 0);
  assert.match(overlapping[1], /still detecting: await each detect\(\) before the next/);
});

test("without WebGPU the package rejects and the page says what to enable", { skip }, async () => {
  const context = await browser.newContext();
  await context.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, "gpu", { get: () => undefined });
  });
  const bare = await context.newPage();
  await bare.goto(`${url}/index.html`);
  await bare.waitForSelector("body[data-ready]");
  assert.equal(await bare.getAttribute("body", "data-ready"), "no-webgpu");
  const message = await bare.textContent("#message");
  assert.match(message, /no WebGPU here.*--enable-unsafe-webgpu/);
  assert.ok(await bare.isVisible("#message"));
  const got = await bare.evaluate(`(async () => {
    const m = await import("/pkg/optcorner.js"); await m.default();
    try { await m.Detector.create({}); return null; } catch (e) { return e.message; }
  })()`);
  assert.match(got, /^WebGPU is not available here \(navigator.gpu is missing\)/);
  await context.close();
});

test("the page draws the corners of an opened image, with no console errors", { skip }, async () => {
  const context = await browser.newContext({ viewport: { width: 1000, height: 700 } });
  const shown = await context.newPage();
  const errors = [];
  shown.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  shown.on("pageerror", (e) => errors.push(e.message));
  await shown.goto(`${url}/index.html`);
  await shown.waitForSelector("body[data-ready]");
  assert.equal(await shown.getAttribute("body", "data-ready"), "yes", await shown.textContent("#message"));
  assert.ok((await shown.$$("#knobs input, #knobs select")).length >= 20, "a control per knob");
  await shown.setInputFiles("#file", SAMPLE);
  await shown.waitForSelector("body[data-corners]");
  const count = Number(await shown.getAttribute("body", "data-corners"));
  assert.equal(count, cliCorners(SAMPLE).length);
  assert.match(await shown.textContent("#status"), new RegExp(`^${count} corners, [0-9.]+ ms`));
  const screenshot = await shown.locator("#view").screenshot();
  fs.writeFileSync(path.join(dir, "page.png"), screenshot);
  // The screenshot, decoded by the browser: pixels of the four mark
  // colours, which the grey photo does not hold.
  const marks = await shown.evaluate(async (bytes) => {
    const bitmap = await createImageBitmap(new Blob([new Uint8Array(bytes)], { type: "image/png" }));
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = canvas.getContext("2d");
    ctx.drawImage(bitmap, 0, 0);
    const d = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
    let coloured = 0;
    for (let i = 0; i < d.length; i += 4) {
      const spread = Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]);
      if (spread > 150) coloured++;
    }
    return coloured;
  }, [...screenshot]);
  assert.ok(marks > 20 * count, `${marks} coloured pixels for ${count} corners`);
  assert.deepEqual(errors, []);
  await context.close();
});

test("npm pack gives a tarball that a fresh folder installs and a page imports", { skip }, async () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), "optcorner-pack-"));
  try {
    const tarball = execFileSync("npm", ["pack", "--silent", "--pack-destination", work], { cwd: WEB, encoding: "utf8" })
      .trim().split("\n").pop();
    const app = path.join(work, "app");
    fs.mkdirSync(app);
    fs.writeFileSync(path.join(app, "package.json"), JSON.stringify({ name: "app", private: true }));
    execFileSync("npm", ["install", "--silent", "--no-audit", "--no-fund", "--offline", path.join(work, tarball)], { cwd: app });
    const installed = path.join(app, "node_modules/optcorner");
    const files = fs.readdirSync(installed).sort();
    assert.deepEqual(files, ["package.json", "pkg"].concat(files.filter((f) => /^(README|LICENSE)/i.test(f))).sort());
    for (const f of ["optcorner.js", "optcorner_bg.wasm", "optcorner.d.ts"]) {
      assert.ok(fs.existsSync(path.join(installed, "pkg", f)), `the tarball has pkg/${f}`);
    }
    const types = fs.readFileSync(path.join(installed, "pkg/optcorner.d.ts"), "utf8");
    assert.match(types, /static create\(options: Options\): Promise<Detector>;/);
    assert.match(types, /detect\(image: ImageData \| GreyImage, mask\?: ImageData \| GreyImage\): Promise<Corner\[\]>;/);
    // A page that imports the package by its name, through an import map.
    fs.writeFileSync(path.join(app, "index.html"), `<!doctype html><html><head><link rel="icon" href="data:,">
<script type="importmap">{ "imports": { "optcorner": "/node_modules/optcorner/pkg/optcorner.js" } }</script>
<script type="module">
  import init, { Detector } from "optcorner";
  await init();
  const det = await Detector.create({});
  const bitmap = await createImageBitmap(await (await fetch("/examples/data/blocks.png")).blob(),
    { colorSpaceConversion: "none", premultiplyAlpha: "none" });
  const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
  const ctx = canvas.getContext("2d");
  ctx.drawImage(bitmap, 0, 0);
  window.corners = await det.detect(ctx.getImageData(0, 0, bitmap.width, bitmap.height));
  document.body.dataset.done = "yes";
</script></head><body></body></html>`);
    const site = await serve({ "/node_modules/": path.join(app, "node_modules"), "/app/": app });
    try {
      const context = await browser.newContext();
      const p = await context.newPage();
      const errors = [];
      p.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
      p.on("pageerror", (e) => errors.push(e.message));
      await p.goto(`${site.url}/app/index.html`);
      await p.waitForSelector("body[data-done]", { state: "attached", timeout: 60000 }).catch(() => {
        throw new Error(`the installed package's page did not finish: ${errors.join("; ")}`);
      });
      assertSameCorners(await p.evaluate("window.corners"), cliCorners(SAMPLE), "installed package");
      await context.close();
    } finally {
      site.server.close();
    }
  } finally {
    fs.rmSync(work, { recursive: true, force: true });
  }
});
