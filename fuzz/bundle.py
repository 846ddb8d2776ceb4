#!/usr/bin/env python3
"""Packs files into one fuzz input (the bundle format of fuzz/fuzz_support.hpp).

usage: bundle.py OUT DIR [RELPATH ...]   (no RELPATH: every file under DIR)
       bundle.py OUT --as NAME=FILE ...   (files under chosen names)
"""
import os
import sys


def main():
    out, args = sys.argv[1], sys.argv[2:]
    entries = []
    if args and args[0] == "--as":
        for a in args[1:]:
            name, path = a.split("=", 1)
            entries.append((name, path))
    else:
        root, rels = args[0], args[1:]
        if not rels:
            for d, _, fs in sorted(os.walk(root)):
                for f in sorted(fs):
                    p = os.path.join(d, f)
                    rels.append(os.path.relpath(p, root))
        entries = [(r, os.path.join(root, r)) for r in rels]
    with open(out, "wb") as o:
        for name, path in entries:
            o.write(b"@@mop-fuzz-file " + name.encode() + b"\n")
            with open(path, "rb") as f:
                o.write(f.read())


if __name__ == "__main__":
    main()
