// Detect speed in headless Chromium: the package (WebGPU) against
// opencv.js's goodFeaturesToTrack and jsfeat's YAPE06 and FAST, on the same
// photo-like scenes, in one run and one page.
//
//   node web/bench/speed.mjs [--sizes 640x480,1280x720] [--scenes 3] [--repeats 15]
//
// Two timings for each: from grey bytes already in JavaScript (detect only:
// for the package that still includes handing the bytes to WebAssembly and
// uploading them to the GPU), and from an RGBA ImageData (the grey
// conversion included, as a page with a canvas or camera frame has it).
// Each figure is the median over the repeats after three warm-up runs.
import { serve, launch } from "../tests/browser.mjs";
import { scene } from "../tests/scenes.mjs";

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const sizes = arg("sizes", "640x480,1280x720").split(",").map((s) => s.split("x").map(Number));
const scenes = Number(arg("scenes", "3"));
const repeats = Number(arg("repeats", "15"));

const { server, url } = await serve();
const browser = await launch();
const page = await browser.newPage();
await page.goto(`${url}/tests/blank.html`);
await page.addScriptTag({ url: "/node_modules/@techstark/opencv-js/dist/opencv.js" });
await page.addScriptTag({ url: "/node_modules/jsfeat/build/jsfeat.js" });
const adapter = await page.evaluate(async () => {
  // opencv.js's module is a thenable that resolves to itself: wait for its
  // runtime without awaiting the module.
  await new Promise((ok) => {
    if (window.cv.Mat) ok();
    else window.cv.onRuntimeInitialized = ok;
  });
  const m = await import("/pkg/optcorner.js");
  await m.default();
  window.detector = await m.Detector.create({});
  const a = await navigator.gpu.requestAdapter();
  const i = a.info ?? {};
  return `${i.vendor || "?"} ${i.architecture || ""} ${i.description || ""}`.trim() +
    (a.isFallbackAdapter || i.isFallbackAdapter ? " (fallback adapter)" : "");
});

const rows = [];
for (const [width, height] of sizes) {
  const totals = {};
  for (let k = 0; k < scenes; k++) {
    const s = scene(width, height, 100 + k, { colour: true, shapes: Math.round((width * height) / 8000) });
    const result = await page.evaluate(async ([rgba, width, height, repeats]) => {
      const image = new ImageData(new Uint8ClampedArray(rgba), width, height);
      const grey = new Uint8Array(width * height);
      const d = image.data;
      for (let p = 0; p < grey.length; p++) {
        grey[p] = Math.round(0.2126 * d[4 * p] + 0.7152 * d[4 * p + 1] + 0.0722 * d[4 * p + 2]);
      }
      const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
      const time = async (f) => {
        let count = 0;
        for (let i = 0; i < 3; i++) count = await f();
        const ms = [];
        for (let i = 0; i < repeats; i++) {
          const t = performance.now();
          await f();
          ms.push(performance.now() - t);
        }
        return { ms: median(ms), count };
      };
      const greyMat = cv.matFromArray(height, width, cv.CV_8UC1, grey);
      const jsGrey = new jsfeat.matrix_t(width, height, jsfeat.U8_t | jsfeat.C1_t);
      const points = Array.from({ length: width * height }, () => new jsfeat.keypoint_t(0, 0, 0, 0));
      const gftt = (gray) => {
        const out = new cv.Mat();
        cv.goodFeaturesToTrack(gray, out, 1000, 0.01, 10);
        const n = out.rows;
        out.delete();
        return n;
      };
      const yape06 = () => {
        jsfeat.yape06.laplacian_threshold = 8;
        jsfeat.yape06.min_eigen_value_threshold = 8;
        return jsfeat.yape06.detect(jsGrey, points, 5);
      };
      const fast = () => {
        jsfeat.fast_corners.set_threshold(20);
        return jsfeat.fast_corners.detect(jsGrey, points, 5);
      };
      const out = {
        optcorner: {
          grey: await time(async () => (await detector.detect({ width, height, data: grey })).length),
          rgba: await time(async () => (await detector.detect(image)).length),
        },
        "opencv.js goodFeaturesToTrack": {
          grey: await time(() => gftt(greyMat)),
          rgba: await time(() => {
            const src = cv.matFromImageData(image);
            const gray = new cv.Mat();
            cv.cvtColor(src, gray, cv.COLOR_RGBA2GRAY);
            const n = gftt(gray);
            src.delete();
            gray.delete();
            return n;
          }),
        },
        "jsfeat yape06": {
          grey: await time(yape06),
          rgba: await time(() => {
            jsfeat.imgproc.grayscale(image.data, width, height, jsGrey);
            return yape06();
          }),
        },
        "jsfeat FAST": {
          grey: await time(fast),
          rgba: await time(() => {
            jsfeat.imgproc.grayscale(image.data, width, height, jsGrey);
            return fast();
          }),
        },
      };
      greyMat.delete();
      return out;
    }, [Array.from(s.rgba), width, height, repeats]);
    for (const [name, r] of Object.entries(result)) {
      totals[name] ??= { grey: [], rgba: [], count: [] };
      totals[name].grey.push(r.grey.ms);
      totals[name].rgba.push(r.rgba.ms);
      totals[name].count.push(r.grey.count);
    }
  }
  const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
  const ours = totals.optcorner;
  for (const [name, t] of Object.entries(totals)) {
    rows.push(`| ${width}×${height} | ${name} | ${mean(t.count).toFixed(0)} | ${mean(t.grey).toFixed(1)} | ` +
      `${mean(t.rgba).toFixed(1)} | ${name === "optcorner" ? "1" : (mean(ours.grey) / mean(t.grey)).toFixed(1)}× | ` +
      `${name === "optcorner" ? "1" : (mean(ours.rgba) / mean(t.rgba)).toFixed(1)}× |`);
  }
}

const version = browser.version();
console.log(`Chromium ${version}, headless; WebGPU adapter: ${adapter}; ${scenes} scenes a size, ` +
  `median of ${repeats} after 3 warm-ups, mean over scenes (ms).\n`);
console.log("| size | detector | corners | from grey bytes | from ImageData | optcorner ÷ it, grey | optcorner ÷ it, ImageData |");
console.log("|---|---|---:|---:|---:|---:|---:|");
for (const r of rows) console.log(r);
await browser.close();
server.close();
