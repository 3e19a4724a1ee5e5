#!/usr/bin/env python3
"""How well does "how many road vehicles the RSU camera labels" rank the frames whose expert
yields to someone only the RSU sees (sidecar future_yield_hidden == 2)? A perfect vehicle
detector that only counts could do this well (session 12, models/README.md).

usage: rsu_vehicle_count_auc.py SPD_DIR     (a seal-gen / seal-weather folder)
"""
import json
import os
import sys


def auc(scores, labels):
    """ROC AUC by counting pairs (ties count one half)."""
    pos = [s for s, l in zip(scores, labels) if l]
    neg = [s for s, l in zip(scores, labels) if not l]
    wins = sum(1.0 if p > n else 0.5 if p == n else 0.0 for p in pos for n in neg)
    return wins / (len(pos) * len(neg))


def main(root):
    rows = []
    for name in sorted(os.listdir(f"{root}/seal/frames")):
        with open(f"{root}/seal/frames/{name}") as f:
            frame = json.load(f)
        infra = frame.get("infra_frame_id")
        if infra is None:
            continue
        with open(f"{root}/infrastructure-side/label/camera/{infra}.json") as f:
            labels = json.load(f)
        vehicles = [l for l in labels if l["type"] in ("Car", "Van", "Truck", "Bus")]
        hazard_ids = set(frame.get("future_yield_hidden_ids", []))
        hazards = [l for l in labels if l["track_id"] in hazard_ids]
        rows.append((frame["future_yield_hidden"] == 2, len(vehicles), len(hazards)))
    target = [r[0] for r in rows]
    print(f"{len(rows)} frames, {sum(target)} of class 2")
    print(f"AUC of the RSU-labelled vehicle count for class 2: {auc([r[1] for r in rows], target):.3f}")
    c2 = [r for r in rows if r[0]]
    other = [r for r in rows if not r[0]]
    print(f"class 2: {sum(r[1] for r in c2) / len(c2):.2f} RSU vehicles per frame, "
          f"{sum(r[2] for r in c2) / len(c2):.2f} of them the ones yielded to; "
          f"other frames: {sum(r[1] for r in other) / len(other):.2f} RSU vehicles")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
