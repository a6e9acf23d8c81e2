"""Compares two HDF5 files object by object: the same groups, datasets (dtype, shape, bytes) and
attributes. Run in its own process (h5py links the serial libhdf5, depostress the OpenMPI one).
Usage: h5_compare.py A.h5 B.h5 [--ignore-attribute NAME]...; prints the count of objects compared,
or every difference and exits 1."""

import sys

import h5py
import numpy as np


def attributes(obj):
    return {k: obj.attrs[k] for k in obj.attrs}


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def main(argv):
    a_path, b_path = argv[1], argv[2]
    ignored = {argv[i + 1] for i in range(3, len(argv) - 1) if argv[i] == "--ignore-attribute"}
    diffs, count = [], 0
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        names_a, names_b = [], []
        a.visit(names_a.append)
        b.visit(names_b.append)
        if sorted(names_a) != sorted(names_b):
            diffs.append(f"objects differ: only in A {sorted(set(names_a) - set(names_b))[:5]}, "
                         f"only in B {sorted(set(names_b) - set(names_a))[:5]}")
        for name in ["/"] + sorted(set(names_a) & set(names_b)):
            oa, ob = a[name], b[name]
            count += 1
            if type(oa) is not type(ob):
                diffs.append(f"{name}: a {type(oa).__name__} in A, a {type(ob).__name__} in B")
                continue
            if isinstance(oa, h5py.Dataset) and not same(oa[()], ob[()]):
                diffs.append(f"{name}: values differ")
            at_a, at_b = attributes(oa), attributes(ob)
            for k in sorted((set(at_a) | set(at_b)) - ignored):
                if k not in at_a or k not in at_b or not same(at_a[k], at_b[k]):
                    diffs.append(f"{name}: attribute {k} differs ({at_a.get(k)!r} vs {at_b.get(k)!r})")
    if diffs:
        print("\n".join(diffs))
        return 1
    print(f"identical: {count} objects")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
