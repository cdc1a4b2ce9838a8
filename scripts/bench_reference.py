#!/usr/bin/env python3
"""Times a PyTorch (python) InterGen denoiser call on this machine, as the baseline for apps/bench.

Builds the InterGen denoiser structure from the spec (docs/model.md) with torch.nn modules —
nn.MultiheadAttention(batch_first, add_zero_attn=True), AdaLN (LayerNorm without affine, eps 1e-6),
exact-GELU FFN, 8 cooperative blocks of width 1024 shared by both persons — with random weights,
and times one call at the classifier-free-guidance batch (2 x batch) under torch.no_grad().

    python3 scripts/bench_reference.py [--device cpu|cuda] [--threads 2] [--frames 210] [--iters 3] [--layers 8] [--latent 1024]
                                       [--batch 1] [--tf32 0|1] [--sample-steps 0] [--samples 3]

With --sample-steps N also times a whole DDIM-N sample (eta 0, CFG 3.5 on the doubled batch, the
x0-parameterised update of guided-diffusion), median of --samples after one warm-up.
Prints one JSON line: {"torch": ..., "threads": ..., "denoiser_call_s": median, ["sample_s", "samples_per_s"]}.
"""
import argparse
import json
import math
import sys
import time

try:
    import torch
    import torch.nn as nn
except ImportError as e:  # pragma: no cover
    sys.exit(f"bench_reference: error: cannot import torch ({e})")


class AdaLN(nn.Module):
    def __init__(self, d):
        super().__init__()
        self.emb_layers = nn.Sequential(nn.SiLU(), nn.Linear(d, 2 * d))
        self.norm = nn.LayerNorm(d, elementwise_affine=False, eps=1e-6)

    def forward(self, h, emb):
        scale, shift = self.emb_layers(emb).unsqueeze(1).chunk(2, dim=-1)
        return self.norm(h) * (1 + scale) + shift


class Block(nn.Module):
    def __init__(self, d, heads, ff):
        super().__init__()
        self.sa_norm, self.ca_norm, self.xf_norm, self.ffn_norm = AdaLN(d), AdaLN(d), AdaLN(d), AdaLN(d)
        self.sa = nn.MultiheadAttention(d, heads, batch_first=True, add_zero_attn=True)
        self.ca = nn.MultiheadAttention(d, heads, batch_first=True, add_zero_attn=True)
        self.linear1, self.linear2 = nn.Linear(d, ff), nn.Linear(ff, d)

    def forward(self, x, y, emb):
        xn = self.sa_norm(x, emb)
        h1 = x + self.sa(xn, xn, xn, need_weights=False)[0]
        q, kv = self.ca_norm(h1, emb), self.xf_norm(y, emb)
        h2 = h1 + self.ca(q, kv, kv, need_weights=False)[0]
        return h2 + self.linear2(nn.functional.gelu(self.linear1(self.ffn_norm(h2, emb))))


class Denoiser(nn.Module):
    def __init__(self, layers, d, heads, ff, feats=262, text=768):
        super().__init__()
        pe = torch.zeros(5000, d)
        pos = torch.arange(5000).float()[:, None]
        div = torch.exp(torch.arange(0, d, 2).float() * (-math.log(10000.0) / d))
        pe[:, 0::2], pe[:, 1::2] = torch.sin(pos * div), torch.cos(pos * div)
        self.register_buffer("pe", pe)
        self.time_embed = nn.Sequential(nn.Linear(d, d), nn.SiLU(), nn.Linear(d, d))
        self.motion_embed, self.text_embed = nn.Linear(feats, d), nn.Linear(text, d)
        self.blocks = nn.ModuleList(Block(d, heads, ff) for _ in range(layers))
        self.out = nn.Linear(d, feats)
        self.feats = feats

    def forward(self, x, t, cond):
        T = x.shape[1]
        emb = self.time_embed(self.pe[t]) + self.text_embed(cond)
        a = self.motion_embed(x[..., : self.feats]) + self.pe[:T]
        b = self.motion_embed(x[..., self.feats:]) + self.pe[:T]
        for blk in self.blocks:
            a, b = blk(a, b, emb), blk(b, a, emb)
        return torch.cat([self.out(a), self.out(b)], -1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frames", type=int, default=210)
    ap.add_argument("--batch", type=int, default=1)
    ap.add_argument("--iters", type=int, default=3)
    ap.add_argument("--layers", type=int, default=8)
    ap.add_argument("--latent", type=int, default=1024)
    ap.add_argument("--heads", type=int, default=8)
    ap.add_argument("--ff", type=int, default=2048)
    ap.add_argument("--device", default="cpu", help="cpu or cuda")
    ap.add_argument("--tf32", type=int, default=0, help="1: float32 matmuls may use TF32 (CUDA)")
    ap.add_argument("--sample-steps", type=int, default=0)
    ap.add_argument("--samples", type=int, default=3)
    a = ap.parse_args()
    torch.backends.cuda.matmul.allow_tf32 = bool(a.tf32)
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    dev = torch.device(a.device)
    sync = torch.cuda.synchronize if dev.type == "cuda" else (lambda: None)
    net = Denoiser(a.layers, a.latent, a.heads, a.ff).eval().to(dev)
    B = 2 * a.batch
    x, t, c = torch.randn(B, a.frames, 524), torch.full((B,), 500), torch.randn(B, 768)
    x, t, c = x.to(dev), t.to(dev), c.to(dev)
    times = []
    with torch.no_grad():
        for i in range(a.iters + 1):
            t0 = time.perf_counter()
            net(x, t, c)
            sync()
            if i:  # first call is warm-up
                times.append(time.perf_counter() - t0)
    times.sort()
    out = {"torch": torch.__version__, "device": str(dev), "threads": a.threads, "frames": a.frames, "cfg_batch": B,
           "tf32": a.tf32, "denoiser_call_s": times[len(times) // 2]}
    if a.sample_steps > 0:
        betas = torch.linspace(1e-4, 0.02, 1000, dtype=torch.float64)  # the timing does not depend on the schedule
        abar = torch.cumprod(1 - betas, 0)
        steps = list(range(0, 1000, 1000 // a.sample_steps))[::-1]
        cond = torch.cat([c[: a.batch], torch.zeros_like(c[: a.batch])])
        secs = []
        with torch.no_grad():
            for i in range(a.samples + 1):
                xt = torch.randn(a.batch, a.frames, 524, device=dev)
                sync()
                t0 = time.perf_counter()
                for j, k in enumerate(steps):
                    tt = torch.full((2 * a.batch,), k, device=dev)
                    o = net(torch.cat([xt, xt]), tt, cond)
                    x0 = 3.5 * o[: a.batch] + (1 - 3.5) * o[a.batch:]
                    ab = float(abar[k]); abp = float(abar[steps[j + 1]]) if j + 1 < len(steps) else 1.0
                    eps = (xt / math.sqrt(ab) - x0) / math.sqrt(1 / ab - 1)
                    xt = x0 * math.sqrt(abp) + math.sqrt(1 - abp) * eps
                sync()
                if i:
                    secs.append(time.perf_counter() - t0)
        secs.sort()
        out.update({"sample_steps": a.sample_steps, "batch": a.batch, "sample_s": secs[len(secs) // 2],
                    "samples_per_s": a.batch / secs[len(secs) // 2]})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
