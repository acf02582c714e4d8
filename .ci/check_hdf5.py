#!/usr/bin/env python3
"""Open an HDF5 file with h5py and check that every dataset and attribute reads.

Usage: check_hdf5.py FILE [--expect-dataset NAME ...] [--expect-attr OBJ@NAME ...]

Prints a report (one line per object and attribute) and exits with status 1 if
any dataset or attribute fails to read, an expected object is missing, or the
file does not open; status 2 on bad usage.
"""

import argparse
import sys

try:
    import h5py
    import numpy as np
except ImportError as exc:  # pragma: no cover
    print(f"check_hdf5: h5py/numpy not available: {exc}", file=sys.stderr)
    sys.exit(2)


def describe(value):
    if isinstance(value, bytes):
        return f"bytes {value!r}"
    if isinstance(value, str):
        return f"str {value!r}"
    arr = np.asarray(value)
    if arr.ndim == 0:
        return f"{arr.dtype} {arr.item()!r}"
    flat = arr.ravel()
    head = ", ".join(repr(x.item() if hasattr(x, "item") else x) for x in flat[:4])
    more = ", ..." if flat.size > 4 else ""
    return f"{arr.dtype} shape={arr.shape} [{head}{more}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--expect-dataset", action="append", default=[], metavar="NAME")
    ap.add_argument("--expect-attr", action="append", default=[], metavar="OBJ@NAME")
    args = ap.parse_args()

    failures = []
    counts = {"groups": 0, "datasets": 0, "attributes": 0}

    def check_attrs(obj, indent):
        for name in obj.attrs.keys():
            try:
                value = obj.attrs[name]
                print(f"{indent}@{name} = {describe(value)}")
                counts["attributes"] += 1
            except Exception as exc:  # noqa: BLE001
                failures.append(f"attribute {obj.name}@{name}: {exc}")
                print(f"{indent}@{name} FAILED: {exc}")

    def visit(group, depth):
        indent = "  " * depth
        check_attrs(group, indent + "  ")
        for key in sorted(group.keys()):
            item = group.get(key, getlink=False)
            path = item.name
            if isinstance(item, h5py.Group):
                counts["groups"] += 1
                print(f"{indent}{path}/ (group)")
                visit(item, depth + 1)
            elif isinstance(item, h5py.Dataset):
                try:
                    data = item[()]
                    arr = np.asarray(data)
                    if arr.size != int(np.prod(item.shape, dtype=np.int64)):
                        raise ValueError(f"read {arr.size} values for shape {item.shape}")
                    print(f"{indent}{path} (dataset) {describe(data)}")
                    counts["datasets"] += 1
                except Exception as exc:  # noqa: BLE001
                    failures.append(f"dataset {path}: {exc}")
                    print(f"{indent}{path} (dataset) FAILED: {exc}")
                check_attrs(item, indent + "  ")
            else:
                failures.append(f"{path}: unexpected object {type(item).__name__}")

    try:
        with h5py.File(args.file, "r") as f:
            print(f"{args.file}: h5py {h5py.__version__}, HDF5 {h5py.version.hdf5_version}")
            print("/ (root)")
            visit(f, 0)
            for name in args.expect_dataset:
                if not isinstance(f.get(name), h5py.Dataset):
                    failures.append(f"expected dataset {name} is missing")
            for spec in args.expect_attr:
                obj, _, attr = spec.rpartition("@")
                target = f.get(obj or "/")
                if target is None or attr not in target.attrs:
                    failures.append(f"expected attribute {spec} is missing")
    except Exception as exc:  # noqa: BLE001
        failures.append(f"cannot open {args.file}: {exc}")

    print(
        f"summary: {counts['groups']} groups, {counts['datasets']} datasets, "
        f"{counts['attributes']} attributes read"
    )
    if failures:
        print(f"FAILED ({len(failures)}):")
        for msg in failures:
            print(f"  - {msg}")
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
