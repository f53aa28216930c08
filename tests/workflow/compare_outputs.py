"""Whether two output folders hold the same files, but for what times the
machine: JSON equal without the timing fields, report.html equal without its
stage table and assembly time, every other file byte for byte. Paths under
each folder are compared relative to it, and the SHA-256 of such a file (an
output holding times) is not compared. Prints each difference; exit status 1
if any. Usage: compare_outputs.py EXPECTED ACTUAL"""

import json
import os
import re
import sys

# Fields that measure the run, not the data (docs/workflow.md, "Equal outputs").
TIMING = {"wall_seconds", "real_time_factor", "frames_per_second"}
TIMING_FIGURES = {"frames per second"}
ROOT = "<out>"


def normalise(value):
    """The JSON without timing: stage.brief (a line with times), timing fields
    and figures, and the SHA-256 of inputs inside the output folder."""
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            if key in TIMING or (key == "brief" and "wall_seconds" in value):
                continue
            if key == "figures" and isinstance(item, list):
                item = [f for f in item if f.get("name") not in TIMING_FIGURES]
            out[key] = normalise(item)
        if isinstance(out.get("path"), str) and out["path"].startswith(ROOT) and "sha256" in out:
            del out["sha256"]
        return out
    if isinstance(value, list):
        return [normalise(v) for v in value]
    return value


def normalise_report(text):
    text = re.sub(r"<h2>Stages</h2><table>.*?</table>", "", text, flags=re.S)
    text = re.sub(r"(<tr><td>" + re.escape(ROOT) + r"[^<]*</td><td>SHA-256 )[0-9a-f]+", r"\1", text)
    return re.sub(r"(report assembled in</td><td>)[^<]*", r"\1", text)


def files(root):
    return {os.path.relpath(os.path.join(folder, name), root) for folder, _, names in os.walk(root) for name in names}


def main(expected_root, actual_root):
    expected_root, actual_root = os.path.abspath(expected_root), os.path.abspath(actual_root)
    expected, actual = files(expected_root), files(actual_root)
    problems = [f"missing: {p}" for p in sorted(expected - actual)]
    problems += [f"not in {expected_root}: {p}" for p in sorted(actual - expected)]
    for path in sorted(expected & actual):
        texts = []
        for root in (expected_root, actual_root):
            with open(os.path.join(root, path), "rb") as f:
                texts.append(f.read())
        if path.endswith(".json") or path.endswith(".html"):
            a, b = (t.decode().replace(r, ROOT) for t, r in zip(texts, (expected_root, actual_root)))
            if path.endswith(".json"):
                same = normalise(json.loads(a)) == normalise(json.loads(b))
            else:
                same = normalise_report(a) == normalise_report(b)
        else:
            same = texts[0] == texts[1]
        if not same:
            problems.append(f"differs: {path}")
    for problem in problems:
        print(problem)
    print(f"{len(expected & actual)} files compared, {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
