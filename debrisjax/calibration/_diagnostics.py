"""Convergence diagnostics of MCMC draws: split, rank-normalised R-hat (Vehtari et al. 2021,
"Rank-normalization, folding, and localization", eq. 14 with blackjax's potential scale
reduction) and the effective sample size (blackjax)."""

import blackjax.diagnostics
import jax.scipy.special
import numpy as np


def rank_normalised(draws: np.ndarray) -> np.ndarray:
    """Normal scores Phi^-1((rank - 3/8) / (S + 1/4)) of all S draws (chains, n) pooled, ties
    given their average rank."""
    _, inverse, counts = np.unique(draws, return_inverse=True, return_counts=True)
    average = np.cumsum(counts) - 0.5 * (counts - 1.0)
    ranks = average[inverse.reshape(-1)].reshape(draws.shape)
    return np.asarray(jax.scipy.special.ndtri((ranks - 0.375) / (draws.size + 0.25)))


def split_rhat(draws: np.ndarray) -> float:
    """The split, rank-normalised R-hat of draws (chains, n): each chain cut in two halves,
    the larger of the R-hats of the normal scores of the draws and of their distances to the
    median (folded)."""
    half = draws.shape[1] // 2
    split = np.concatenate([draws[:, :half], draws[:, half : 2 * half]])
    folded = np.abs(split - np.median(split))
    return max(
        float(blackjax.diagnostics.potential_scale_reduction(rank_normalised(x)))
        for x in (split, folded)
    )


def effective_size(draws: np.ndarray) -> float:
    """The effective sample size of draws (chains, n) over all chains (blackjax)."""
    return float(blackjax.diagnostics.effective_sample_size(np.asarray(draws)))
