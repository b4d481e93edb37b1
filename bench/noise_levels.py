"""The detector's own noise level against known noise, and what it does to
the corner count: scikit-image's photos with Gaussian noise added, its
textures, and flat grey with noise, through `optcorner detect` (JSON lines).

  python bench/noise_levels.py OPTCORNER [OLD_OPTCORNER]

needs numpy, scipy and scikit-image. The noise level the JSON gives
(`canny_thresholds_used.noise_level`, in the gradient's units) is divided by
the kernels' L2 norm to read as pixel σ; an old binary (median |g| / 1.1774)
is read the same way. Corner counts with defaults and with --max-corners 300.
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import skimage.color
import skimage.data
import skimage.io

sys.path.insert(0, str(Path(__file__).parent))
from noise_estimators import GAIN  # noqa: E402


def images():
    rng = np.random.default_rng(7)
    for name in ["camera", "astronaut", "chelsea", "coffee"]:
        im = getattr(skimage.data, name)()
        if im.ndim == 3:
            im = (skimage.color.rgb2gray(im) * 255).round()
        for sigma in [0, 2, 4, 8, 16, 32]:
            yield f"{name}_s{sigma:02d}", name, sigma, im.astype(float) + sigma * rng.standard_normal(im.shape)
    for name in ["grass", "gravel", "brick"]:
        im = getattr(skimage.data, name)().astype(float)
        for sigma in [0, 8]:
            yield f"{name}_s{sigma:02d}", name, sigma, im + sigma * rng.standard_normal(im.shape)
    for sigma in [2, 8, 32]:
        yield f"flat_s{sigma:02d}", "flat grey 128", sigma, 128 + sigma * rng.standard_normal((512, 512))


def run(binary, folder, extra):
    out = subprocess.run([binary, "detect", str(folder), "--format", "jsonl", *extra],
                         check=True, capture_output=True, text=True).stdout
    records = {}
    for line in out.splitlines():
        r = json.loads(line)
        records[Path(r["image"]).stem] = r
    return records


def main():
    binaries = sys.argv[1:]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        rows = []
        for stem, name, sigma, im in images():
            skimage.io.imsave(folder / f"{stem}.png", np.clip(np.round(im), 0, 255).astype(np.uint8),
                              check_contrast=False)
            rows.append((stem, name, sigma))
        results = [(run(b, folder, []), run(b, folder, ["--max-corners", "300"])) for b in binaries]
    head = "| image | σ added |"
    for i, _ in enumerate(binaries):
        tag = "new" if i == 0 else "old"
        head += f" σ read ({tag}) | corners ({tag}) | max_corners=300 ({tag}) |"
    print(head)
    print("|---|---:|" + "---:|---:|---:|" * len(binaries))
    for stem, name, sigma in rows:
        line = f"| {name} | {sigma} |"
        for default, capped in results:
            noise = default[stem]["parameters"]["canny_thresholds_used"]["noise_level"] / GAIN
            line += f" {noise:.2f} | {len(default[stem]['corners'])} | {len(capped[stem]['corners'])} |"
        print(line)


if __name__ == "__main__":
    main()
