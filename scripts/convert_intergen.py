#!/usr/bin/env python3
"""Convert an InterGen or InterCLIP (evaluator) Lightning checkpoint into lf's tensor archive.

    convert_intergen.py IN.ckpt OUT.pt [--kind auto|intergen|interclip]
        Loads IN.ckpt (torch.load, map_location="cpu"), takes its `state_dict`, strips the
        Lightning prefix "model." from every key and writes OUT.pt: a scripted nn.Module with
          tensors: Dict[str, Tensor]   every tensor, in checkpoint order (both `pe` buffers kept,
                                       each cloned so that no two entries share storage)
          meta:    str                 JSON: source file name, key count, model kind, hyper_parameters
        The model kind is detected from the keys: "InterCLIP" (the evaluator: motion_encoder.*,
        textTransEncoder.*, latent_scale; e.g. eval_model/interclip.ckpt) or "InterGen" (the
        generator: decoder.*, clip_transformer.*). --kind other than auto makes a mismatch an error.
        OUT.pt is read in C++ by lf::io::load_tensor_archive (lf/io/checkpoint.h); load it onto
        lf::model::InterGen or lf::eval::InterCLIP with lf::io::load_state_dict.

    convert_intergen.py --random-from-keys KEYLIST OUT.ckpt [--seed N]
        Builds a random Lightning-like checkpoint for tests from a key list in the
        `key<TAB>[shape]<TAB>dtype` format of state_dict_keys.txt (keys with the "model." prefix).

Errors print one line "convert_intergen: error: ..." and exit with status 2. Outputs are written
to a temporary file next to the target and renamed into place.
"""
import argparse
import json
import os
import sys
from typing import Dict

PREFIX = "model."
EXIT_USER_ERROR = 2


class UserError(Exception):
    pass


def _import_torch():
    try:
        import torch  # noqa: F401
    except ImportError as e:  # pragma: no cover
        raise UserError(f"cannot import torch ({e}); run with a python3 that has PyTorch") from e
    return torch


def _atomic_target(out_path: str) -> str:
    out_dir = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(out_dir, exist_ok=True)
    return os.path.join(out_dir, f".{os.path.basename(out_path)}.tmp.{os.getpid()}")


def _finish(tmp: str, out_path: str) -> None:
    os.replace(tmp, out_path)


def _make_archive_class(torch):
    class TensorArchive(torch.nn.Module):
        tensors: Dict[str, torch.Tensor]
        meta: str

        def __init__(self, tensors: Dict[str, torch.Tensor], meta: str):
            super().__init__()
            self.tensors = tensors
            self.meta = meta

        def forward(self) -> int:
            return len(self.tensors)

    return TensorArchive


KIND_INTERGEN = "InterGen"
KIND_INTERCLIP = "InterCLIP"
KIND_CHOICES = {"auto": None, "intergen": KIND_INTERGEN, "interclip": KIND_INTERCLIP}


def detect_kind(names) -> str:
    """InterCLIP if the (prefix-stripped) names are the evaluator's, InterGen if the generator's, else "unknown"."""
    names = list(names)
    if "latent_scale" in names and any(n.startswith("motion_encoder.") for n in names):
        return KIND_INTERCLIP
    if any(n.startswith("decoder.") for n in names):
        return KIND_INTERGEN
    return "unknown"


def convert(in_path: str, out_path: str, kind: str = "auto") -> int:
    torch = _import_torch()
    if not os.path.isfile(in_path):
        raise UserError(f"{in_path}: no such checkpoint file")
    try:
        ckpt = torch.load(in_path, map_location="cpu")
    except Exception as e:
        raise UserError(f"{in_path}: not a readable torch checkpoint ({type(e).__name__}: {e})") from e
    if not isinstance(ckpt, dict) or "state_dict" not in ckpt:
        got = sorted(ckpt.keys()) if isinstance(ckpt, dict) else type(ckpt).__name__
        raise UserError(f"{in_path}: expected a Lightning checkpoint dict with key 'state_dict', got {got}")
    sd = ckpt["state_dict"]
    if not hasattr(sd, "items") or len(sd) == 0:
        raise UserError(f"{in_path}: 'state_dict' is empty or not a mapping")

    tensors: Dict[str, "torch.Tensor"] = {}
    for key, value in sd.items():
        if not isinstance(key, str) or not key.startswith(PREFIX):
            raise UserError(f"{in_path}: state_dict key {key!r} lacks the Lightning prefix '{PREFIX}'")
        if not isinstance(value, torch.Tensor):
            raise UserError(f"{in_path}: state_dict[{key!r}] is a {type(value).__name__}, expected a tensor")
        name = key[len(PREFIX):]
        if name in tensors:
            raise UserError(f"{in_path}: key {name!r} appears twice after stripping '{PREFIX}'")
        # clone: the two PE buffers share one storage; every archive entry owns its own.
        tensors[name] = value.detach().clone().contiguous()

    detected = detect_kind(tensors.keys())
    wanted = KIND_CHOICES[kind]
    if wanted is not None and detected != wanted:
        raise UserError(f"{in_path}: --kind {kind} expects a {wanted} checkpoint, but its keys look like {detected}")

    hyper = ckpt.get("hyper_parameters", {})
    try:
        hyper_json = json.loads(json.dumps(hyper, default=str))
    except (TypeError, ValueError):
        hyper_json = str(hyper)
    meta = json.dumps({"format": "lf-tensor-archive-1", "source": os.path.basename(in_path),
                       "num_tensors": len(tensors), "model": detected, "hyper_parameters": hyper_json})

    archive = torch.jit.script(_make_archive_class(torch)(tensors, meta))
    tmp = _atomic_target(out_path)
    try:
        torch.jit.save(archive, tmp)
        _finish(tmp, out_path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return len(tensors)


def _parse_shape(text: str, where: str):
    text = text.strip()
    if not (text.startswith("[") and text.endswith("]")):
        raise UserError(f"{where}: shape {text!r} is not of the form [d0, d1, ...]")
    body = text[1:-1].strip()
    if not body:
        return []
    try:
        dims = [int(d) for d in body.split(",")]
    except ValueError as e:
        raise UserError(f"{where}: shape {text!r} has a non-integer size") from e
    if any(d < 0 for d in dims):
        raise UserError(f"{where}: shape {text!r} has a negative size")
    return dims


def random_from_keys(keylist: str, out_path: str, seed: int) -> int:
    torch = _import_torch()
    if not os.path.isfile(keylist):
        raise UserError(f"{keylist}: no such key list file")
    dtypes = {"torch.float32": torch.float32, "torch.float64": torch.float64,
              "torch.int64": torch.int64, "torch.float16": torch.float16}
    gen = torch.Generator().manual_seed(seed)
    sd = {}
    with open(keylist, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip():
                continue
            where = f"{keylist}:{lineno}"
            parts = line.split("\t")
            if len(parts) != 3:
                raise UserError(f"{where}: expected 'key<TAB>[shape]<TAB>dtype', got {len(parts)} field(s)")
            key, shape_text, dtype_text = parts
            if dtype_text not in dtypes:
                raise UserError(f"{where}: dtype {dtype_text!r} not one of {sorted(dtypes)}")
            if key in sd:
                raise UserError(f"{where}: duplicate key {key!r}")
            shape = _parse_shape(shape_text, where)
            dtype = dtypes[dtype_text]
            if dtype.is_floating_point:
                t = torch.empty(shape, dtype=torch.float32).normal_(0.0, 0.02, generator=gen).to(dtype)
            else:
                t = torch.randint(0, 10, shape, generator=gen, dtype=dtype)
            sd[key] = t
    if not sd:
        raise UserError(f"{keylist}: no keys")
    ckpt = {"state_dict": sd, "epoch": 0, "global_step": 0, "pytorch-lightning_version": "1.9.1",
            "hyper_parameters": {"NAME": "InterGen", "RANDOM_FROM_KEYS": os.path.basename(keylist)},
            "optimizer_states": [], "lr_schedulers": []}
    tmp = _atomic_target(out_path)
    try:
        torch.save(ckpt, tmp)
        _finish(tmp, out_path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return len(sd)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="convert_intergen",
                                description="InterGen / InterCLIP Lightning .ckpt -> lf tensor archive (TorchScript)")
    p.add_argument("--random-from-keys", metavar="KEYLIST",
                   help="write a random Lightning-like checkpoint OUT from a key<TAB>[shape]<TAB>dtype list")
    p.add_argument("--seed", type=int, default=0, help="seed for --random-from-keys (default 0)")
    p.add_argument("--kind", choices=sorted(KIND_CHOICES), default="auto",
                   help="expected model of IN.ckpt (default auto: detected from the keys, stored in meta)")
    p.add_argument("paths", nargs="+", metavar="PATH", help="IN.ckpt OUT.pt, or OUT.ckpt with --random-from-keys")
    args = p.parse_args(argv)
    try:
        if args.random_from_keys:
            if len(args.paths) != 1:
                raise UserError("--random-from-keys takes exactly one output path")
            n = random_from_keys(args.random_from_keys, args.paths[0], args.seed)
            print(f"convert_intergen: wrote {args.paths[0]} ({n} random tensors)")
        else:
            if len(args.paths) != 2:
                raise UserError(f"expected IN.ckpt OUT.pt, got {len(args.paths)} path(s)")
            n = convert(args.paths[0], args.paths[1], args.kind)
            print(f"convert_intergen: wrote {args.paths[1]} ({n} tensors)")
    except UserError as e:
        print(f"convert_intergen: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    return 0


if __name__ == "__main__":
    sys.exit(main())
