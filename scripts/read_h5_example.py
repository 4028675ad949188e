#!/usr/bin/env python3
"""Print every table of a huauv HDF5 file (see docs/hdf5_schema.md).

Usage: read_h5_example.py FILE.h5 [--rows N]

A table is any group holding datasets (columns) of equal length. 2-D columns of shape (N, w)
are expanded into columns name_0 .. name_{w-1}. Uses pandas when installed, else numpy.
"""
import argparse
import sys

import h5py
import numpy as np

try:
    import pandas as pd
except ImportError:  # pandas is optional
    pd = None


def tables(f):
    """Paths of all groups that hold at least one dataset, in file (creation) order."""
    out = []

    def visit(group, path):
        if any(isinstance(group[k], h5py.Dataset) for k in group):
            out.append(path)
        for k in group:
            if isinstance(group[k], h5py.Group):
                visit(group[k], f"{path.rstrip('/')}/{k}")

    visit(f, "/")
    return out


def columns(group):
    """{column name: 1-D numpy array}, 2-D columns expanded as name_0, name_1, ..."""
    cols = {}
    for name, ds in group.items():
        if not isinstance(ds, h5py.Dataset):
            continue
        data = ds[()]
        if data.ndim == 1:
            cols[name] = data
        elif data.ndim == 2:
            for j in range(data.shape[1]):
                cols[f"{name}_{j}"] = data[:, j]
    return cols


def attr_value(v):
    # huauv writes fixed-length string attributes, which h5py reads as bytes (older files: str).
    return v.decode() if isinstance(v, bytes) else v


def attrs_text(obj):
    return ", ".join(f"{k}={attr_value(obj.attrs[k])!r}" for k in obj.attrs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--rows", type=int, default=10, help="rows to print per table")
    args = ap.parse_args()

    with h5py.File(args.file, "r") as f:
        print(f"{args.file}: {attrs_text(f)}")
        if not bool(f.attrs.get("complete", 0)):
            print("  NOTE: complete=0 (run failed, was interrupted or is still open)")
        for path in tables(f):
            g = f[path]
            cols = columns(g)
            lengths = {len(v) for v in cols.values()}
            n = min(lengths) if lengths else 0
            print(f"\n{path}: {n} rows, {len(cols)} columns  {attrs_text(g)}")
            if len(lengths) > 1:
                print(f"  WARNING: unequal column lengths {sorted(lengths)}; showing {n}")
            for name, ds in g.items():
                if isinstance(ds, h5py.Dataset):
                    unit = attr_value(ds.attrs.get("unit", ""))
                    doc = attr_value(ds.attrs.get("doc", ""))
                    print(f"  {name:16s} {str(ds.dtype):8s} {str(ds.shape):14s} "
                          f"{('[' + unit + ']') if unit else '':8s} {doc}")
            if pd is not None:
                df = pd.DataFrame({k: v[:n] for k, v in cols.items()})
                with pd.option_context("display.width", 200, "display.max_columns", 30):
                    print(df.head(args.rows))
            else:
                names = list(cols)
                print("  " + " ".join(f"{k:>12s}" for k in names))
                for i in range(min(n, args.rows)):
                    print("  " + " ".join(f"{cols[k][i]:>12.6g}" for k in names))
    return 0


if __name__ == "__main__":
    sys.exit(main())
