#!/usr/bin/python3
"""Every test carries one of the suite's layer labels, so `scripts/test -L LAYER` runs it.

usage: every_test_labelled.py CTEST BUILD_DIR LABEL[,LABEL...]
"""
import json
import subprocess
import sys

ctest, build_dir, allowed = sys.argv[1], sys.argv[2], set(sys.argv[3].split(","))
listing = json.loads(subprocess.run([ctest, "--show-only=json-v1"], cwd=build_dir, check=True,
                                    capture_output=True, text=True).stdout)
bad = []
for test in listing["tests"]:
    labels = [v for p in test.get("properties", []) if p["name"] == "LABELS" for v in p["value"]]
    if not set(labels) & allowed:
        bad.append(f"{test['name']} (labels: {', '.join(labels) or 'none'})")
if bad:
    print(f"{len(bad)} of {len(listing['tests'])} tests carry none of the layer labels "
          f"{', '.join(sorted(allowed))}:", *bad, sep="\n  ")
    sys.exit(1)
print(f"all {len(listing['tests'])} tests carry a layer label")
