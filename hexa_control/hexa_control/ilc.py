"""Gradient-descent iterative learning of the impedance's B_d and K_d (Section III.D, eqs. 27-33).

Per force-controlled axis, after trial k (OUR CHOICES and corrections, docs/paper.md "Force control"):

    B_d^{k+1} = B_d^k - beta_B <x_e' e^k>,   K_d^{k+1} = K_d^k - beta_K <x_e e^k>            (eq. 31)

* e^k = f_e^k = f_d - f_a (``error_signal`` 'force_error', the output error of the gradient ILC [25] that
  eq. 27 quotes), or eq. 28 as printed, f_e^k - f_e^{k-1} sample by sample ('difference', f_e^0 = 0). The
  printed form is driven by the change of the force, so it stops learning wherever the force stops changing.
* The sign: eq. 27 is u + beta G^T e with G the gradient of the *output* (the force f_a) with respect to u;
  from eq. 25, d f_a / d B_d = -x_e' and d f_a / d K_d = -x_e. Eqs. 29-30 take the gradient of f_e instead,
  which flips the sign; with the printed "+" the learning climbs the force. We descend.
* <.> is ``quantity``: 'mean' over the trial's contact samples (default: one update per iteration as k counts
  iterations, averaging the F/T noise the paper blames for its oscillating B_d, K_d; and independent of the
  rate), 'end' (the trial's last contact sample: at rest x_e' = 0, so B_d never learns), or 'within' (the
  update applied at every contact sample, weighted dt / trial duration, as the paper's Figs. 23-24 show B_d and
  K_d moving during a trial).
* Convergence (eqs. 32-33): the iteration map of e is 1 - beta G^T G, so the dimensionally consistent check is
  |1 - beta_B <x_e'^2>| < 1 and |1 - beta_K <x_e^2>| < 1 (the paper's |1 - beta x_e'| mixes units). When a
  check fails, that beta is halved until it passes (``adapt``) and the log says so.
* ``law`` 'normalised' (beyond the paper): the Gauss-Newton step of the same cost, (B, K) -= step (Phi^T Phi)^-1
  Phi^T e with Phi = [x_e', x_e] over the contact samples: scale-free (no beta to tune per robot or units) and
  the same step whatever the speeds and depths of the task.
* B_d and K_d stay within ``damping_bounds`` and ``stiffness_bounds``. K_d's floor 0.1 N/m is the paper's final
  K_d^40 = 0.0001 N/mm, which looks like a floor too.

Units: the paper's numbers are in its software's mm (Fig. 13): B_d^1 = 1 N s/mm = 1000 N s/m, K_d^1 = 1 N/mm =
1000 N/m, beta_B = 0.001 s^2/mm^2 = 1000 s^2/m^2, beta_K = 0.0005 1/mm^2 = 500 1/m^2.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hexa_msgs_py.spec import spec

__all__ = ["ERROR_SIGNALS", "FINAL_WINDOW", "LAWS", "QUANTITIES", "IlcParams", "IterationLog", "ImpedanceLearning"]

LAWS = ("gradient", "normalised")
QUANTITIES = ("mean", "end", "within")
ERROR_SIGNALS = ("force_error", "difference")
FINAL_WINDOW = 0.5  # [s] at the end of a trial over which its final force is averaged (the F/T noise)


@dataclass(frozen=True)
class IlcParams:
    beta_damping: float = spec(1000.0, "beta_B [s^2/m^2] (the paper's 0.001 s^2/mm^2)", low=0.0, high=1e9)
    beta_stiffness: float = spec(500.0, "beta_K [1/m^2] (the paper's 0.0005 1/mm^2)", low=0.0, high=1e9)
    law: str = spec("gradient", "'gradient' (eq. 31) or 'normalised' (Gauss-Newton step)", choices=LAWS)
    step: float = spec(0.5, "the normalised law's step (0, 2)", low=0.01, high=1.99)
    quantity: str = spec("mean", "per-iteration quantities: 'mean' over contact, 'end' of trial, 'within'",
                         choices=QUANTITIES)
    error_signal: str = spec("force_error", "e^k: 'force_error' f_e^k or 'difference' f_e^k - f_e^(k-1) (eq. 28)",
                             choices=ERROR_SIGNALS)
    damping_bounds: tuple = spec((100.0, 1e5), "[min, max] of the learnt B_d [N s/m]")
    stiffness_bounds: tuple = spec((0.1, 1e5), "[min, max] of the learnt K_d [N/m]")
    adapt: bool = spec(True, "halve a beta while its convergence check (eq. 33) fails")

    def __post_init__(self) -> None:
        for name in ("damping_bounds", "stiffness_bounds"):
            lo, hi = (tuple(getattr(self, name)) + (None, None))[:2]
            if len(getattr(self, name)) != 2 or not 0.0 <= lo < hi:
                raise ValueError(f"{name} must be [min, max] with 0 <= min < max, got {list(getattr(self, name))}")


@dataclass(frozen=True)
class IterationLog:
    """One learning iteration on the force-controlled axes (6-vectors, 0 elsewhere; task frame).

    ``damping``/``stiffness`` are the values the trial ran with; ``next_*`` what the learning set for the next;
    ``peak_force`` the peak of |f_a - f_d| over the trial, ``final_force`` |mean of f_a - f_d| over its last
    FINAL_WINDOW seconds (the steady contact force) [N | N m]; ``position_error`` the
    RMS of x_e over the contact samples [m | rad]; ``beta`` the (beta_B, beta_K) used; ``check`` the eq. 33
    products beta <g^2> (B, K) of the used betas; ``contact`` the number of contact samples.
    """

    iteration: int
    damping: np.ndarray
    stiffness: np.ndarray
    next_damping: np.ndarray
    next_stiffness: np.ndarray
    peak_force: np.ndarray
    final_force: np.ndarray
    position_error: np.ndarray
    beta: tuple[float, float]
    check: tuple[np.ndarray, np.ndarray]
    contact: int
    notes: tuple[str, ...] = field(default=())


def _halved(beta: float, g2: np.ndarray, adapt: bool) -> tuple[float, list[str]]:
    """beta, halved while beta max(<g^2>) >= 2 (eq. 33 fails), and what was done."""
    notes = []
    worst = float(np.max(g2)) if g2.size else 0.0
    if adapt and worst > 0.0:
        start = beta
        while beta * worst >= 2.0:
            beta /= 2.0
        if beta != start:
            notes.append(f"eq. 33 failed (beta <g^2> = {start * worst:.3g}): beta {start:.4g} -> {beta:.4g}")
    return beta, notes


class ImpedanceLearning:
    """B_d and K_d per axis, learnt over trials. Feed each trial's samples with :meth:`observe`, then
    :meth:`end_trial`; ``selection`` (6,) marks the axes that learn.
    """

    def __init__(self, params: IlcParams, damping, stiffness, selection) -> None:
        self.params = params
        self.selection = np.asarray(selection, dtype=float).astype(bool)
        self.damping = self._bounded(np.asarray(damping, dtype=float), params.damping_bounds)
        self.stiffness = self._bounded(np.asarray(stiffness, dtype=float), params.stiffness_bounds)
        self.beta = (params.beta_damping, params.beta_stiffness)
        self.iteration = 1
        self.history: list[IterationLog] = []
        self._previous_fe: np.ndarray | None = None
        self.begin_trial()

    def _bounded(self, values: np.ndarray, bounds) -> np.ndarray:
        out = values.copy()
        out[self.selection] = np.clip(values[self.selection], bounds[0], bounds[1])
        return out

    def reset(self, damping, stiffness) -> None:
        """Forget the learning: back to iteration 1 with these B_d, K_d."""
        self.__init__(self.params, damping, stiffness, self.selection)

    def begin_trial(self) -> None:
        self._samples: list[np.ndarray] = []   # rows [x_e (6), x_e' (6), f_e (6), contact]
        self._trial_damping, self._trial_stiffness = self.damping.copy(), self.stiffness.copy()
        self._dt = 0.0

    def observe(self, position_error, velocity_error, force_error, contact: bool, dt: float,
                trial_duration: float | None = None) -> None:
        """One control sample of the trial: x_e = x_d - x_c [m, rad], x_e' [m/s, rad/s], f_e = f_d - f_a [N, N m]
        (task frame), whether the plate is in contact, the sample period [s]. With ``quantity`` 'within' B_d and
        K_d change here (weighted ``dt / trial_duration``).
        """
        row = np.concatenate([position_error, velocity_error, force_error, [float(contact)]])
        if not np.all(np.isfinite(row)):
            raise ValueError(f"learning sample must be finite, got {row.tolist()}")
        self._samples.append(row)
        self._dt = dt
        if self.params.quantity == "within" and contact:
            if not trial_duration or trial_duration <= 0:
                raise ValueError("quantity 'within' needs the trial_duration [s] of every sample")
            k = len(self._samples) - 1
            self._update(row[None, :6], row[None, 6:12], self._error(row[None, 12:18], np.array([k])),
                         dt / trial_duration, notes=[])

    def _error(self, fe: np.ndarray, index: np.ndarray) -> np.ndarray:
        if self.params.error_signal == "force_error":
            return fe
        prev = np.zeros_like(fe)
        if self._previous_fe is not None:
            ok = index < len(self._previous_fe)
            prev[ok] = self._previous_fe[index[ok]]
        return fe - prev

    def _update(self, xe: np.ndarray, xde: np.ndarray, e: np.ndarray, weight: float, notes: list[str]
                ) -> tuple[np.ndarray, np.ndarray]:
        """Apply one learning step from samples (n, 6); returns the eq. 33 products."""
        p, sel = self.params, self.selection
        gb, gk = np.mean(xde ** 2, axis=0), np.mean(xe ** 2, axis=0)
        if p.law == "gradient":
            beta_b, nb = _halved(self.beta[0], gb[sel], p.adapt)
            beta_k, nk = _halved(self.beta[1], gk[sel], p.adapt)
            notes += nb + nk
            self.beta = (beta_b, beta_k)
            d_b = -beta_b * np.mean(xde * e, axis=0)
            d_k = -beta_k * np.mean(xe * e, axis=0)
            check = (beta_b * gb, beta_k * gk)
        else:
            d_b, d_k = np.zeros(6), np.zeros(6)
            for axis in np.flatnonzero(sel):
                phi = np.column_stack([xde[:, axis], xe[:, axis]])
                gram = phi.T @ phi
                gram += 1e-9 * np.trace(gram) * np.eye(2) + 1e-300 * np.eye(2)
                d_b[axis], d_k[axis] = -p.step * np.linalg.solve(gram, phi.T @ e[:, axis])
            check = (np.full(6, p.step), np.full(6, p.step))
        self.damping = self._bounded(self.damping + weight * d_b * sel, p.damping_bounds)
        self.stiffness = self._bounded(self.stiffness + weight * d_k * sel, p.stiffness_bounds)
        return check

    def stiffen(self, axes: np.ndarray, factor: float) -> None:
        """K_d x ``factor`` and B_d x sqrt(``factor``) on ``axes`` (the damping ratio of eq. 26 kept), within the
        bounds.
        """
        axes = np.asarray(axes, dtype=bool) & self.selection
        self.stiffness[axes] = np.clip(self.stiffness[axes] * factor, *self.params.stiffness_bounds)
        self.damping[axes] = np.clip(self.damping[axes] * np.sqrt(factor), *self.params.damping_bounds)

    def end_trial(self) -> IterationLog:
        """Learn from the trial just observed (quantity 'mean' or 'end'), log it and start the next."""
        data = np.array(self._samples) if self._samples else np.zeros((0, 19))
        xe, xde, fe, contact = data[:, :6], data[:, 6:12], data[:, 12:18], data[:, 18] > 0.5
        index = np.flatnonzero(contact)
        notes: list[str] = []
        check = (np.zeros(6), np.zeros(6))
        if index.size == 0:
            notes.append("no contact in this trial: nothing learnt")
        elif self.params.quantity != "within":
            rows = index if self.params.quantity == "mean" else index[-1:]
            check = self._update(xe[rows], xde[rows], self._error(fe[rows], rows), 1.0, notes)
        sel = self.selection
        zero = np.zeros(6)
        log = IterationLog(
            iteration=self.iteration, damping=self._trial_damping, stiffness=self._trial_stiffness,
            next_damping=self.damping.copy(), next_stiffness=self.stiffness.copy(),
            peak_force=np.where(sel, np.abs(fe).max(axis=0), 0.0) if len(fe) else zero,
            final_force=np.where(sel, np.abs(fe[-max(1, round(FINAL_WINDOW / self._dt)):].mean(axis=0)), 0.0)
            if len(fe) else zero,
            position_error=np.where(sel, np.sqrt(np.mean(xe[index] ** 2, axis=0)), 0.0) if index.size else zero,
            beta=self.beta, check=check, contact=int(index.size), notes=tuple(notes))
        self.history.append(log)
        self._previous_fe = fe.copy()
        self.iteration += 1
        self.begin_trial()
        return log
