#!/usr/bin/env python3
"""scripts/eval_constraints.py — the constraint term measured on the built-in model
(docs/guidance.md "Contact plans and keep-out zones").

Plans: `--plans N` plans of ../shared/data/interaction_plans/all_plans.json (the first N), one
sample each, text-only generation with the plan, for every variant below against the same seed
without the term. Zones: `--zone-seeds K` seeds walking forward into a circle in the way.
Prints Markdown tables (mean over the runs) and writes every run's report under --out.

  python3 scripts/eval_constraints.py --plans 50 --zone-seeds 10 --out out/eval_constraints
"""
import argparse
import json
import os
import subprocess
import sys

VARIANTS = [  # (name, --set overrides)
    ("off", ["guidance.constraints.enabled=false"]),
    ("default (weight 1, every step)", []),
    ("weight 0.5", ["guidance.constraints.weight=0.5"]),
    ("last step the network's (min_step 1)", ["guidance.constraints.min_step=1"]),
    ("limbs only (body_share 0)", ["guidance.constraints.body_share=0"]),
    ("window 0.7-0.3 only", ["guidance.constraints.window=[0.7,0.3]"]),
]
ZONE = "circle 0 1.5 0.6"  # 1.5 m ahead of person 1's start, in the way of a forward walk


def run(lf, out, args):
    if not os.path.exists(os.path.join(out, "report.json")):
        cmd = [lf, "generate", "--config", "configs/generate/builtin.yaml", "--quiet", "--out", out] + args
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "report.json"), encoding="utf-8") as f:
        return json.load(f)["metrics"]


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def common(m):
    return {
        "skating": mean(m["foot_skating_ratio"]),
        "bones_cm": 100 * max(m["bone_length_std_m"]),
        "penetration": m["penetration_frames"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lf", default="build/apps/lf/lf")
    ap.add_argument("--plans", type=int, default=50)
    ap.add_argument("--plan-file", default="../shared/data/interaction_plans/all_plans.json")
    ap.add_argument("--zone-seeds", type=int, default=10)
    ap.add_argument("--text", default="two people face each other and shake hands")
    ap.add_argument("--out", default="out/eval_constraints")
    a = ap.parse_args()

    print(f"## Plans: the first {a.plans} of {a.plan_file}, text \"{a.text}\", 150 frames, seed = plan index\n")
    print("| variant | contact error (m) | within 5 cm | within 20 cm | foot skating | max bone std (cm) | penetration frames |")
    print("|---|---|---|---|---|---|---|")
    for name, sets in VARIANTS:
        rows = []
        for i in range(a.plans):
            out = os.path.join(a.out, "plans", name.split(" ")[0] + ("" if not sets else "_" + "_".join(sets).replace("/", "")), str(i))
            args = ["--text", a.text, "--plan", a.plan_file, "--plan-index", str(i), "--seed", str(i)]
            for s in sets:
                args += ["--set", s]
            m = run(a.lf, out, args)
            p = m["constraints"]["plan"]
            rows.append(dict(common(m), err=p["error_m"], s5=p["satisfied_5cm"], s20=p["satisfied_20cm"]))
        avg = {k: mean([r[k] for r in rows]) for k in rows[0]}
        print(f"| {name} | {avg['err']:.3f} | {avg['s5']:.2f} | {avg['s20']:.2f} | {avg['skating']:.3f} | "
              f"{avg['bones_cm']:.2f} | {avg['penetration']:.1f} |")
        sys.stdout.flush()

    if a.zone_seeds < 1:
        return
    print(f"\n## Zones: \"{ZONE}\", text \"{a.text}\" -> \"two people walk forward side by side\", seeds 0..{a.zone_seeds - 1}\n")
    print("| variant | frames inside (p1 + p2) | max depth (m) | foot skating | max bone std (cm) | penetration frames |")
    print("|---|---|---|---|---|---|")
    for name, sets in VARIANTS[:2]:
        rows = []
        for seed in range(a.zone_seeds):
            out = os.path.join(a.out, "zones", name.split(" ")[0], str(seed))
            args = ["--text", "two people walk forward side by side", "--zones", ZONE, "--seed", str(seed)]
            for s in sets:
                args += ["--set", s]
            m = run(a.lf, out, args)
            z = m["constraints"]["zones"]
            rows.append(dict(common(m), inside=sum(z["frames_inside"]), depth=z["max_depth_m"]))
        avg = {k: mean([r[k] for r in rows]) for k in rows[0]}
        print(f"| {name} | {avg['inside']:.1f} | {avg['depth']:.3f} | {avg['skating']:.3f} | {avg['bones_cm']:.2f} | "
              f"{avg['penetration']:.1f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
