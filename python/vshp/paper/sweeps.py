"""E1-E3 of docs/model.md §11: eigenvalue sweeps over P* and omega* and the
participation matrices, on the lumped tanh penstock (order 1, the paper's
fourth-order form), through `linearise` (Model Exchange, exact Jacobians)."""

from __future__ import annotations

import json
import pathlib

import numpy as np

from .. import fmu as F
from .linear import classify_modes, result_to_dict, write_participation_csv, write_rows_csv
from .linearise import ModelExchangeUnavailable, linearise

E1_P = [round(x, 3) for x in np.arange(0.30, 0.9001, 0.05)]
E2_OMEGA = [round(x, 3) for x in np.arange(0.90, 1.1001, 0.01)]
E3_MODELS = ["euler", "ieee"]
OP_NOMINAL = (0.6, 1.0)


def sweep_params(model, tanh_order=1, extra=None):
    return {"turbine_model": F.TURBINES[model], "penstock_model": F.PENSTOCKS["lumped_tanh"],
            "tanh_order": tanh_order, **(extra or {})}


def mode_rows(model, P, w, res):
    rows = []
    for r in classify_modes(res):
        sh = r.pop("shares")
        rows.append({"model": model, "P_star": P, "omega_star": w, **r,
                     **{f"share_{k}": v for k, v in sh.items()}})
    return rows


def sweep(fmu_path, points, models=F.MODELS, linearise_fn=linearise, tanh_order=1):
    """Mode rows over the operating points [(P*, omega*)]; an infeasible or
    failing point is recorded in `skipped` with its message."""
    rows, skipped = [], []
    for model in models:
        for P, w in points:
            try:
                lm = linearise_fn(fmu_path, sweep_params(model, tanh_order), (P, w))
            except ModelExchangeUnavailable:
                raise
            except Exception as e:  # infeasible operating point, defective A, ...
                skipped.append({"model": model, "P_star": P, "omega_star": w, "error": str(e)})
                continue
            rows.extend(mode_rows(model, P, w, lm.modal()))
    return rows, skipped


def participation(fmu_path, models=E3_MODELS, op=OP_NOMINAL, linearise_fn=linearise,
                  tanh_order=1):
    """{model: ModalResult} at the nominal point (E3)."""
    return {m: linearise_fn(fmu_path, sweep_params(m, tanh_order), op).modal() for m in models}


def run_all(fmu_path, out_dir, linearise_fn=linearise):
    """E1, E2, E3 into out_dir (CSV and JSON). Returns a dict with
    status 'done' and the data, or status 'pending' and the reason."""
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    try:
        e1, s1 = sweep(fmu_path, [(P, 1.0) for P in E1_P], linearise_fn=linearise_fn)
        e2, s2 = sweep(fmu_path, [(0.6, w) for w in E2_OMEGA], linearise_fn=linearise_fn)
        e3 = participation(fmu_path, linearise_fn=linearise_fn)
    except ModelExchangeUnavailable as e:
        status = {"status": "pending", "reason": str(e)}
        (out / "eigen_status.json").write_text(json.dumps(status, indent=1))
        return status
    write_rows_csv(out / "E1_modes.csv", e1)
    write_rows_csv(out / "E2_modes.csv", e2)
    for m, res in e3.items():
        write_participation_csv(res, out / f"E3_participation_{m}.csv")
        (out / f"E3_{m}.json").write_text(json.dumps(result_to_dict(res), indent=1))
    status = {"status": "done", "E1": e1, "E2": e2, "E1_skipped": s1, "E2_skipped": s2,
              "E3": e3}
    (out / "eigen_status.json").write_text(json.dumps(
        {"status": "done", "E1_skipped": s1, "E2_skipped": s2}, indent=1))
    return status


# --- Mode finders used by the report (claims 1-6) ---------------------------------

def at(rows, model, P=None, w=None):
    return [r for r in rows if r["model"] == model and (P is None or abs(r["P_star"] - P) < 1e-9)
            and (w is None or abs(r["omega_star"] - w) < 1e-9)]


def governor_pair(rows, min_share=0.3, fmax=0.1):
    """The oscillatory mode (Im > 0) below fmax Hz with the largest governor
    share (omega, x_i, g, x_d) of at least min_share, or None."""
    c = [r for r in rows if r["upper"] and r["oscillatory"] and r["frequency_hz"] < fmax
         and r.get("share_governor", 0.0) >= min_share]
    return max(c, key=lambda r: r["share_governor"]) if c else None


def governor_real_pole(rows, min_share=0.3):
    c = [r for r in rows if not r["oscillatory"] and r.get("share_governor", 0.0) >= min_share]
    return max(c, key=lambda r: r["share_governor"]) if c else None


def surge_mode(rows, fmin=0.1, fmax=1.5, min_share=0.3):
    c = [r for r in rows if r["upper"] and r["oscillatory"] and fmin <= r["frequency_hz"] <= fmax
         and r.get("share_waterway", 0.0) >= min_share]
    return max(c, key=lambda r: r["share_waterway"]) if c else None


def water_hammer_modes(rows, min_share=0.5):
    return [r for r in rows if r.get("share_water_hammer", 0.0) >= min_share]
