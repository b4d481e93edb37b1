// What the browser tests and the browser benchmark share: a static server
// on 127.0.0.1 (WebGPU needs a secure context, which localhost is) and
// headless Chromium, Debian's, driven by playwright-core.
import http from "node:http";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

export const WEB = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
export const ROOT = path.resolve(WEB, "..");

const TYPES = {
  ".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript",
  ".wasm": "application/wasm", ".json": "application/json", ".png": "image/png",
  ".jpg": "image/jpeg", ".pgm": "image/x-portable-graymap", ".ppm": "image/x-portable-pixmap",
};

/// Serves `web/` at `/`, the repository's `examples/` at `/examples/`, and
/// each of `extra` (URL prefix -> folder).
export async function serve(extra = {}) {
  const mounts = [["/examples/", path.join(ROOT, "examples")], ...Object.entries(extra), ["/", WEB]];
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, "http://x").pathname);
    const [prefix, dir] = mounts.find(([p]) => url.startsWith(p));
    const file = path.join(dir, url.slice(prefix.length) || "index.html");
    if (!file.startsWith(dir) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404).end("not found");
      return;
    }
    res.writeHead(200, {
      "content-type": TYPES[path.extname(file)] ?? "application/octet-stream",
      "cache-control": "no-store",
    });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
  return { server, url: `http://127.0.0.1:${server.address().port}` };
}

/// Debian's Chromium (`CHROMIUM` overrides the path), or null when absent.
export function chromiumPath() {
  const p = process.env.CHROMIUM ?? "/usr/bin/chromium";
  return fs.existsSync(p) ? p : null;
}

export async function launch() {
  return chromium.launch({
    executablePath: chromiumPath(),
    headless: true,
    args: [
      "--enable-unsafe-webgpu",
      "--no-sandbox",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--disable-quic",
    ],
  });
}
