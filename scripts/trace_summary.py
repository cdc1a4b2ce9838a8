#!/usr/bin/env python3
"""scripts/trace_summary.py — GPU kernel time by kernel and by class in Kineto traces
(lf_bench_blocks --profile DIR writes them): python3 scripts/trace_summary.py DIR/trace_*.json [--top N].
Classes: gemm, attention, layer_norm, lf_kernel, copy/cat, elementwise, reduce, other."""
import json
import re
import sys

CLASSES = [  # first match wins
    ("lf_kernel", r"adaln_kernel"),
    ("attention", r"flash|fmha|attention|sdpa|cudnn.*(mha|attn)"),
    ("gemm", r"gemm|xmma|cutlass|sm\d+_.*(mma|tile)|cublas|ampere_|hopper_|nvjet"),
    ("layer_norm", r"layer_norm|LayerNorm"),
    ("copy/cat", r"CatArray|cat_|copy|Copy|contiguous"),
    ("reduce", r"reduce|Reduce"),
    ("elementwise", r"elementwise|vectorized|unrolled|Functor|gelu|GeluCUDA|sigmoid"),
]


def classify(name):
    for cls, pat in CLASSES:
        if re.search(pat, name):
            return cls
    return "other"


def main(argv):
    top = 20
    if "--top" in argv:
        i = argv.index("--top")
        top = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    for path in argv:
        with open(path) as f:
            events = json.load(f).get("traceEvents", [])
        kernels = [e for e in events if e.get("ph") == "X" and e.get("cat") in ("kernel", "Kernel")]
        total = sum(e.get("dur", 0) for e in kernels)
        if not kernels:
            print(f"{path}: no GPU kernels in the trace")
            continue
        span = max(e["ts"] + e.get("dur", 0) for e in kernels) - min(e["ts"] for e in kernels)
        print(f"== {path}: {len(kernels)} kernels, {total / 1e3:.2f} ms of kernel time, {span / 1e3:.2f} ms first-to-last")
        by_cls, by_name = {}, {}
        for e in kernels:
            n = e.get("name", "?")
            c = classify(n)
            by_cls[c] = by_cls.get(c, 0) + e.get("dur", 0)
            t, k = by_name.get(n, (0, 0))
            by_name[n] = (t + e.get("dur", 0), k + 1)
        for c, t in sorted(by_cls.items(), key=lambda x: -x[1]):
            print(f"  {c:12s} {t / 1e3:8.2f} ms  {100 * t / total:5.1f} %")
        print("  top kernels (ms, count, name):")
        for n, (t, k) in sorted(by_name.items(), key=lambda x: -x[1][0])[:top]:
            print(f"    {t / 1e3:8.2f} {k:5d}  {n[:140]}")


if __name__ == "__main__":
    main(sys.argv[1:])
