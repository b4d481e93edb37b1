"""Four estimators of an image's Gaussian noise σ, on scikit-image's photos
with known noise added: which one reads noise and not texture?

  python bench/noise_estimators.py          (needs numpy, scipy, scikit-image)

Each estimator's σ is in grey levels (of 8-bit pixels). `gradient` is
optcorner's old rule (median |g| / sqrt(2 ln 2) over Canny's Gaussian σ 1 and
Sobel / 8, divided by the kernels' L2 norm to read pixel σ); the others read
the pixels: Immerkær's 3×3 Laplacian difference by its mean (1996) and by
its median, and the finest Haar diagonal band's MAD (Donoho). Noise is added
in float and rounded to 8 bits, as a camera would. Pixels in a 1-pixel frame
are not counted.
"""
import numpy as np
from scipy import ndimage
import skimage.color
import skimage.data

N = np.array([[1, -2, 1], [-2, 4, -2], [1, -2, 1]], float)


def gaussian_kernel(sigma=1.0):
    r = int(np.ceil(3 * sigma))
    k = np.exp(-np.arange(-r, r + 1) ** 2 / (2 * sigma * sigma))
    return k / k.sum()


G = gaussian_kernel()
S = np.convolve(G, [0.25, 0.5, 0.25])
D = np.convolve(G, [0.5, 0.0, -0.5])
GAIN = np.linalg.norm(S) * np.linalg.norm(D)


def gradient_rule(img):
    s = ndimage.convolve1d(ndimage.convolve1d(img, G, axis=1, mode="nearest"), G, axis=0, mode="nearest")
    gx = ndimage.correlate(s, np.outer([1, 2, 1], [-1, 0, 1]) / 8.0, mode="nearest")
    gy = ndimage.correlate(s, np.outer([-1, 0, 1], [1, 2, 1]) / 8.0, mode="nearest")
    mag = np.hypot(gx, gy)[1:-1, 1:-1]
    return np.median(mag) / np.sqrt(2 * np.log(2)) / GAIN


def laplacian(img):
    return ndimage.correlate(img, N, mode="nearest")[1:-1, 1:-1]


def immerkaer_mean(img):
    return np.sqrt(np.pi / 2) / 6 * np.abs(laplacian(img)).mean()


def immerkaer_median(img):
    return np.median(np.abs(laplacian(img))) / (6 * 0.6744897602)


def haar_mad(img):
    h, w = (img.shape[0] // 2) * 2, (img.shape[1] // 2) * 2
    a = img[:h, :w]
    hh = (a[0::2, 0::2] - a[0::2, 1::2] - a[1::2, 0::2] + a[1::2, 1::2]) / 2
    return np.median(np.abs(hh)) / 0.6744897602


ESTIMATORS = [("gradient (old)", gradient_rule), ("Immerkær mean", immerkaer_mean),
              ("Immerkær median", immerkaer_median), ("Haar HH MAD", haar_mad)]


def photos():
    for name in ["camera", "astronaut", "chelsea", "coffee", "grass", "gravel", "brick"]:
        im = getattr(skimage.data, name)()
        if im.ndim == 3:
            im = (skimage.color.rgb2gray(im) * 255).round()
        yield name, im.astype(float)
    yield "flat grey 128", np.full((512, 512), 128.0)


def main():
    rng = np.random.default_rng(1)
    print("| image | σ added | " + " | ".join(n for n, _ in ESTIMATORS) + " |")
    print("|---|---:|" + "---:|" * len(ESTIMATORS))
    for name, im in photos():
        for sigma in [0, 2, 4, 8, 16, 32]:
            if name.startswith("flat") and sigma == 0:
                continue
            noisy = np.clip(np.round(im + sigma * rng.standard_normal(im.shape)), 0, 255)
            row = [f"{f(noisy):.2f}" for _, f in ESTIMATORS]
            print(f"| {name} | {sigma} | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
