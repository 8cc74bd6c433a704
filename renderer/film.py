"""The film: per-pixel mean and the variance of that mean (needed by every statistical image test).

Samples arrive as (pixel index, value) batches. With a box filter of radius half a pixel every
sample belongs to exactly one pixel, so the pixel value is the plain average of its samples and,
for independent samples, its uncertainty is the sample variance divided by the sample count.

Correlated samples (a stratified or low-discrepancy sampler) make that formula wrong: the samples
of a pixel are not independent. Such a sampler renders K independent randomisations of its
pattern per pixel (`replicates` = K, each sample tagged with its randomisation); the K means of a
pixel are then independent and identically distributed, and the variance of the pixel mean is
estimated from their spread: Σ_r (m_r − m̄)² / (K (K − 1)) (randomised quasi-Monte Carlo).

A particle tracer's light paths are samples of every pixel at once (`add_splats`): each path
counts once in every pixel, adding what it splatted there (0 for most). Its pixels are
correlated (one path reaches several), so the film also keeps Σ over paths of the square of
each path's image sum (`image_sum_sq`), from which the variance of the image sum follows
(`image_sum_variance`) — what the image test's bias part needs for such an image.
"""
from __future__ import annotations

import warnings

import numpy as np


class Film:
    """Running sums for `channels` values per pixel of a width × height image (float64 sums)."""

    def __init__(self, width: int, height: int, channels: int = 3, replicates: int = 1):
        self.width, self.height, self.channels = width, height, channels
        n = width * height
        self.sum = np.zeros((channels, n))
        self.sum_sq = np.zeros((channels, n))
        self.count = np.zeros(n)
        self.non_finite = 0
        #: (channels,) Σ over light paths of (their image sum)², for splatted films (else None)
        self.image_sum_sq = None
        self.replicates = int(replicates)
        if self.replicates > 1:
            # per randomisation: sums and counts, (K, channels, n) and (K, n)
            self.rep_sum = np.zeros((self.replicates, channels, n))
            self.rep_count = np.zeros((self.replicates, n))

    def add(self, pixels: np.ndarray, values: np.ndarray, replicate: np.ndarray | None = None) -> None:
        """Accumulate samples: pixels (n,) flat indices, values (channels, n), replicate (n,)
        the randomisation of each sample (needed when the film has replicates > 1).

        A run of consecutive distinct pixels is added in place; anything else goes through
        np.bincount (never np.add.at, which is slow).
        """
        values = self._finite(values)
        if self.replicates > 1:
            if replicate is None:
                raise ValueError("this film keeps randomisations apart: pass each sample's replicate")
            self._add_replicates(pixels, values, np.asarray(replicate))
        n = self.width * self.height
        if pixels.size and pixels.size <= n and pixels[-1] - pixels[0] == pixels.size - 1 \
                and pixels[0] >= 0 and pixels[-1] < n:
            # a run of consecutive pixels, one sample each (the engine's usual chunk): add in
            # place; numpy widens the float32 values to the float64 sums as it adds
            run = slice(int(pixels[0]), int(pixels[-1]) + 1)
            self.count[run] += 1
            self.sum[:, run] += values
            self.sum_sq[:, run] += np.square(values, dtype=np.float64)
            return
        v64 = values.astype(np.float64)
        self.count += np.bincount(pixels, minlength=n)
        for c in range(self.channels):
            self.sum[c] += np.bincount(pixels, weights=v64[c], minlength=n)
            self.sum_sq[c] += np.bincount(pixels, weights=v64[c] * v64[c], minlength=n)

    def _finite(self, values: np.ndarray) -> np.ndarray:
        """values (channels, n) with the non-finite samples counted and set to 0."""
        finite = np.isfinite(values).all(0)
        if not finite.all():
            # a NaN/Inf sample is a bug upstream; count it, drop its value, and say so at the end
            self.non_finite += int((~finite).sum())
            values = np.where(finite, values, 0)
        return values

    def add_splats(self, n_paths: int, path: np.ndarray, pixels: np.ndarray, values: np.ndarray,
                   replicate: np.ndarray | None = None) -> None:
        """Accumulate the splats of n_paths light paths: path (k,) int, which of the paths
        (0 … n_paths − 1) each splat belongs to; pixels (k,) flat indices; values (channels, k).
        replicate: (n_paths,) the randomisation of each path (films with replicates > 1).

        Every pixel counts every path as one sample, so a pixel's mean is Σ splats / n_paths;
        a path's splats on one pixel are added up before squaring (they are one sample).
        """
        n = self.width * self.height
        v64 = self._finite(np.asarray(values)).astype(np.float64)
        path = np.asarray(path, np.int64)
        pixels = np.asarray(pixels, np.int64)
        self.count += n_paths
        if self.image_sum_sq is None:
            self.image_sum_sq = np.zeros(self.channels)
        if path.size:
            # one sample per (path, pixel): sort the splats by that key and add each run
            key = path * n + pixels
            order = np.argsort(key, kind="stable")
            key = key[order]
            first = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]]))
            per = np.add.reduceat(v64[:, order], first, axis=1)
            at = key[first] % n
            per_path = path[order][first]
            for c in range(self.channels):
                self.sum[c] += np.bincount(at, weights=per[c], minlength=n)
                self.sum_sq[c] += np.bincount(at, weights=per[c] * per[c], minlength=n)
                total = np.bincount(per_path, weights=per[c], minlength=n_paths)
                self.image_sum_sq[c] += float(np.dot(total, total))
        if self.replicates > 1:
            if replicate is None:
                raise ValueError("this film keeps randomisations apart: pass each path's replicate")
            replicate = np.asarray(replicate, np.int64)
            self.rep_count += np.bincount(replicate, minlength=self.replicates)[:, None]
            if path.size:
                slot = replicate[path] * n + pixels
                size = self.replicates * n
                for c in range(self.channels):
                    self.rep_sum[:, c] += np.bincount(slot, weights=v64[c], minlength=size).reshape(
                        self.replicates, n)

    def image_sum_variance(self) -> np.ndarray | None:
        """(channels,) the variance of the image sum Σ_j mean_j of a splatted film, from the
        light paths' own image sums (None for a film of camera samples): Var(S)/N, S a path's
        image sum, N the paths."""
        if self.image_sum_sq is None:
            return None
        N = float(self.count[0]) if self.count.size else 0.0
        if N < 2:
            return np.zeros(self.channels)
        S = self.sum.sum(1)
        return np.maximum(self.image_sum_sq / N - (S / N) ** 2, 0) / (N - 1)

    def add_sums(self, first_pixel: int, sum_: np.ndarray, sum_sq: np.ndarray, count: np.ndarray,
                 non_finite: int = 0, rep_sum: np.ndarray | None = None,
                 rep_count: np.ndarray | None = None, image_sum_sq: np.ndarray | None = None) -> None:
        """Add the sums of m consecutive pixels first_pixel, first_pixel + 1, … (wrapping at the
        end of the image): sum_, sum_sq (channels, m), count (m,) — a chunk's `ChunkSums`; with
        randomisations also rep_sum (K, channels, m) and rep_count (K, m); image_sum_sq (channels,)
        the light paths' squared image sums of splatted sums."""
        n = self.width * self.height
        m = count.size
        if self.replicates > 1 and rep_sum is None:
            raise ValueError("this film keeps randomisations apart: the sums need rep_sum")
        # at most two runs: up to the end of the image, then from its start
        head = min(m, n - first_pixel)
        for dst, src in ((slice(first_pixel, first_pixel + head), slice(0, head)),
                         (slice(0, m - head), slice(head, m))):
            self.sum[:, dst] += sum_[:, src]
            self.sum_sq[:, dst] += sum_sq[:, src]
            self.count[dst] += count[src]
            if self.replicates > 1:
                self.rep_sum[:, :, dst] += rep_sum[:, :, src]
                self.rep_count[:, dst] += rep_count[:, src]
        self.non_finite += int(non_finite)
        if image_sum_sq is not None:
            self.image_sum_sq = (0 if self.image_sum_sq is None else self.image_sum_sq) + image_sum_sq

    @classmethod
    def from_mean(cls, width: int, height: int, mean: np.ndarray, variance_of_mean: np.ndarray,
                  count: np.ndarray) -> "Film":
        """The sums behind a stored image: mean and variance_of_mean (height, width, channels),
        count (height·width,) samples per pixel (the inverse of `mean` and `variance_of_mean`,
        to the float32 precision of the stored image)."""
        film = cls(width, height, mean.shape[2])
        n = count.astype(np.float64)
        m = mean.reshape(-1, film.channels).T.astype(np.float64)
        s2 = variance_of_mean.reshape(-1, film.channels).T.astype(np.float64) * n
        film.count = n.copy()
        film.sum = m * n
        # sum_sq / n − mean² = s²·(n − 1)/n
        film.sum_sq = n * m * m + s2 * np.maximum(n - 1, 0)
        return film

    def restore_randomisations(self, means: np.ndarray, counts: np.ndarray) -> None:
        """Rebuild the per-randomisation sums of a stored image: means (K, height, width,
        channels), counts (K, height·width) samples of each randomisation per pixel."""
        K = means.shape[0]
        self.replicates = K
        self.rep_count = counts.astype(np.float64)
        self.rep_sum = means.reshape(K, -1, self.channels).transpose(0, 2, 1).astype(
            np.float64) * self.rep_count[:, None]

    def _add_replicates(self, pixels, values, replicate) -> None:
        n = self.width * self.height
        if replicate.size and (replicate == replicate[0]).all():
            # one randomisation (the usual chunk: samples k·P + p for one k)
            r = int(replicate[0])
            self.rep_count[r] += np.bincount(pixels, minlength=n)
            for c in range(self.channels):
                self.rep_sum[r, c] += np.bincount(pixels, weights=values[c], minlength=n)
            return
        slot = replicate.astype(np.int64) * n + pixels
        size = self.replicates * n
        self.rep_count += np.bincount(slot, minlength=size).reshape(self.replicates, n)
        for c in range(self.channels):
            self.rep_sum[:, c] += np.bincount(slot, weights=values[c], minlength=size).reshape(
                self.replicates, n)

    def merge(self, other: "Film") -> None:
        self.sum += other.sum
        self.sum_sq += other.sum_sq
        self.count += other.count
        self.non_finite += other.non_finite
        if other.image_sum_sq is not None:
            self.image_sum_sq = (0 if self.image_sum_sq is None else self.image_sum_sq) + \
                other.image_sum_sq
        if self.replicates > 1:
            self.rep_sum += other.rep_sum
            self.rep_count += other.rep_count

    def randomisation_means(self) -> np.ndarray | None:
        """(K, height, width, channels) float32: each randomisation's pixel mean (None for K = 1)."""
        if self.replicates == 1:
            return None
        m = self.rep_sum / np.maximum(self.rep_count, 1)[:, None]
        return m.transpose(0, 2, 1).reshape(self.replicates, self.height, self.width,
                                            self.channels).astype(np.float32)

    def mean(self) -> np.ndarray:
        """Per-pixel mean, (height, width, channels) float32."""
        m = self.sum / np.maximum(self.count, 1)
        return m.T.reshape(self.height, self.width, self.channels).astype(np.float32)

    def variance_of_mean(self) -> np.ndarray:
        """Estimate of Var[pixel mean], (height, width, channels) float32.

        One randomisation: s² / N from the samples (unbiased for independent samples). K ≥ 2:
        from the K randomisation means m_r with weights w_r = N_r / N (equal when every
        randomisation got the same number of samples): K'/(K' − 1) · Σ_r w_r² (m_r − m̄)², K' the
        randomisations the pixel has samples of; s² / N where K' < 2.
        """
        var = self._sample_variance_of_mean()
        if self.replicates > 1:
            total = np.maximum(self.count, 1)
            mean = self.sum / total
            has = self.rep_count > 0                                   # (K, n)
            k = has.sum(0)
            w = self.rep_count / total                                 # (K, n)
            m_r = self.rep_sum / np.maximum(self.rep_count, 1)[:, None]  # (K, C, n)
            spread = (np.square(w)[:, None] * np.square(m_r - mean[None])).sum(0)
            rqmc = spread * (k / np.maximum(k - 1, 1))[None]
            var = np.where((k >= 2)[None], rqmc, var)
        return var.T.reshape(self.height, self.width, self.channels).astype(np.float32)

    def _sample_variance_of_mean(self) -> np.ndarray:
        """s² / N per pixel, (channels, n) float64."""
        n = np.maximum(self.count, 1)
        mean = self.sum / n
        s2 = np.maximum(self.sum_sq / n - mean * mean, 0) * n / np.maximum(n - 1, 1)
        return s2 / n

    def warn_non_finite(self, where: str) -> None:
        if self.non_finite:
            warnings.warn(f"{where}: {self.non_finite} samples were NaN or infinite and were "
                          "counted as 0; this is a bug in the integrator or the scene", RuntimeWarning)
