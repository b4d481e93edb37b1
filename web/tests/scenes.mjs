// Photo-like test scenes made from a seed: a lit gradient ground, rotated
// boxes and triangles of many greys (or colours), anti-aliased, softened by
// a blur and grained by noise. The same pixels go to the browser (as
// RGBA) and to the native CLI (as a PGM or PPM file).
import fs from "node:fs";

function mulberry32(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function inside(poly, x, y) {
  let hit = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) hit = !hit;
  }
  return hit;
}

/// `{ width, height, channels, rgba, raw }`: `raw` has `channels` (1 or 3)
/// bytes a pixel, `rgba` the same pixels with alpha 255.
export function scene(width, height, seed, { colour = false, shapes = 40 } = {}) {
  const rand = mulberry32(seed);
  const channels = colour ? 3 : 1;
  const plane = new Float32Array(width * height * channels);
  const base = [60 + 80 * rand(), 60 + 80 * rand(), 60 + 80 * rand()];
  const [gx, gy] = [(rand() - 0.5) * 0.2, (rand() - 0.5) * 0.2];
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      for (let c = 0; c < channels; c++) {
        plane[(y * width + x) * channels + c] = base[c] + gx * x + gy * y;
      }
    }
  }
  const side = Math.min(width, height);
  for (let s = 0; s < shapes; s++) {
    const cx = rand() * width, cy = rand() * height;
    const r = side * (0.03 + 0.12 * rand());
    const turn = rand() * Math.PI;
    const corners = rand() < 0.5 ? 3 : 4;
    const poly = [];
    for (let k = 0; k < corners; k++) {
      const a = turn + (2 * Math.PI * k) / corners + (rand() - 0.5) * 0.6;
      const rr = r * (0.6 + 0.6 * rand());
      poly.push([cx + rr * Math.cos(a), cy + rr * Math.sin(a)]);
    }
    const tone = [20 + 215 * rand(), 20 + 215 * rand(), 20 + 215 * rand()];
    const xs = poly.map((p) => p[0]), ys = poly.map((p) => p[1]);
    const x0 = Math.max(0, Math.floor(Math.min(...xs))), x1 = Math.min(width - 1, Math.ceil(Math.max(...xs)));
    const y0 = Math.max(0, Math.floor(Math.min(...ys))), y1 = Math.min(height - 1, Math.ceil(Math.max(...ys)));
    for (let y = y0; y <= y1; y++) {
      for (let x = x0; x <= x1; x++) {
        let cover = 0;
        for (let sy = 0; sy < 4; sy++) {
          for (let sx = 0; sx < 4; sx++) cover += inside(poly, x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
        }
        if (cover === 0) continue;
        const w = cover / 16;
        for (let c = 0; c < channels; c++) {
          const i = (y * width + x) * channels + c;
          plane[i] = (1 - w) * plane[i] + w * tone[c];
        }
      }
    }
  }
  // A 3-tap blur along each axis, then grain.
  const blurred = new Float32Array(plane.length);
  for (const [dx, dy, from, to] of [[1, 0, plane, blurred], [0, 1, blurred, plane]]) {
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        for (let c = 0; c < channels; c++) {
          const at = (xx, yy) => from[(Math.min(height - 1, Math.max(0, yy)) * width + Math.min(width - 1, Math.max(0, xx))) * channels + c];
          to[(y * width + x) * channels + c] = 0.25 * at(x - dx, y - dy) + 0.5 * at(x, y) + 0.25 * at(x + dx, y + dy);
        }
      }
    }
  }
  const raw = new Uint8Array(plane.length);
  for (let i = 0; i < plane.length; i++) {
    const grain = (rand() + rand() + rand() - 1.5) * 3;
    raw[i] = Math.max(0, Math.min(255, Math.round(plane[i] + grain)));
  }
  const rgba = new Uint8Array(width * height * 4);
  for (let p = 0; p < width * height; p++) {
    for (let c = 0; c < 3; c++) rgba[4 * p + c] = raw[p * channels + (colour ? c : 0)];
    rgba[4 * p + 3] = 255;
  }
  return { width, height, channels, rgba, raw };
}

/// Writes a scene as PGM (grey) or PPM (colour), as the CLI reads it.
export function writeNetpbm(file, s) {
  const header = Buffer.from(`${s.channels === 1 ? "P5" : "P6"}\n${s.width} ${s.height}\n255\n`, "ascii");
  fs.writeFileSync(file, Buffer.concat([header, Buffer.from(s.raw)]));
}
