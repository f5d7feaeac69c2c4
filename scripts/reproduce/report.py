#!/usr/bin/env python3
"""The results of a reproduction study, generated from its per-run CSVs alone:
results/STUDY/README.md (one table per task) and results/STUDY/TASK.png (curves: mean and
10th-90th percentile band over seeds against env steps, drawn by apprentice-monitor plot).

  python3 scripts/reproduce/report.py STUDY [--out DIR]

Final = the mean of a run's last 5 evaluations; the table gives its mean ± std over seeds (sample
std). "First reaches X" is the first evaluation at or above X, as the median env steps over the
seeds that got there, with how many did; on tasks with a success rate, the same for 90 % success,
with the median wall-clock seconds of the launch to get there. A supervised imitator (a row that
never acts in the environment) has no curve: its final level is drawn as a line.
"""
import argparse
import csv
import math
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FINAL_EVALUATIONS = 5
SUCCESS_TARGET = 0.9


def read_run(path):
    with open(path, encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def final_of(rows, field):
    tail = [r[field] for r in rows[-FINAL_EVALUATIONS:]]
    return sum(tail) / len(tail) if tail else math.nan


def first_reach(rows, field, level, at="env_steps"):
    for r in rows:
        if r[field] >= level:
            return r[at]
    return None


def mean_std(values):
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return "–"
    if len(values) == 1:
        return f"{values[0]:.2f}"
    return f"{statistics.mean(values):.2f} ± {statistics.stdev(values):.2f}"


def reach_text(steps, n, wall=None):
    got = [s for s in steps if s is not None]
    if not got:
        return f"never (0/{n})"
    text = f"{statistics.median(got):,.0f}"
    if wall is not None:
        text += f", {statistics.median([w for w in wall if w is not None]):,.0f} s"
    return f"{text} ({len(got)}/{n})"


def read_reference(out):
    """task -> {demonstration, expert, paper, paper_std, source[, field]}; {} without
    reference.tsv. field: the evaluation field the paper's figures are on (default eval_return;
    eval_success for a table that reports success rates)."""
    path = out / "reference.tsv"
    if not path.exists():
        return {}
    ref = {}
    with open(path, encoding="utf-8") as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    header = lines[0].rstrip("\n").split("\t")
    for line in lines[1:]:
        row = dict(zip(header, line.rstrip("\n").split("\t")))
        ref[row["task"]] = row
    return ref


def demo_levels(demos, episodes):
    """(mean dense return, success rate) of the first `episodes` episodes (0: all) of a
    demonstration file, from apprentice-demos info; (None, None) when it cannot be read. An
    episode succeeded when its sparse return is positive (the success-rate tasks pay sparse
    reward only on success); the report shows the rate only for tasks whose evaluations report
    success."""
    if demos == "-":
        return None, None
    info = subprocess.run([str(ROOT / "build/bin/apprentice-demos"), "info", str(ROOT / demos)],
                          capture_output=True, text=True, check=False)
    episodes_found = [(m.group(1), float(m.group(2)), float(m.group(3))) for m in
                      re.finditer(r"^\s*\d+\s+\d+\s+(\w+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s*$",
                                  info.stdout, re.M)]
    if not episodes_found:
        return None, None
    if episodes > 0:
        episodes_found = episodes_found[:episodes]
    n = len(episodes_found)
    success = sum(1 for _, _, sparse in episodes_found if sparse > 0)
    return sum(r for _, r, _ in episodes_found) / n, success / n


def plot(task, runs, out, references, fields):
    """One PNG of the task's curves: runs of one method share a label (mean and band)."""
    args = [str(ROOT / "build/bin/apprentice-monitor"), "plot", "--x", "env_steps",
            "--title", task, "--out", str(out / f"{task}.png")]
    for method, path in runs:
        args += ["--csv", str(path), "--label", method]
    for f in fields:
        args += ["--field", f]
    for field, name, value in references:
        if field in fields:
            args += ["--reference", f"{field}:{name}={value:.4g}"]
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        print(f"report: no curves for {task}: {done.stderr.strip()}", file=sys.stderr)
        return False
    return True


def run_csvs(folder, method):
    """The per-seed CSVs of one method, by seed: <method>-s<seed>.csv exactly (ddpg's glob would
    also take ddpg-shaped-s1.csv)."""
    pattern = re.compile(re.escape(method) + r"-s(\d+)\.csv$")
    found = [(int(m.group(1)), p) for p in Path(folder).glob(f"{method}-s*.csv")
             if (m := pattern.fullmatch(p.name))]
    return [p for _, p in sorted(found)]


def summary(out, protocol_rows, field="eval_return"):
    """(task, method) -> (final mean, final std, runs) of the final `field` over seeds."""
    result = {}
    for r in protocol_rows:
        finals = [final_of(x, field) for x in
                  (read_run(p) for p in run_csvs(Path(out) / r["task"], r["method"])) if x]
        if finals:
            std = statistics.stdev(finals) if len(finals) > 1 else 0.0
            result[(r["task"], r["method"])] = (statistics.mean(finals), std, len(finals))
    return result


def write_report(study, out, protocol_rows):
    out = Path(out)
    reference = read_reference(out)
    tasks = []
    for r in protocol_rows:
        if r["task"] not in tasks:
            tasks.append(r["task"])
    lines = [f"# {study}: results", "",
             "Generated by `scripts/reproduce.sh " + study + "` (`scripts/reproduce/report.py`) "
             "from the per-run CSVs in this folder; do not edit by hand. Protocol: "
             "`protocol.tsv` (config, env-step budget, evaluation every E env steps with N "
             "deterministic, fixed-seed episodes, seeds, demonstrations). Final = mean of a run's "
             f"last {FINAL_EVALUATIONS} evaluations, then mean ± std over seeds. \"First reaches X\": "
             "the first evaluation at or above X, as the median over the seeds that got there "
             "(how many did in brackets). Returns are dense.",
             ""]
    for task in tasks:
        rows = [r for r in protocol_rows if r["task"] == task]
        ref = reference.get(task, {})
        with_demos = [r for r in rows if r["demos"] != "-"] or rows
        demo, demo_success = demo_levels(with_demos[0]["demos"], with_demos[0]["demo_episodes"])
        lines += [f"## {task}", ""]
        runs_of = {}
        for r in rows:
            paths = run_csvs(out / task, r["method"])
            runs_of[r["method"]] = [(p, x) for p, x in ((p, read_run(p)) for p in paths) if x]
        # Tasks whose evaluations report success (a demonstration's success is read from its
        # sparse return, which only means success on such tasks: Hopper's TYPE3 pays for distance).
        has_success = any(x["eval_success"] > 0 for runs in runs_of.values()
                          for _, run in runs for x in run)
        facts = []
        if demo is not None:
            facts.append(f"demonstration here: {demo:.2f}"
                         + (f", success {demo_success:.2f}" if has_success else "")
                         + f" (`{with_demos[0]['demos']}`, "
                         f"{with_demos[0]['demo_episodes'] or 'all'} episode(s))")
        for key, label in (("demonstration", "paper's demonstration"), ("expert", "paper's expert"),
                           ("paper", "paper's result")):
            if ref.get(key, "-") not in ("", "-"):
                value = ref[key] + (f" ± {ref['paper_std']}" if key == "paper" and
                                    ref.get("paper_std", "-") not in ("", "-") else "")
                facts.append(f"{label}: {value}")
        if ref.get("source"):
            facts.append(f"({ref['source']})")
        # Rows that learn from other demonstrations than the task's first row (clip insertion
        # from 1 or 20): their own level, stated and used for their "first reaches" cell.
        own_demo = {}
        for r in rows:
            key = (r["demos"], r["demo_episodes"])
            if r["imitator"] or r["demos"] == "-" or key == (with_demos[0]["demos"],
                                                             with_demos[0]["demo_episodes"]):
                continue
            level, level_success = demo_levels(*key)
            if level is None:
                continue
            own_demo[r["method"]] = level
            facts.append(f"{r['method']}'s demonstrations: {level:.2f}"
                         + (f", success {level_success:.2f}" if has_success else "")
                         + f" ({r['demo_episodes'] or 'all'} episode(s))")
        if facts:
            lines += ["; ".join(facts) + ".", ""]
        paper = float(ref["paper"]) if ref.get("paper", "-") not in ("", "-") else None
        paper_field = ref.get("field") or "eval_return"
        # Tasks without a success rate show the sparse return instead (Hopper's TYPE3: units of x).
        second = "eval_success" if has_success else "eval_sparse_return"
        header = ["method", "runs", "budget (env steps)", "final return",
                  "final success" if has_success else "final sparse return",
                  "first reaches the demonstration"]
        if paper is not None:
            header.append("first reaches the paper's result")
        if has_success:
            header.append(f"first reaches {SUCCESS_TARGET:.0%} success: env steps, wall clock")
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        curves, references = [], []
        for r in rows:
            runs = [x for _, x in runs_of[r["method"]]]
            budget = "none (imitator)" if r["imitator"] else f"{r['steps']:,}"
            if not runs:
                lines.append(f"| {r['method']} | 0 of {r['seeds']} | {budget} |"
                             + " – |" * (len(header) - 3))
                continue
            finals = {f: [final_of(x, f) for x in runs]
                      for f in ("eval_return", "eval_success", "eval_sparse_return")}
            cells = [r["method"], f"{len(runs)} of {r['seeds']}", budget,
                     mean_std(finals["eval_return"]), mean_std(finals[second])]
            if r["imitator"]:
                # No env steps: its final level is a line on the curves, not a curve.
                cells += ["–"] * (len(header) - len(cells))
                references.append(("eval_return", r["method"], statistics.mean(finals["eval_return"])))
                if has_success:
                    references.append(("eval_success", r["method"],
                                       statistics.mean(finals["eval_success"])))
            else:
                curves += [(r["method"], p) for p, _ in runs_of[r["method"]]]
                level = own_demo.get(r["method"], demo)
                cells.append(reach_text([first_reach(x, "eval_return", level) for x in runs],
                                        len(runs)) if level is not None else "–")
                if paper is not None:
                    cells.append(reach_text([first_reach(x, paper_field, paper) for x in runs],
                                            len(runs)))
                if has_success:
                    cells.append(reach_text(
                        [first_reach(x, "eval_success", SUCCESS_TARGET) for x in runs], len(runs),
                        [first_reach(x, "eval_success", SUCCESS_TARGET, "wall_s") for x in runs]))
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        if demo is not None:
            references.append(("eval_return", "demonstration", demo))
            if has_success:
                references.append(("eval_success", "demonstration", demo_success))
        if paper is not None:
            references.append((paper_field, "paper", paper))
        fields = ["eval_return", "eval_success"] if has_success else ["eval_return"]
        if curves and plot(task, curves, out, references, fields):
            lines += [f"![{task}]({task}.png)", ""]
    (out / "README.md").write_text("\n".join(lines), encoding="utf-8")


def main():
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import reproduce  # noqa: E402
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("study")
    p.add_argument("--out", help="results folder (default: results/STUDY)")
    p.add_argument("--protocol", help="protocol file (default: <out>/protocol.tsv)")
    p.add_argument("--summary", action="store_true",
                   help="also print one line per (task, method): final mean, std, runs")
    p.add_argument("--summary-field", default="eval_return",
                   help="the figure --summary prints (eval_return or eval_success)")
    a = p.parse_args()
    out = Path(a.out) if a.out else ROOT / "results" / a.study
    try:
        rows = reproduce.read_protocol(Path(a.protocol) if a.protocol else out / "protocol.tsv")
    except reproduce.ProtocolError as e:
        print(f"report: {e}", file=sys.stderr)
        return 2
    write_report(a.study, out, rows)
    print(f"report: wrote {out / 'README.md'}")
    if a.summary:
        for (task, method), (mean, std, n) in summary(out, rows, a.summary_field).items():
            print(f"final {task} {method} {mean:.2f} {std:.2f} {n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
