#!/usr/bin/python3
"""Prints the README's Monte Carlo twin-vs-paper table (Markdown) from
campaign folders written by `mearm montecarlo` (their summary.json and
trials.csv), beside the paper's hardware figures (../shared/paper/FACTS.md).

    /usr/bin/python3 tools/twin_vs_paper.py DIR=HEADING [DIR=HEADING ...]

tests/app/readme_figures_test.cc runs it on bench/campaigns/ and checks that
the README holds its output verbatim.
"""
import csv
import json
import sys

# The paper's hardware campaign: Table 8, the Weibull fit, Table 9.
PAPER = {
    "mean_std": "0.624 / 0.323",
    "weibull": "2.045 / 0.706",
    "picks": "96.00 / 94.00 / 92.75 / 94.25%",
    "below": "100% of 1067",
    "above": "48.1% of 133",
    "axis_std": "0.413 / 0.222 / 0.523",
    "axis_mean": "−0.009 / −0.005 / −0.002",
    "p_below": "94.8% (from the fit)",
    "places": "100%",
    "sorted": "not reported",
}

ROWS = [
    ("mean_std", "xyz error mean / std (cm)"),
    ("weibull", "Weibull shape / scale"),
    ("picks", "first-attempt picks red / green / blue / total"),
    ("below", "first picks with error < 1.2 cm that lifted"),
    ("above", "first picks with error ≥ 1.2 cm that lifted"),
    ("axis_std", "x / y / z error std (cm)"),
    ("axis_mean", "x / y / z error mean (cm)"),
    ("p_below", "P(xyz error < 1.2 cm)"),
    ("places", "places"),
    ("sorted", "trials sorted 12/12"),
]


def pct(v, digits=1):
    return "–" if v is None else f"{100 * v:.{digits}f}%"


def signed(v):
    return f"{v:.3f}".replace("-", "−")


def column(folder):
    with open(f"{folder}/summary.json") as f:
        s = json.load(f)
    with open(f"{folder}/trials.csv") as f:
        trials = list(csv.DictReader(f))
    e = s["error_cm"]
    w = s["weibull"]
    by = s["first_picks_by_error"]
    whole = sum(1 for t in trials if t["placed"] == t["objects"])
    skipped = sum(int(t["skipped"]) for t in trials)
    colors = ["red", "green", "blue", "total"]
    return {
        "mean_std": f"{e['xyz']['mean']:.3f} / {e['xyz']['std']:.3f}",
        "weibull": "fit failed" if w is None else f"{w['shape']:.3f} / {w['scale']:.3f}",
        "picks": " / ".join(pct(s["pick_success"][c]).rstrip("%") for c in colors) + "%",
        "below": f"{pct(by['below_1_2cm']['rate'])} of {by['below_1_2cm']['picks']}",
        "above": f"{pct(by['at_or_above_1_2cm']['rate'])} of {by['at_or_above_1_2cm']['picks']}",
        "axis_std": " / ".join(f"{e[a]['std']:.3f}" for a in "xyz"),
        "axis_mean": " / ".join(signed(e[a]["mean"]) for a in "xyz"),
        "p_below": pct(s["p_error_below_1_2cm"]),
        "places": pct(s["place_success"]["total"]),
        "sorted": f"{whole} of {len(trials)} ({skipped} objects skipped)",
    }


def main(args):
    if not args or any("=" not in a for a in args):
        sys.exit("usage: twin_vs_paper.py DIR=HEADING [DIR=HEADING ...]")
    folders = [a.split("=", 1) for a in args]
    columns = [column(d) for d, _ in folders]
    print("| 100 trials | paper (hardware) | " + " | ".join(h for _, h in folders) + " |")
    print("|---" * (2 + len(folders)) + "|")
    for key, label in ROWS:
        print(f"| {label} | {PAPER[key]} | " + " | ".join(c[key] for c in columns) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
