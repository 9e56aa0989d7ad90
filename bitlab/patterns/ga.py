"""A port of MATLAB's ``ga`` as the thesis ran it (Table 5-1, section 5.6).

a port of MATLAB's ``ga`` as the thesis ran it (Table 5-1 and the era's
defaults, ``shared/reference/README.md``): population 20, 2 elites, crossover
fraction 0.8 (14 scattered-crossover and 4 mutation children), rank fitness
scaling (expectation proportional to 1/sqrt(rank)), stochastic uniform
selection followed by a shuffle, 100 generations, stall limit 50 generations
with TolFun 1e-6. Because the gap constraint is linear, MATLAB replaces the
Gaussian mutation of Table 5-1 by ``mutationadaptfeasible`` and keeps every
individual feasible: an infeasible crossover child is replaced by a random
convex combination of its parents, and a mutation moves a parent along a
random positive-basis direction (+-e_i) with the adaptive step (x4 after an
improving generation, /4 otherwise, at most 1 = the PopInitRange width),
halved until feasible. The initial population is the even row (the
thesis's starting "Original" pattern) plus 19 rows drawn uniformly from the
feasible set. Variables are the angles in degrees.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vibration.excitation import even_row
from .objective import Tracker

__all__ = ["GaOptions", "rank_expectation", "run_ga", "stochastic_uniform"]


@dataclass(frozen=True)
class GaOptions:
    """MATLAB ga settings of the thesis (Table 5-1 and gaoptimset defaults of its era).

    Parameters
    ----------
    population_size : int, default 20
        Individuals per generation.
    elite_count : int, default 2
        Best individuals kept unchanged.
    crossover_fraction : float, default 0.8
        Fraction of the next generation made by crossover.
    generations : int, default 100
        Most generations.
    stall_generations : int, default 50
        Generations without improvement before stopping.
    tol_fun : float, default 1e-6
        Improvement that counts as one.
    init_range_width : float, default 1
        Width of the initial population's range (PopInitRange [0; 1]; sets the largest adaptive mutation step).
    seed_with_even_row : bool, default True
        Put the even row in the first population.
    """

    population_size: int = 20
    elite_count: int = 2
    crossover_fraction: float = 0.8
    generations: int = 100
    stall_generations: int = 50
    tol_fun: float = 1e-6
    init_range_width: float = 1.0      # PopInitRange [0; 1]: sets the largest adaptive mutation step
    seed_with_even_row: bool = True


def rank_expectation(values: np.ndarray, n_parents: int) -> np.ndarray:
    """fitscalingrank: expectation proportional to 1/sqrt(rank), summing to n_parents.

    Parameters
    ----------
    values : numpy.ndarray (P,)
        Objective values of the population (lower is better).
    n_parents : int
        Parents to select.
    """
    ranks = np.empty(len(values))
    ranks[np.argsort(values, kind="stable")] = np.arange(1, len(values) + 1)
    e = 1.0 / np.sqrt(ranks)
    return e * n_parents / e.sum()


def stochastic_uniform(expectation: np.ndarray, n_parents: int, rng) -> np.ndarray:
    """selectionstochunif: one random start, equal steps along the cumulative expectation; then shuffled.

    Parameters
    ----------
    expectation : numpy.ndarray (P,)
        Expected number of selections of each individual (sums to ``n_parents``).
    n_parents : int
        Parents to select.
    rng : numpy.random.Generator
        The GA's generator.
    """
    wheel = np.cumsum(expectation) / expectation.sum()
    step = 1.0 / n_parents
    marks = rng.random() * step + step * np.arange(n_parents)
    parents = np.searchsorted(wheel, marks, side="right")
    parents = np.minimum(parents, len(expectation) - 1)
    return parents[rng.permutation(n_parents)]


def run_ga(track: Tracker, seed: int, opts: GaOptions = GaOptions()):
    """Run the GA on ``track``'s objective from ``seed``; returns the best row of the final population.

    Parameters
    ----------
    track : Tracker
        Holds the objective (a :class:`bitlab.patterns.objective.GapConstrainedRows`) and the best row.
    seed : int
        Seed of the GA's generator.
    opts : GaOptions
        Population, elite, crossover fraction, generations, stall limit (Table 5-1 beside MATLAB defaults).
    """
    obj = track.obj
    rng = np.random.default_rng(seed)
    n_pop = opts.population_size
    n_elite = opts.elite_count
    n_xover = int(round(opts.crossover_fraction * (n_pop - n_elite)))
    n_mut = n_pop - n_elite - n_xover
    n_parents = 2 * n_xover + n_mut
    pop = obj.random_feasible(rng, n_pop)
    if opts.seed_with_even_row:
        pop[0] = even_row(obj.n)
    scores = track(pop)
    best_hist = [float(scores.min())]
    step = 1.0
    dim = obj.n - 1
    for gen in range(1, opts.generations + 1):
        if gen > 2:
            step = min(1.0, step * 4.0) if best_hist[-1] < best_hist[-2] else max(np.sqrt(np.finfo(float).eps), step / 4.0)
        expectation = rank_expectation(scores, n_parents)
        parents = stochastic_uniform(expectation, n_parents, rng)
        order = np.argsort(scores, kind="stable")
        elite = pop[order[:n_elite]]
        kids = []
        for c in range(n_xover):
            p1, p2 = pop[parents[2 * c]], pop[parents[2 * c + 1]]
            mask = rng.random(obj.n) < 0.5
            child = np.where(mask, p1, p2)
            child[0] = 0.0
            if not obj.feasible(child[None, :])[0]:      # feasible() also requires ascending angles
                a = rng.random()
                child = p1 + a * (p2 - p1)
            kids.append(child)
        for c in range(n_mut):
            parent = pop[parents[2 * n_xover + c]]
            direction = np.zeros(obj.n)
            i = rng.integers(dim)
            direction[1 + i] = 1.0 if rng.random() < 0.5 else -1.0
            length = step * opts.init_range_width
            child = parent
            for _ in range(30):
                trial = parent + length * direction
                if obj.feasible(trial[None, :])[0]:
                    child = trial
                    break
                length /= 2.0
            kids.append(child)
        kids = np.array(kids)
        kid_scores = track(kids)
        pop = np.concatenate([elite, kids])
        scores = np.concatenate([scores[order[:n_elite]], kid_scores])
        best_hist.append(float(scores.min()))
        if gen >= opts.stall_generations:
            # MATLAB's stall test: the average relative change of the best value over the last
            # StallGenLimit generations is at most TolFun
            old = best_hist[-opts.stall_generations - 1]
            if (old - best_hist[-1]) / max(abs(old), 1e-300) / opts.stall_generations <= opts.tol_fun:
                break
    return pop[int(np.argmin(scores))]


