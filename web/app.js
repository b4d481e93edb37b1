// The page: an image (file picker, drag and drop) or the camera, its
// corners drawn over it, and the knobs as controls made from the knob table.
import init, { Detector } from "./pkg/optcorner.js";

const $ = (id) => document.getElementById(id);
const view = $("view");
const ctx = view.getContext("2d", { willReadFrequently: true });

// The CLI overlay's legend: colour by the quadrant the bright side starts
// in (types 1, 5, 9 in I; 2, 6, 10 in II; ...), shape by how many quadrants
// it holds (1: square, 2: diamond, 3: ring).
const QUADRANT_COLOURS = ["rgb(255,40,40)", "rgb(255,220,0)", "rgb(0,220,255)", "rgb(255,60,255)"];
const SHAPES = ["square", "diamond", "ring"];
const MARKER = 5;
const RAY = 14;

let detector = null;
let knobs = [];
let source = null; // the last image drawn, or the camera's video
let stream = null;
let rebuild = null;

function showMessage(text) {
  const box = $("message");
  box.textContent = text;
  box.classList.add("shown");
  $("status").textContent = "";
}

function legend() {
  $("legend").innerHTML = QUADRANT_COLOURS.map((c, i) =>
    `<span style="color:${c}">■</span>types ${i + 1}, ${i + 5}, ${i + 9}`).join("<br>") +
    "<br>□ one quadrant, ◇ two, ○ three";
}

function controls() {
  const form = $("knobs");
  for (const k of knobs) {
    const label = document.createElement("label");
    label.title = k.doc;
    label.textContent = k.name + (k.unit ? ` (${k.unit})` : "");
    let input;
    if (k.kind === "bool") {
      input = document.createElement("input");
      input.type = "checkbox";
      input.checked = k.default === true;
    } else if (k.kind === "choice") {
      input = document.createElement("select");
      for (const c of k.choices) input.add(new Option(c, c, false, c === k.default));
    } else {
      input = document.createElement("input");
      input.type = "text";
      input.placeholder = k.unset ?? "";
      input.value = k.default === null ? "" : String(k.default);
    }
    input.name = k.name;
    input.addEventListener("change", () => { rebuild = buildDetector(); });
    label.appendChild(input);
    form.appendChild(label);
  }
}

/// The knobs the controls hold, as Detector.create takes them.
function chosenKnobs() {
  const chosen = {};
  for (const k of knobs) {
    const input = $("knobs").elements[k.name];
    if (k.kind === "bool") chosen[k.name] = input.checked;
    else if (k.kind === "choice") chosen[k.name] = input.value;
    else if (input.value.trim() === "") chosen[k.name] = null;
    else if (k.kind === "whole" || k.kind === "number") {
      const n = Number(input.value);
      chosen[k.name] = Number.isNaN(n) ? input.value : n;
    }
  }
  return chosen;
}

async function buildDetector() {
  try {
    const next = await Detector.create(chosenKnobs());
    detector = next;
    $("message").classList.remove("shown");
    if (source && !stream) await detectAndDraw(source);
  } catch (e) {
    showMessage(e.message);
  }
}

function drawCorner(c) {
  const colour = QUADRANT_COLOURS[(c.type - 1) % 4];
  const shape = SHAPES[Math.floor((c.type - 1) / 4)];
  const x = c.x + 0.5, y = c.y + 0.5;
  const path = new Path2D();
  if (shape === "square") path.rect(x - MARKER, y - MARKER, 2 * MARKER, 2 * MARKER);
  else if (shape === "diamond") {
    const r = MARKER + 1;
    path.moveTo(x, y - r); path.lineTo(x + r, y); path.lineTo(x, y + r); path.lineTo(x - r, y); path.closePath();
  } else path.arc(x, y, MARKER, 0, 2 * Math.PI);
  if (c.opening_angle !== null && c.bisector !== null) {
    // Degrees counter-clockwise from +x with y up: the canvas's y is down.
    for (const side of [-1, 1]) {
      const a = (c.bisector + side * c.opening_angle / 2) * Math.PI / 180;
      path.moveTo(x, y);
      path.lineTo(x + RAY * Math.cos(a), y - RAY * Math.sin(a));
    }
  }
  for (const [style, width] of [["white", 5], ["black", 3], [colour, 1.5]]) {
    ctx.strokeStyle = style;
    ctx.lineWidth = width;
    ctx.stroke(path);
  }
}

async function detectAndDraw(image) {
  if (!detector) return;
  const width = image.videoWidth || image.naturalWidth || image.width;
  const height = image.videoHeight || image.naturalHeight || image.height;
  if (view.width !== width || view.height !== height) {
    view.width = width;
    view.height = height;
  }
  ctx.drawImage(image, 0, 0);
  const pixels = ctx.getImageData(0, 0, width, height);
  const started = performance.now();
  let corners;
  try {
    corners = await detector.detect(pixels);
  } catch (e) {
    showMessage(e.message);
    return;
  }
  const ms = performance.now() - started;
  for (const c of corners) drawCorner(c);
  $("status").textContent = `${corners.length} corners, ${ms.toFixed(1)} ms (${width}×${height}, ${detector.adapter})`;
  document.body.dataset.corners = String(corners.length);
}

async function openFile(file) {
  if (!file) return;
  stopCamera();
  const bitmap = await createImageBitmap(file, { colorSpaceConversion: "none", premultiplyAlpha: "none" });
  source = bitmap;
  await rebuild;
  await detectAndDraw(bitmap);
}

async function startCamera() {
  try {
    stream = await navigator.mediaDevices.getUserMedia({ video: true });
  } catch (e) {
    showMessage(`The camera could not be opened: ${e.message}`);
    return;
  }
  const video = document.createElement("video");
  video.srcObject = stream;
  video.muted = true;
  await video.play();
  source = video;
  $("camera").disabled = true;
  $("stop").disabled = false;
  const frame = async () => {
    if (!stream) return;
    await detectAndDraw(video);
    requestAnimationFrame(frame);
  };
  frame();
}

function stopCamera() {
  if (stream) for (const t of stream.getTracks()) t.stop();
  stream = null;
  $("camera").disabled = false;
  $("stop").disabled = true;
}

async function main() {
  legend();
  await init();
  knobs = Detector.knobs();
  controls();
  const drop = $("drop");
  $("file").addEventListener("change", (e) => openFile(e.target.files[0]));
  drop.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
  drop.addEventListener("dragleave", () => drop.classList.remove("over"));
  drop.addEventListener("drop", (e) => {
    e.preventDefault();
    drop.classList.remove("over");
    openFile(e.dataTransfer.files[0]);
  });
  $("camera").addEventListener("click", startCamera);
  $("stop").addEventListener("click", stopCamera);
  if (!navigator.gpu) {
    showMessage("This browser offers no WebGPU here (navigator.gpu is missing). Use Chrome or Edge 113+, " +
      "Safari 26+ or Firefox 141+ (Windows), on a page served over https or from localhost; Chromium on " +
      "Linux needs --enable-unsafe-webgpu (and chrome://flags/#enable-vulkan).");
    document.body.dataset.ready = "no-webgpu";
    return;
  }
  rebuild = buildDetector();
  await rebuild;
  $("status").textContent = detector ? `Ready on ${detector.adapter}: open an image or the camera.` : "";
  document.body.dataset.ready = detector ? "yes" : "error";
}

main().catch((e) => showMessage(`optcorner failed to start: ${e.message}`));
