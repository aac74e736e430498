"""Linear analysis of x' = A x + B u, y = C x + D u in numpy.

Eigenvalues with frequency (Hz) and damping ratio, right and left
eigenvectors, normalised participation factors and mode classification.

Conventions (Kundur, Power System Stability and Control, section 12.2):

- right eigenvectors are the columns of V (A V = V diag(lambda)), left
  eigenvectors the rows of W = V^-1 (W A = diag(lambda) W), so W V = I;
- the participation of state k in mode i is p_ki = V[k, i] * W[i, k]; for
  each mode sum_k p_ki = 1 (complex); the normalised participation is
  |p_ki| / sum_k |p_ki| (norm="sum", columns sum to 1) or |p_ki| / max_k |p_ki|
  (norm="max", the paper's "relative participation", largest entry 1);
- frequency f = |Im lambda| / (2 pi) Hz, damping ratio
  zeta = -Re lambda / |lambda| (1 for a stable real pole, -1 unstable real,
  NaN for lambda = 0).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass

import numpy as np

GOVERNOR_STATES = ("omega", "x_i", "g", "x_d")
WATERWAY_STATES = ("q_hr", "x_st", "q_t", "q", "flow")
TANH_PREFIX = "x_pd_"


@dataclass
class ModalResult:
    eigenvalues: np.ndarray  # (n,) complex, sorted by decreasing real part
    right: np.ndarray  # (n, n) columns are right eigenvectors
    left: np.ndarray  # (n, n) rows are left eigenvectors, left @ right = I
    participation: np.ndarray  # (n states, n modes) complex p_ki
    state_names: list

    @property
    def frequency_hz(self) -> np.ndarray:
        return np.abs(self.eigenvalues.imag) / (2.0 * math.pi)

    @property
    def damping(self) -> np.ndarray:
        return damping_ratio(self.eigenvalues)

    def normalised_participation(self, norm: str = "sum") -> np.ndarray:
        return normalise_participation(self.participation, norm)

    def __len__(self):
        return len(self.eigenvalues)


def damping_ratio(lam) -> np.ndarray:
    lam = np.asarray(lam, dtype=complex)
    mag = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), np.nan)


def normalise_participation(p, norm: str = "sum") -> np.ndarray:
    a = np.abs(np.asarray(p))
    if norm == "sum":
        d = a.sum(axis=0, keepdims=True)
    elif norm == "max":
        d = a.max(axis=0, keepdims=True)
    else:
        raise ValueError("norm is 'sum' or 'max'")
    return a / np.where(d > 0, d, 1.0)


def _order(lam):
    # Decreasing real part, then positive imaginary part first: a stable
    # order in which a conjugate pair is adjacent (+ then -).
    return sorted(range(len(lam)), key=lambda i: (-round(lam[i].real, 12), -lam[i].imag))


def modal_analysis(A, state_names=None, cond_max: float = 1e12) -> ModalResult:
    """Eigen-decomposition of A with left eigenvectors and participations.

    Raises ValueError if A is (numerically) defective: the eigenvector
    matrix is singular and participation factors are undefined."""
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    if A.shape != (n, n):
        raise ValueError(f"A must be square, got {A.shape}")
    names = list(state_names) if state_names is not None else [f"x{k + 1}" for k in range(n)]
    if len(names) != n:
        raise ValueError(f"{len(names)} state names for {n} states")
    if n == 0:
        e = np.zeros((0, 0), complex)
        return ModalResult(np.zeros(0, complex), e, e, e, names)
    lam, V = np.linalg.eig(A)
    idx = _order(lam)
    lam, V = lam[idx], V[:, idx]
    cond = np.linalg.cond(V)
    if not np.isfinite(cond) or cond > cond_max:
        raise ValueError(f"A is (nearly) defective: cond(V) = {cond:.3g}; "
                         "participation factors are undefined")
    W = np.linalg.inv(V)
    P = V * W.T  # p_ki = V[k, i] * W[i, k]
    return ModalResult(lam, V, W, P, names)


def reduce(A, names, keep, B=None, C=None):
    """Keep only the states `keep` (bool mask or indices): rows and columns of
    A, rows of B, columns of C."""
    keep = np.asarray(keep)
    idx = np.flatnonzero(keep) if keep.dtype == bool else keep
    A = np.asarray(A)[np.ix_(idx, idx)]
    out = [A, [names[i] for i in idx]]
    if B is not None:
        out.append(np.asarray(B)[idx, :])
    if C is not None:
        out.append(np.asarray(C)[:, idx])
    return tuple(out)


# --- Mode classification -----------------------------------------------------

def state_group(name: str) -> str:
    if name in GOVERNOR_STATES:
        return "governor"
    if name in WATERWAY_STATES:
        return "waterway"
    if name.startswith(TANH_PREFIX):
        return "water_hammer"
    return "other"


def group_shares(result: ModalResult, groups=None) -> dict:
    """For each group of states, its share (0..1) of each mode's
    normalised (sum) participation: {group: array over modes}."""
    pn = result.normalised_participation("sum")
    if groups is None:
        groups = {}
        for k, name in enumerate(result.state_names):
            groups.setdefault(state_group(name), []).append(name)
    out = {}
    for g, members in groups.items():
        rows = [k for k, nm in enumerate(result.state_names) if nm in set(members)]
        out[g] = pn[rows, :].sum(axis=0) if rows else np.zeros(len(result))
    return out


def classify_modes(result: ModalResult, groups=None, osc_tol: float = 1e-9) -> list[dict]:
    """One row per mode: index (1-based, in the sorted order), eigenvalue,
    frequency, damping, oscillatory flag, dominant group and state, group
    shares. Conjugate partners are both listed; `upper` marks Im >= 0."""
    shares = group_shares(result, groups)
    pn = result.normalised_participation("sum")
    rows = []
    for i, lam in enumerate(result.eigenvalues):
        sh = {g: float(v[i]) for g, v in shares.items()}
        k = int(np.argmax(pn[:, i]))
        rows.append({
            "mode": i + 1,
            "real": float(lam.real),
            "imag": float(lam.imag),
            "frequency_hz": float(abs(lam.imag) / (2 * math.pi)),
            "damping": float(damping_ratio(lam)),
            "oscillatory": bool(abs(lam.imag) > osc_tol * max(1.0, abs(lam))),
            "upper": bool(lam.imag >= 0),
            "group": max(sh, key=sh.get),
            "dominant_state": result.state_names[k],
            "dominant_share": float(pn[k, i]),
            "shares": sh,
        })
    return rows


def find_modes(result: ModalResult, group: str, oscillatory=None, fmin=None, fmax=None,
               min_share: float = 0.0, groups=None) -> list[dict]:
    """Modes (upper half-plane representatives) whose `group` share is at
    least `min_share`, filtered by oscillatory flag and frequency band,
    sorted by decreasing share."""
    out = []
    for row in classify_modes(result, groups):
        if not row["upper"]:
            continue
        if oscillatory is not None and row["oscillatory"] != oscillatory:
            continue
        if fmin is not None and row["frequency_hz"] < fmin:
            continue
        if fmax is not None and row["frequency_hz"] > fmax:
            continue
        if row["shares"].get(group, 0.0) < min_share:
            continue
        out.append(row)
    return sorted(out, key=lambda r: -r["shares"].get(group, 0.0))


# --- Writers -------------------------------------------------------------------

def modes_table(result: ModalResult) -> list[dict]:
    rows = classify_modes(result)
    for r in rows:
        sh = r.pop("shares")
        for g, v in sh.items():
            r[f"share_{g}"] = v
    return rows


def write_modes_csv(result: ModalResult, path, extra: dict | None = None):
    rows = modes_table(result)
    write_rows_csv(path, [{**(extra or {}), **r} for r in rows])


def write_rows_csv(path, rows: list[dict]):
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def write_participation_csv(result: ModalResult, path, norm: str = "sum"):
    pn = result.normalised_participation(norm)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["state"] + [f"mode_{i + 1} ({lam.real:.4g}{lam.imag:+.4g}j)"
                                for i, lam in enumerate(result.eigenvalues)])
        for k, name in enumerate(result.state_names):
            w.writerow([name] + [f"{v:.6g}" for v in pn[k]])


def result_to_dict(result: ModalResult) -> dict:
    def c(z):
        return [[float(v.real), float(v.imag)] for v in np.ravel(z)]
    return {
        "state_names": result.state_names,
        "eigenvalues": c(result.eigenvalues),
        "frequency_hz": result.frequency_hz.tolist(),
        "damping": [None if not math.isfinite(v) else float(v) for v in result.damping],
        "participation_normalised": result.normalised_participation("sum").tolist(),
        "right_eigenvectors": [c(result.right[:, i]) for i in range(len(result))],
        "left_eigenvectors": [c(result.left[i, :]) for i in range(len(result))],
        "modes": classify_modes(result),
    }


def write_json(result: ModalResult, path, extra: dict | None = None):
    with open(path, "w") as f:
        json.dump({**(extra or {}), **result_to_dict(result)}, f, indent=1)
